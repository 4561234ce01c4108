#pragma once
// Property test of the non-progressive machinery on real meshes (README "Opening order"): random
// planar sweeps over two unstructured meshes of ../shared/data (liver2, bar-2523), with `mes` and
// `hybrid` (and, at length, the progressive variants, which snap on the same machinery) at 0 and
// 15 % snapping; validate() must be clean after every step and after the
// withdrawal. A failure names its mesh and seed for replay. (The structured box of the other
// sweeps never pinched; these meshes did, 1 sweep in 12, before the opening order.)

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "softcut/cutting/cutter_variant.h"
#include "softcut/scenes/mesh_reader.h"
#include "test_data.h"

namespace softcut::cutting {

struct SweepTotals {
  int steps_checked = 0;
  int openings_deferred = 0;
  int points_moved_inside = 0;
  int crossings_reconciled = 0;
  int excursions_deferred = 0;
};

// Every variant, and the snap thresholds, that the mixed sweeps cycle through.
inline constexpr std::array<CutterVariant, 4> kSweepVariants{
    CutterVariant::mes, CutterVariant::hybrid, CutterVariant::progressive_ss, CutterVariant::progressive_ss_shortcut};
inline constexpr std::array<double, 4> kSweepSnapThresholds{0.0, 0.05, 0.15, 0.3};

// The real meshes of the sweeps (liver2, bar-2523), each read once and handed to
// visit(file, mesh). A file missing while SOFTCUT_EXTERNAL_DATA is set is a recorded failure
// (external_mesh); without the variable none is visited.
template <class Visit>
void for_each_sweep_mesh(Visit&& visit) {
  for (const char* file : {"sofa/liver2.msh", "ipc/bar-2523.msh"}) {
    const std::filesystem::path path = ::softcut::testing::external_mesh(file);
    if (path.empty()) continue;
    const fem::TetMesh original = scenes::read_mesh(path).mesh;
    visit(std::string(file), original);
  }
}

// Cuts `mesh` through `poses` (step k from pose k to pose k + 1) with the variant, then withdraws:
// validate() clean after every step and after the withdrawal, no step refused. Returns false
// (after recording the failure) on the first violation. With `refusals` (a census) a refused
// step is counted there and printed instead of recorded as a failure.
inline bool run_checked_sweep(fem::TetMesh& mesh, const std::vector<BladePose>& poses,
                              CutterVariant variant, double snap_threshold, const std::string& context,
                              SweepTotals& totals, int* refusals = nullptr) {
  Cutter cutter(variant, mesh, {}, snap_threshold);
  try {
    for (std::size_t k = 0; k + 1 < poses.size(); ++k) {
      cutter.step(poses[k], poses[k + 1]);
      const auto violations = mesh.validate();
      if (!violations.empty()) {
        ADD_FAILURE() << context << " step " << k << ": " << violations.front().message;
        return false;
      }
      ++totals.steps_checked;
    }
  } catch (const std::runtime_error& error) {
    if (refusals != nullptr) {
      ++*refusals;
      std::printf("refused: %s: %s\n", context.c_str(), error.what());
      return true;
    }
    // No step may be refused: exact contacts are decided by the symbolic perturbation.
    ADD_FAILURE() << context << ": refused: " << error.what();
    return true;  // the mesh's other seeds still run
  }
  cutter.withdraw();
  const auto violations = mesh.validate();
  EXPECT_TRUE(violations.empty()) << context << " withdrawn: " << violations.front().message;
  totals.openings_deferred += cutter.totals().openings_deferred;
  totals.points_moved_inside += cutter.totals().points_moved_inside;
  totals.crossings_reconciled += cutter.totals().crossings_reconciled;
  totals.excursions_deferred += cutter.totals().excursions_deferred;
  return violations.empty();
}

// A random planar sweep of a mesh with bounds `bounds`, replayable from its seed: a random plane
// through a random centre in the middle 40 % of the box, the blade (longer than the box's
// diagonal, its middle point listed too) swept along the plane from outside in 6 to 29 steps,
// through the mesh or stopping midway.
// The random plane of a sweep: a centre in the middle 40 % of the box, a normal, the blade's
// direction `along` and the direction of travel `across` in the plane, the reach (the box's
// diagonal) and where the sweep stops along `across` (beyond the box, or midway).
struct RandomSweepPlane {
  fem::Vec3 centre, normal, along, across;
  double reach = 0, stop = 0;
  // Kept for the sweeps that draw more: the distribution caches the second value of each pair.
  std::normal_distribution<double> gaussian;

  RandomSweepPlane(const Eigen::AlignedBox3d& bounds, std::mt19937& random) {
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    reach = bounds.sizes().norm();
    centre = bounds.min() +
             (0.3 * fem::Vec3::Ones() + 0.4 * fem::Vec3(uniform(random), uniform(random), uniform(random)))
                 .cwiseProduct(bounds.sizes());
    normal = fem::Vec3(gaussian(random), gaussian(random), gaussian(random)).normalized();
    along = normal.unitOrthogonal();
    across = normal.cross(along);
    stop = uniform(random) < 0.5 ? reach : (uniform(random) - 0.5) * 0.5 * reach;
  }
};

struct RandomPlanarSweep : RandomSweepPlane {
  int steps = 0;

