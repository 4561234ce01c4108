// Snapping in non-progressive cutting: a vertex within delta of a crossing moves onto the cut and
// is duplicated; the tets around it are cut by snapped_cut_pattern. Valid after every step, fewer
// and better-shaped tets than without snapping.
#include <gtest/gtest.h>

#include "cut_checks.h"

#include <algorithm>
#include <array>
#include <random>
#include <string>

#include "softcut/cutting/cutter_variant.h"
#include "softcut/cutting/non_progressive_cutter.h"
#include "softcut/cutting/progressive_cutter.h"
#include "softcut/cutting/snapped_cut_pattern.h"
#include "softcut/fem/mesh_generators.h"
#include "softcut/fem/mesh_quality.h"
#include "softcut/fem/tet_quality.h"
#include "softcut/fem/topology_change.h"

namespace softcut::cutting {
namespace {

using testing::box_mesh;
using testing::random_sweep;
using testing::RandomSweep;
using testing::sweep_box;
using testing::tilted_blade;

// Random tets cut by random planes through one or two of their vertices (moved onto the plane):
// every sub-tet positive, volumes summing to the tet's, both sides present when the plane
// separates two vertices, the tet whole otherwise.
TEST(SnappedCutPattern, CutsThroughVerticesIntoPositivePiecesThatFillTheTet) {
  std::mt19937 random(11);
  std::normal_distribution<double> gaussian;
  int split = 0, whole = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    std::array<fem::Vec3, 4> x;
    for (auto& p : x) p = fem::Vec3(gaussian(random), gaussian(random), gaussian(random));
    if ((x[1] - x[0]).cross(x[2] - x[0]).dot(x[3] - x[0]) < 0) std::swap(x[2], x[3]);
    const int on_cut = 1 + trial % 2;
    // The vertices on the plane: i0, and i1 for two (random local vertices).
    std::array<int, 4> order{0, 1, 2, 3};
    std::shuffle(order.begin(), order.end(), random);
    const int i0 = order[0], i1 = order[1];
    const fem::Vec3 origin = x[static_cast<std::size_t>(i0)];
    fem::Vec3 n = fem::Vec3(gaussian(random), gaussian(random), gaussian(random)).normalized();
    if (on_cut == 2) {
      const fem::Vec3 d = (x[static_cast<std::size_t>(i1)] - origin).normalized();
      n = (n - n.dot(d) * d).normalized();  // the plane holds x[i0] and x[i1]
    }
    std::array<int, 4> side{};
    for (int v = 0; v < 4; ++v)
      if (v != i0 && (on_cut == 1 || v != i1))
        side[static_cast<std::size_t>(v)] = n.dot(x[static_cast<std::size_t>(v)] - origin) > 0 ? 1 : -1;
    std::array<fem::Vec3, 10> positions;
    for (int v = 0; v < 4; ++v) positions[static_cast<std::size_t>(v)] = x[static_cast<std::size_t>(v)];
    for (int e = 0; e < 6; ++e) {
      const auto [a, b] = fem::kLocalEdgeVertices[static_cast<std::size_t>(e)];
      const fem::Vec3& xa = x[static_cast<std::size_t>(a)];
      const fem::Vec3& xb = x[static_cast<std::size_t>(b)];
      const double da = n.dot(xa - origin), db = n.dot(xb - origin);
      positions[static_cast<std::size_t>(4 + e)] =
          side[static_cast<std::size_t>(a)] * side[static_cast<std::size_t>(b)] < 0
              ? fem::Vec3(xa + da / (da - db) * (xb - xa))
              : fem::Vec3::Zero();
    }
    const double volume = (x[1] - x[0]).cross(x[2] - x[0]).dot(x[3] - x[0]) / 6.0;
    if (volume < 1e-3) continue;
    // Random id order: the ranks decide the apex and the fans.
    fem::TetNodes ids{3, 17, 8, 11};
    std::shuffle(ids.begin(), ids.end(), random);
    const SnappedCutPattern pattern =
        snapped_cut_pattern(ids, side, std::span<const fem::Vec3, 10>(positions));
    double sum = 0.0;
    bool above = false, below = false;
    for (const auto& tet : pattern.tets) {
      std::array<fem::Vec3, 4> c;
      for (std::size_t k = 0; k < 4; ++k) {
        const SnappedNode& node = tet[k];
        if (node.kind == SnappedNodeKind::edge_point) {
          int e = 0;
          while (!((fem::kLocalEdgeVertices[static_cast<std::size_t>(e)][0] == node.a &&
                    fem::kLocalEdgeVertices[static_cast<std::size_t>(e)][1] == node.b) ||
                   (fem::kLocalEdgeVertices[static_cast<std::size_t>(e)][0] == node.b &&
                    fem::kLocalEdgeVertices[static_cast<std::size_t>(e)][1] == node.a)))
            ++e;
          c[k] = positions[static_cast<std::size_t>(4 + e)];
        } else {
          c[k] = positions[static_cast<std::size_t>(node.a)];
        }
        if (node.kind == SnappedNodeKind::vertex) {
          above = above || side[static_cast<std::size_t>(node.a)] > 0;
          below = below || side[static_cast<std::size_t>(node.a)] < 0;
        }
      }
      const double v = fem::tet_quality(c[0], c[1], c[2], c[3]).signed_volume;
      ASSERT_GT(v, 0.0) << "trial " << trial;
      sum += v;
    }
    // Rounding only (a handful of sub-tets); 1e-12 as the cutters' volume checks.
    EXPECT_NEAR(sum, volume, 1e-12 * volume) << "trial " << trial;
    const bool separated = std::count(side.begin(), side.end(), 1) && std::count(side.begin(), side.end(), -1);
    EXPECT_EQ(above && below, separated) << "trial " << trial;
    if (separated) {
      ++split;
      // One vertex on the cut: 3 sub-tets (a tet and a pyramid's two), or 2 + 2 when the plane
      // cuts the opposite face's edges to two vertices; two on the cut: 2.
      EXPECT_EQ(pattern.tets.size(), on_cut == 2 ? 2u : (std::count(side.begin(), side.end(), 1) == 1 ||
                                                         std::count(side.begin(), side.end(), -1) == 1 ? 3u : 4u))
          << "trial " << trial;
    } else {
      ++whole;
      EXPECT_EQ(pattern.tets.size(), 1u);
    }
  }
  EXPECT_GT(split, 1000);
  EXPECT_GT(whole, 100);
}

void expect_valid_mesh(const fem::TetMesh& mesh, const std::string& context) {
  const auto violations = mesh.validate();
  ASSERT_TRUE(violations.empty()) << context << ": " << violations.front().message;
  mesh.for_each_tet([&](fem::TetId t, const fem::TetNodes&) {
    ASSERT_GT(mesh.signed_volume(t), 0.0) << context << " tet " << t;
  });
}

double min_mean_ratio(const fem::TetMesh& mesh) {
  double worst = 1.0;
  mesh.for_each_tet([&](fem::TetId, const fem::TetNodes& n) {
    const auto p = [&](int k) { return mesh.rest_position(n[static_cast<std::size_t>(k)]); };
    worst = std::min(worst, fem::tet_quality(p(0), p(1), p(2), p(3)).mean_ratio);
  });
  return worst;
}

// The same 40-step cut with 0 %, 5 % and 15 % snapping, for mes and the two progressive variants
// (which snap on the non-progressive machinery with every tet progressive): valid after every
// step, two pieces; snapping leaves fewer tets and a better worst tet, more so at 15 %.
TEST(Snapping, FewerAndBetterTetsWithAGrowingThreshold) {
  const int steps = 40;
  for (const CutterVariant variant :
       {CutterVariant::mes, CutterVariant::progressive_ss_shortcut, CutterVariant::progressive_ss}) {
    std::size_t tets[3] = {0, 0, 0};
    double worst[3] = {0, 0, 0};
    int snapped[3] = {0, 0, 0};
    const double thresholds[3] = {0.0, 0.05, 0.15};
    for (int k = 0; k < 3; ++k) {
      fem::TetMesh mesh = box_mesh(6);
      const double volume = mesh.total_volume();
      Cutter cutter(variant, mesh, {}, thresholds[k]);
      for (int s = 0; s < steps; ++s) {
        const std::string context = std::string(to_string(variant)) + " delta " +
                                    std::to_string(thresholds[k]) + " step " + std::to_string(s);
        const auto report = cutter.step(tilted_blade(-0.45 + 1.95 * s / steps),
                                        tilted_blade(-0.45 + 1.95 * (s + 1) / steps));
        expect_valid_mesh(mesh, context);
        const auto problems = fem::check_topology_change(mesh, to_fem_change(report.change, mesh));
        ASSERT_TRUE(problems.empty()) << context << ": " << problems.front();
      }
      EXPECT_EQ(mesh.connected_components().count, 2) << to_string(variant);
      // The tilted plane crosses the box's faces too, so boundary vertices move onto it: the
      // volume changes by the slivers moved across, bounded by delta times a cell's volume per
      // vertex.
      EXPECT_NEAR(mesh.total_volume(), volume, 0.01 * volume) << to_string(variant);
      tets[k] = mesh.num_tets();
      worst[k] = min_mean_ratio(mesh);
      snapped[k] = cutter.totals().snapped_vertices;
    }
    const std::string name(to_string(variant));
    EXPECT_EQ(snapped[0], 0) << name;
    EXPECT_GT(snapped[1], 0) << name;
    EXPECT_GT(snapped[2], snapped[1]) << name;
    EXPECT_LT(tets[1], tets[0]) << name;
    EXPECT_LT(tets[2], tets[1]) << name;
    EXPECT_GE(worst[1], worst[0]) << name;
    EXPECT_GE(worst[2], std::min(worst[1], NonProgressiveCutter::kSnapQualityFloor)) << name;
    RecordProperty("tets_0_5_15_" + name,
                   std::to_string(tets[0]) + " " + std::to_string(tets[1]) + " " + std::to_string(tets[2]));
    RecordProperty("worst_mean_ratio_0_5_15_" + name,
                   std::to_string(worst[0]) + " " + std::to_string(worst[1]) + " " + std::to_string(worst[2]));
  }
}

// Every tet progressive on the non-progressive machinery (what the progressive variants snap on)
// cuts as ProgressiveCutter does without snapping: after each step of random sweeps the same tet
// count, and at the end the same pieces; the incision opens behind the blade (no joined point
// stays joined after any step).
TEST(Snapping, EveryTetProgressiveCutsAsTheProgressiveCutter) {
  int compared = 0;
  for (unsigned seed = 1; seed <= 30; ++seed) {
    const RandomSweep sweep = random_sweep(seed);
    fem::TetMesh mesh = sweep_box(), reference = sweep_box();
    NonProgressiveCutter everywhere(mesh, {}, 0.0, HullCutting::everywhere, ShortcutMode::on);
    ProgressiveCutter progressive(reference, ShortcutMode::on);
    try {
      for (int k = 0; k < sweep.steps; ++k) {
        progressive.step(sweep.pose(k), sweep.pose(k + 1));
        everywhere.step(sweep.pose(k), sweep.pose(k + 1));
        const std::string context = "seed " + std::to_string(seed) + " step " + std::to_string(k);
        expect_valid_mesh(mesh, context);
        ASSERT_EQ(mesh.num_tets(), reference.num_tets()) << context;
        ASSERT_EQ(everywhere.joined_edge_count(), 0u) << context;  // open right behind the blade
      }
      everywhere.withdraw();
      progressive.withdraw();
      expect_valid_mesh(mesh, "seed " + std::to_string(seed) + " withdrawn");
      EXPECT_EQ(mesh.num_tets(), reference.num_tets()) << "seed " << seed;
      EXPECT_EQ(mesh.connected_components().count, reference.connected_components().count) << "seed " << seed;
      ++compared;
    } catch (const std::runtime_error& error) {
      ADD_FAILURE() << "a step was refused (exact contacts are perturbed, never refused): "
          << "seed " << seed << ": " << error.what();
    }
  }
  EXPECT_GE(compared, 28);
}

// Random sweeps with snapping, through or withdrawn midway: valid after every step. A failure
// prints its seed.
TEST(Snapping, RandomSweepsKeepTheMeshValid) {
  int refused = 0, snapped = 0;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    const RandomSweep sweep = random_sweep(seed);
    const int steps = sweep.steps;
    const auto pose = [&](int k) { return sweep.pose(k); };
    fem::TetMesh mesh = sweep_box();
    // mes, progressive-ss-shortcut and progressive-ss in turn.
    const CutterVariant variant = std::array{CutterVariant::mes, CutterVariant::progressive_ss_shortcut,
                                             CutterVariant::progressive_ss}[seed % 3];
    Cutter cutter(variant, mesh, {}, seed % 2 ? 0.15 : 0.05);
    try {
      for (int k = 0; k < steps; ++k) {
        const CutStepReport report = cutter.step(pose(k), pose(k + 1));
        const std::string context = std::string(to_string(variant)) + " seed " + std::to_string(seed) +
                                    " step " + std::to_string(k);
        expect_valid_mesh(mesh, context);
        const auto problems = fem::check_topology_change(mesh, to_fem_change(report.change, mesh));
        ASSERT_TRUE(problems.empty()) << context << ": " << problems.front();
      }
      const auto report = cutter.withdraw();
      expect_valid_mesh(mesh, "seed " + std::to_string(seed) + " withdrawn");
      ASSERT_TRUE(fem::check_topology_change(mesh, to_fem_change(report.change, mesh)).empty());
    } catch (const std::runtime_error& error) {
      ++refused;
      ADD_FAILURE() << "a step was refused (exact contacts are perturbed, never refused): "
          << "seed " << seed << ": " << error.what();
    }
    snapped += cutter.totals().snapped_vertices;
  }
  EXPECT_EQ(refused, 0);
  EXPECT_GT(snapped, 0);
}