  RandomPlanarSweep(const Eigen::AlignedBox3d& bounds, unsigned seed)
      : RandomPlanarSweep(bounds, std::mt19937(seed)) {}
  RandomPlanarSweep(const Eigen::AlignedBox3d& bounds, std::mt19937 random)
      : RandomSweepPlane(bounds, random) {
    steps = 6 + static_cast<int>(std::uniform_real_distribution<double>(0.0, 1.0)(random) * 24);
  }
  // The sweep parameter of pose k (the blade's offset along `across` from the centre).
  double offset(int k) const { return -reach + (stop + reach) * k / steps; }
  // The blade through `middle`, parallel to `along`: three points, the middle one exact.
  BladePose through(const fem::Vec3& middle) const {
    return BladePose{{middle - reach * along, middle, middle + reach * along}};
  }
  std::vector<BladePose> poses() const {
    std::vector<BladePose> out;
    for (int k = 0; k <= steps; ++k) out.push_back(through(centre + offset(k) * across));
    return out;
  }
};

inline Eigen::AlignedBox3d bounds_of(const fem::TetMesh& mesh) {
  Eigen::AlignedBox3d bounds;
  bounds.setEmpty();
  for (const fem::Vec3& x : mesh.rest_positions()) bounds.extend(x);
  return bounds;
}

// Seeds 1..seeds_per_mesh on each mesh: a RandomPlanarSweep, then withdrawn; seed % (number of
// variants) picks the variant, seed % 4 the snap threshold.
inline SweepTotals check_random_non_progressive_sweeps(
    unsigned seeds_per_mesh, const std::vector<CutterVariant>& variants = {CutterVariant::hybrid, CutterVariant::mes}) {
  SweepTotals totals;
  for_each_sweep_mesh([&](const std::string& file, const fem::TetMesh& original) {
    const Eigen::AlignedBox3d bounds = bounds_of(original);
    for (unsigned seed = 1; seed <= seeds_per_mesh; ++seed) {
      const RandomPlanarSweep sweep(bounds, seed);
      const CutterVariant variant = variants[seed % variants.size()];
      const double snap_threshold = seed % 4 < 2 ? 0.0 : 0.15;
      fem::TetMesh mesh = original;
      const std::string context = file + " seed " + std::to_string(seed) + " (" +
                                  std::string(to_string(variant)) + ", snap " +
                                  std::to_string(snap_threshold) + ")";
      // The first failure on a mesh ends that mesh's seeds.
      if (!run_checked_sweep(mesh, sweep.poses(), variant, snap_threshold, context, totals)) break;
    }
  });
  return totals;
}

// Sweeps with exact contacts (the "grazing vertices, edges and faces"): the plane of a
// random face (v1, v2, v3) of the mesh near a random centre, the blade parallel to the face's edge
// v1 v2, swept across the plane. The blade has four points so that one pose runs exactly along
// that edge (its middle points are v1 and v2 themselves: the cutting edge lies on a mesh edge,
// the strips on both sides of that pose have mesh vertices as corners) and one pose runs exactly
// through v3; the strip between them lies in the face's plane (up to the rounding of the other
// blade points, as every pose does). No pose leaves the plane by more than rounding, so the cut
// does not bend (bent cuts inside a tet are a separate, known limit: cutting/README.md). Used by
// the census in real_mesh_sweep_long_test.cpp.
struct FacePlaneSweep {
  fem::Vec3 v1, v2, v3, along, across;
  double reach = 0, stop = 0;
  int steps = 0;
  int exact_poses = 0;

  FacePlaneSweep(const fem::TetMesh& mesh, const Eigen::AlignedBox3d& bounds, unsigned seed) {
    std::mt19937 random(seed);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    reach = bounds.sizes().norm();
    const fem::Vec3 centre =
        bounds.min() +
        (0.3 * fem::Vec3::Ones() + 0.4 * fem::Vec3(uniform(random), uniform(random), uniform(random)))
            .cwiseProduct(bounds.sizes());
    // The tet whose first node is nearest the centre; one of its faces at random.
    fem::TetId nearest = fem::kInvalidTet;
    double best = std::numeric_limits<double>::infinity();
    mesh.for_each_tet([&](fem::TetId t, const fem::TetNodes& nodes) {
      const double d = (mesh.rest_position(nodes[0]) - centre).squaredNorm();
      if (d < best) best = d, nearest = t;
    });
    const fem::TetNodes& tet = mesh.tet(nearest);
    const int skip = static_cast<int>(uniform(random) * 4) % 4;
    std::vector<fem::Vec3> face;
    for (int k = 0; k < 4; ++k)
      if (k != skip) face.push_back(mesh.rest_position(tet[static_cast<std::size_t>(k)]));
    v1 = face[0], v2 = face[1], v3 = face[2];
    along = (v2 - v1).normalized();
    across = (v3 - v1 - along.dot(v3 - v1) * along).normalized();
    stop = uniform(random) < 0.5 ? reach : (uniform(random) * 0.5) * reach;
    steps = 6 + static_cast<int>(uniform(random) * 24);
  }

  // The blade along `along` whose middle points are `a` and `b` (b - a parallel to `along`).
  BladePose through(const fem::Vec3& a, const fem::Vec3& b) const {
    return BladePose{{a - reach * along, a, b, b + reach * along}};
  }
  std::vector<BladePose> poses() {
    std::vector<std::pair<double, BladePose>> ordered;  // (offset along `across`, pose)
    const fem::Vec3 edge = v2 - v1;
    for (int k = 0; k <= steps; ++k) {
      const double s = -reach + (stop + reach) * k / steps;
      ordered.emplace_back(s, through(v1 + s * across, v1 + s * across + edge));
    }
    const double step_length = (stop + reach) / steps;
    exact_poses = 0;
    for (const auto& [s, pose] : {std::pair{0.0, through(v1, v2)},
                                  std::pair{across.dot(v3 - v1), through(v3, v3 + edge)}}) {
      const double phase = (s + reach) / step_length;
      if (s >= stop || std::abs(phase - std::round(phase)) < 0.1) continue;  // too near a pose
      ordered.emplace_back(s, pose);
      ++exact_poses;
    }
    std::sort(ordered.begin(), ordered.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<BladePose> out;
    for (auto& [s, pose] : ordered) out.push_back(std::move(pose));
    return out;
  }
};

// A random sweep whose strips bend and twist, replayable from its seed: the curved blade and the
// blade turned about its direction of travel that a hand holds. Like RandomPlanarSweep (random
// plane, centre in the middle 40 % of the box, 6 to 35 steps from outside, through the mesh or
// stopping midway), but with `bow` the blade has 1 to 3 segments bowed out of the plane by a
// parabola of standard deviation 0.3 reach at its middle; with `twist` it turns about the
// direction of travel by a random angle (standard deviation 0.6 rad) over the sweep, so that its
// far parts move across the plane (each step sweeps a twisted quad); with `pauses` a fifth of
// the poses repeat the one before; with `reversals` (and pauses) another 15 % step back by 0.3 of
// a step along the path (a hand going back and forth). Used by the bending-blade tests in real_mesh_cut_test.cpp and
// their census in real_mesh_sweep_long_test.cpp.
struct BendingBladeSweep : RandomSweepPlane {
  double bow = 0, twist = 0;
  int steps = 0, segments = 1;
  std::vector<double> progress;  // per pose, the sweep parameter in [0, 1]
  // With `short_blade`, the blade's last point (its tip) stops this far along `along` from the
  // sweep's line through the centre, within a quarter of the box's smallest side of it (inside the
  // box, as the centre lies in its middle 40 %), instead of reaching beyond the mesh.
  std::optional<double> tip;

  BendingBladeSweep(const Eigen::AlignedBox3d& bounds, unsigned seed, bool bowed, bool twisted, bool pauses,
                    bool reversals = false, bool short_blade = false)
      : BendingBladeSweep(bounds, std::mt19937(seed * 7919u + 13u), bowed, twisted, pauses, reversals,
                          short_blade) {}
  BendingBladeSweep(const Eigen::AlignedBox3d& bounds, std::mt19937 random, bool bowed, bool twisted,
                    bool pauses, bool reversals = false, bool short_blade = false)
      : RandomSweepPlane(bounds, random) {
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    steps = 6 + static_cast<int>(uniform(random) * 30);
    if (bowed) {
      segments = 1 + static_cast<int>(uniform(random) * 3);
      bow = 0.3 * gaussian(random);
    }
    if (twisted) twist = 0.6 * gaussian(random);
    for (int k = 0; k <= steps; ++k) {
      const double r = pauses && k > 0 && k < steps ? uniform(random) : 1.0;
      if (r < 0.2)
        progress.push_back(progress.back());
      else if (reversals && r < 0.35)
        progress.push_back(progress.back() - 0.3 / steps);
      else
        progress.push_back(static_cast<double>(k) / steps);
    }
    // Drawn last, so the other sweeps stay as they were.
    if (short_blade) tip = (uniform(random) - 0.5) * 0.5 * bounds.sizes().minCoeff();
  }
  BladePose at(double s) const {
    const fem::Vec3 middle = centre + (-reach + (stop + reach) * s) * across;
    const Eigen::AngleAxisd turn(twist * s, across);
    BladePose pose;
    for (int i = 0; i <= segments; ++i) {
      const double u = -1.0 + 2.0 * i / segments;
      const double reach_along = tip ? -reach + (*tip + reach) * (u + 1.0) / 2.0 : u * reach;
      pose.points.push_back(middle + turn * (reach_along * along + bow * reach * (1 - u * u) * normal));
    }
    return pose;
  }
  std::vector<BladePose> poses() const {
    std::vector<BladePose> out;
    for (double s : progress) out.push_back(at(s));
    return out;
  }
};

}  // namespace softcut::cutting