// A cut tet waits in the cutter's books while one of its vertices is a snap candidate; a refused
// snap must release it too, or a later cut through it is refused as unfinished. At 30 % many
// snaps are refused (quality floor, folds): after the cut and the withdrawal nothing is left
// unopened.
TEST(Snapping, RefusedSnapsLeaveNoTetUnfinished) {
  int refused = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const RandomSweep sweep = random_sweep(seed);
    fem::TetMesh mesh = sweep_box();
    NonProgressiveCutter cutter(mesh, {}, 0.3);
    try {
      for (int k = 0; k < sweep.steps; ++k) cutter.step(sweep.pose(k), sweep.pose(k + 1));
      cutter.withdraw();
    } catch (const std::runtime_error& error) {
      ADD_FAILURE() << "a step was refused (exact contacts are perturbed, never refused): " << "seed " << seed << ": " << error.what();
      continue;
    }
    refused += cutter.totals().snaps_refused;
    EXPECT_EQ(cutter.unopened_count(), 0u) << "seed " << seed;
    EXPECT_EQ(cutter.joined_edge_count(), 0u) << "seed " << seed;
  }
  EXPECT_GT(refused, 0);  // the case this test is about happened
}

// A crossing second cut (recursive cutting) with snapping: once the first cut around a snapped
// vertex is finished, the vertex and its copy are ordinary (retire_finished_snaps), so the second
// blade cuts their tets like any other. Before, every step that reached a tet around a snapped
// vertex was refused (the fuzzing of session 7: 120 of 400 crossing cuts of liver2 and bar-2523;
// these four variants at 15 and 30 % on the 6^3 box were all refused). Four pieces, valid after
// every step, and the snaps of the second cut are made too.
TEST(Snapping, ACrossingSecondCutCutsThroughTheFirstCutsSnappedVertices) {
  auto second = [](double y) {
    auto on = [](double x, double y_at) { return fem::Vec3(x, y_at, 0.53 + 0.07 * x + 0.04 * y_at); };
    return BladePose{{on(-0.5, y), on(1.6, y)}};
  };
  constexpr int kSteps = 10;
  int second_cut_snaps = 0;
  for (const CutterVariant variant : {CutterVariant::mes, CutterVariant::hybrid, CutterVariant::progressive_ss,
                                      CutterVariant::progressive_ss_shortcut})
    for (const double threshold : {0.15, 0.3}) {
      const std::string context = std::string(to_string(variant)) + " at " + std::to_string(threshold);
      fem::TetMesh mesh = box_mesh(6);
      Cutter cutter(variant, mesh, {}, threshold);
      for (int k = 0; k < kSteps; ++k)
        cutter.step(tilted_blade(-0.45 + 1.95 * k / kSteps), tilted_blade(-0.45 + 1.95 * (k + 1) / kSteps));
      cutter.withdraw();
      const int first_snaps = cutter.totals().snapped_vertices;
      ASSERT_GT(first_snaps, 0) << context;
      ASSERT_EQ(mesh.connected_components().count, 2) << context;
      for (int k = 0; k < kSteps; ++k) {
        ASSERT_NO_THROW(cutter.step(second(-0.45 + 1.95 * k / kSteps), second(-0.45 + 1.95 * (k + 1) / kSteps)))
            << context << ", second cut step " << k;
        const auto violations = mesh.validate();
        ASSERT_TRUE(violations.empty()) << context << ", second cut step " << k << ": " << violations.front().message;
      }
      cutter.withdraw();
      EXPECT_TRUE(mesh.validate().empty()) << context;
      EXPECT_EQ(mesh.connected_components().count, 4) << context;
      second_cut_snaps += cutter.totals().snapped_vertices - first_snaps;
    }
  EXPECT_GT(second_cut_snaps, 0);  // the second cut snaps as well (not the hybrid's at 15 %: its core)
}

TEST(Snapping, BaselinesDoNotSnapAndThresholdsAreChecked) {
  fem::TetMesh mesh = box_mesh(6);
  EXPECT_THROW(Cutter(CutterVariant::element_deletion, mesh, {}, 0.05), std::invalid_argument);
  EXPECT_THROW(Cutter(CutterVariant::nearest_node, mesh, {}, 0.05), std::invalid_argument);
  EXPECT_THROW(Cutter(CutterVariant::progressive_ss, mesh, {}, 0.5), std::invalid_argument);
  EXPECT_NO_THROW(Cutter(CutterVariant::progressive_ss, mesh, {}, 0.05));
  EXPECT_THROW(Cutter(CutterVariant::mes, mesh, {}, 0.5), std::invalid_argument);
  EXPECT_THROW(Cutter(CutterVariant::mes, mesh, {}, -0.1), std::invalid_argument);
  EXPECT_NO_THROW(Cutter(CutterVariant::mes, mesh, {}, 0.15));
}

}  // namespace
}  // namespace softcut::cutting
