#include "softcut/cutting/progressive_cutter.h"

#include <gtest/gtest.h>

#include "cut_checks.h"

#include <random>
#include <string>

#include "softcut/fem/mesh_generators.h"

namespace softcut::cutting {
namespace {

using testing::expect_valid;
using testing::tilted_blade;

fem::TetMesh box_4() {
  fem::BoxMeshSpec spec;
  spec.cells = {4, 4, 4};
  return fem::make_box_mesh(spec);
}

// The blade advances less than a cell per step, so tets are cut progressively: temporary
// sub-tets follow it (updates), are replaced at state changes (deletions), and the mesh is
// valid after every step.
TEST(ProgressiveCutter, SmallStepsCutProgressivelyAndEndInTwoPieces) {
  fem::TetMesh mesh = box_4();
  const double volume = mesh.total_volume();
  ProgressiveCutter cutter(mesh, ShortcutMode::off);
  const int steps = 10;
  for (int k = 0; k < steps; ++k) {
    const double y0 = -0.45 + 1.95 * k / steps, y1 = -0.45 + 1.95 * (k + 1) / steps;
    cutter.step(tilted_blade(y0), tilted_blade(y1));
    expect_valid(mesh, volume, "step " + std::to_string(k));
    if (k > 1 && k < steps - 3) {
      EXPECT_FALSE(cutter.penetrated().empty()) << "step " << k;
      EXPECT_EQ(mesh.connected_components().count, 1)
          << "step " << k;  // still joined ahead of the blade
    }
  }
  EXPECT_TRUE(cutter.penetrated().empty());  // the blade has left the box
  EXPECT_EQ(cutter.keep_back_size(), 0u);
  EXPECT_EQ(mesh.connected_components().count, 2);
  const CutterCounters& c = cutter.totals();
  RecordProperty("updates", c.temporary_updates);
  RecordProperty("deletions", c.temporary_deletions);
  RecordProperty("transitions", c.transitions);
  RecordProperty("tets", static_cast<int>(mesh.num_tets()));
  EXPECT_GT(c.temporary_updates, 0);
  EXPECT_GT(c.temporary_deletions, 0);
  EXPECT_GT(c.transitions, c.temporary_deletions);
  EXPECT_EQ(c.shortcuts, 0);

  // The end states take the same patterns as a one-step MES cut of the same plane.
  fem::TetMesh reference = box_4();
  SpatialGrid grid = SpatialGrid::over_mesh(reference, reference.rest_positions());
  cut_through(reference, grid, sweep(tilted_blade(-0.45), tilted_blade(1.5)));
  EXPECT_EQ(mesh.num_tets(), reference.num_tets());
}

// Steps much shorter than the tets: most steps only move the temporary front nodes (updates),
// the cheap operation the state machine exists for (the paper's Fig. 10).
TEST(ProgressiveCutter, TinyStepsAreMostlyUpdates) {
  fem::TetMesh mesh = box_4();
  const double volume = mesh.total_volume();
  ProgressiveCutter cutter(mesh, ShortcutMode::on);
  const int steps = 80;
  std::size_t moved = 0;
  for (int k = 0; k < steps; ++k) {
    const double y0 = -0.45 + 1.95 * k / steps, y1 = -0.45 + 1.95 * (k + 1) / steps;
    moved += cutter.step(tilted_blade(y0), tilted_blade(y1)).change.moved_nodes.size();
  }
  expect_valid(mesh, volume, "after the sweep");
  EXPECT_EQ(mesh.connected_components().count, 2);
  EXPECT_GT(cutter.totals().temporary_updates, cutter.totals().temporary_deletions);
  EXPECT_GT(moved, 0u);
  RecordProperty("updates", cutter.totals().temporary_updates);
  RecordProperty("deletions", cutter.totals().temporary_deletions);
}

// Steps longer than the tets: many tets go from uncut to cut through within one step, which the
// shortcut turns into one MES subdivision instead of replayed transitions.
TEST(ProgressiveCutter, ShortcutsReplaceTransitionsForTetsCutWithinOneStep) {
  CutterCounters with, without;
  std::size_t tets_with = 0, tets_without = 0;
  for (ShortcutMode mode : {ShortcutMode::on, ShortcutMode::off}) {
    fem::TetMesh mesh = box_4();
    const double volume = mesh.total_volume();
    ProgressiveCutter cutter(mesh, mode);
    const std::vector<double> depths{-0.45, 0.3, 0.95, 1.5};
    for (std::size_t k = 0; k + 1 < depths.size(); ++k) {
      cutter.step(tilted_blade(depths[k]), tilted_blade(depths[k + 1]));
      expect_valid(mesh, volume, "step " + std::to_string(k));
    }
    EXPECT_EQ(mesh.connected_components().count, 2);
    (mode == ShortcutMode::on ? with : without) = cutter.totals();
    (mode == ShortcutMode::on ? tets_with : tets_without) = mesh.num_tets();
  }
  EXPECT_GT(with.shortcuts, 0);
  EXPECT_EQ(without.shortcuts, 0);
  EXPECT_LT(with.transitions, without.transitions);
  EXPECT_EQ(tets_with, tets_without);  // MES and SS end patterns coincide (README, "SS patterns")
}

TEST(ProgressiveCutter, WithdrawingMidwayFreezesAPartialCut) {
  fem::TetMesh mesh = box_4();
  const double volume = mesh.total_volume();
  ProgressiveCutter cutter(mesh, ShortcutMode::on);
  cutter.step(tilted_blade(-0.45), tilted_blade(0.2));
  cutter.step(tilted_blade(0.2), tilted_blade(0.55));
  ASSERT_FALSE(cutter.penetrated().empty());
  const CutStepReport report = cutter.withdraw();
  expect_valid(mesh, volume, "after withdraw");
  EXPECT_TRUE(cutter.penetrated().empty());
  EXPECT_EQ(mesh.connected_components().count, 1);
  // Freezing keeps the temporary sub-tets: same topology, no deletion.
  EXPECT_EQ(report.counters.temporary_deletions, 0);
  EXPECT_GT(report.counters.transitions, 0);
}

// A second cut crossing the first (recursive cutting): the sub-tets of the first cut are ordinary
// tets again and are cut like any other. Two crossing planes through a box leave four pieces.
TEST(ProgressiveCutter, ACrossingSecondCutCutsTheFirstCutsSubTets) {
  fem::TetMesh mesh = box_4();
  const double volume = mesh.total_volume();
  ProgressiveCutter cutter(mesh, ShortcutMode::on);
  for (int k = 0; k < 5; ++k)
    cutter.step(tilted_blade(-0.45 + 0.39 * k), tilted_blade(-0.45 + 0.39 * (k + 1)));
  ASSERT_EQ(mesh.connected_components().count, 2);
  const std::size_t tets_after_first = mesh.num_tets();
  // The second blade lies in the plane y = 0.41 + 0.07 x - 0.04 z and sweeps along x.
  auto second = [](double x) {
    auto on_plane = [](double x_at, double z) {
      return Vec3(x_at, 0.41 + 0.07 * x_at - 0.04 * z, z);
    };
    return BladePose{{on_plane(x, -0.55), on_plane(x, 1.63)}};
  };
  for (int k = 0; k < 6; ++k) {
    cutter.step(second(-0.47 + 0.33 * k), second(-0.47 + 0.33 * (k + 1)));
    expect_valid(mesh, volume, "second cut step " + std::to_string(k));
  }
  EXPECT_TRUE(cutter.penetrated().empty());
  EXPECT_GT(mesh.num_tets(), tets_after_first);
  EXPECT_EQ(mesh.connected_components().count, 4);
}

// A step the cutter cannot represent is refused before any edit: here, after a full-length blade
// has cut into the box, a shorter blade jumps in beside it (its pose is not the last one), so the
// part of the old cutting edge beyond the new tip is front that no step carries on (the trail of
// cut_trail.h follows a continuous blade): a tet where the new blade meets the old cut holds one
// front point, which no state has.
TEST(ProgressiveCutter, ARefusedStepLeavesMeshAndCutterAsTheyWere) {
  fem::TetMesh mesh = box_4();
  const double volume = mesh.total_volume();
  ProgressiveCutter cutter(mesh, ShortcutMode::on);
  cutter.step(tilted_blade(-0.45), tilted_blade(0.3));
  const std::size_t tets = mesh.num_tets(), nodes = mesh.num_nodes();
  const auto penetrated = cutter.penetrated();
  auto on_plane = [](double y, double z) { return Vec3(0.37 + 0.1 * y + 0.05 * z, y, z); };
  const BladePose short_from{{on_plane(0.3, -0.5), on_plane(0.3, 0.61)}};
  const BladePose short_to{{on_plane(0.55, -0.5), on_plane(0.55, 0.61)}};
  try {
    cutter.step(short_from, short_to);
    ADD_FAILURE() << "a blade tip inside the box was accepted";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("tet ("), std::string::npos) << error.what();
  }
  EXPECT_EQ(mesh.num_tets(), tets);
  EXPECT_EQ(mesh.num_nodes(), nodes);
  EXPECT_EQ(cutter.penetrated(), penetrated);
  // The full-length blade carries on from where it was.
  cutter.step(tilted_blade(0.3), tilted_blade(1.5));
  expect_valid(mesh, volume, "after the refused step");
  EXPECT_EQ(mesh.connected_components().count, 2);
}

// Random planes, step counts and stops over a box and a beam; the mesh stays valid after every
// step. A failure prints its seed.
TEST(ProgressiveCutter, RandomProgressiveSweepsKeepTheMeshValid) {
  int through = 0, partial = 0, refused_steps = 0;
  for (unsigned seed = 1; seed <= 100; ++seed) {
    std::mt19937 random(seed);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    fem::BoxMeshSpec spec;
    spec.cells = {3, 4, 3};
    fem::TetMesh mesh = seed % 2 ? fem::make_box_mesh(spec) : fem::make_beam_mesh(1);
    const double volume = mesh.total_volume();
    Eigen::AlignedBox3d bounds;
    bounds.setEmpty();
    for (const fem::Vec3& x : mesh.rest_positions()) bounds.extend(x);
    const fem::Vec3 centre =
        bounds.min() +
        fem::Vec3(uniform(random), uniform(random), uniform(random)).cwiseProduct(bounds.sizes());
    std::normal_distribution<double> gaussian;
    const fem::Vec3 normal =
        fem::Vec3(gaussian(random), gaussian(random), gaussian(random)).normalized();
    const fem::Vec3 along = normal.unitOrthogonal(), across = normal.cross(along);
    const double reach = bounds.sizes().norm();
    const bool goes_through = uniform(random) < 0.5;
    const double stop = goes_through ? 1.2 * reach : (uniform(random) * 0.6 - 0.3) * reach;
    const int steps = 1 + static_cast<int>(uniform(random) * 8);
    auto pose = [&](double s) {
      return BladePose{{centre + s * across - reach * along, centre + s * across + reach * along}};
    };
    ProgressiveCutter cutter(mesh, seed % 3 ? ShortcutMode::on : ShortcutMode::off);
    try {
      for (int k = 0; k < steps; ++k) {
        const double s0 = -1.2 * reach + (stop + 1.2 * reach) * k / steps;
        const double s1 = -1.2 * reach + (stop + 1.2 * reach) * (k + 1) / steps;
        const CutStepReport report = cutter.step(pose(s0), pose(s1));
        expect_valid(mesh, volume, "seed " + std::to_string(seed) + " step " + std::to_string(k));
        // What the FEM receives keeps its contract (node ids, parents, weights, tet lists).
        const auto problems = fem::check_topology_change(mesh, to_fem_change(report.change, mesh));
        ASSERT_TRUE(problems.empty()) << "seed " << seed << " step " << k << ": " << problems.front();
      }
      const bool was_inside = !cutter.penetrated().empty();
      cutter.withdraw();
      expect_valid(mesh, volume, "seed " + std::to_string(seed) + " withdrawn");
      // The meshes are convex: a planar crack separates them exactly when something was cut
      // and the blade ended outside (a stop "midway" along a thin beam may still be beyond it).
      const bool cut_something = cutter.totals().tets_added > 0;
      if (goes_through) {
        EXPECT_FALSE(was_inside) << "seed " << seed;
      }
      EXPECT_EQ(mesh.connected_components().count, cut_something && !was_inside ? 2 : 1)
          << "seed " << seed;
      through += cut_something && !was_inside;
      partial += was_inside;
    } catch (const std::runtime_error& refused) {
      ++refused_steps;
      ADD_FAILURE() << "a step was refused (exact contacts are perturbed, never refused): "
          << "seed " << seed << ": " << refused.what();
    }
  }
  RecordProperty("through", through);
  RecordProperty("partial", partial);
  RecordProperty("refused", refused_steps);
  EXPECT_GT(through, 25);
  EXPECT_GT(partial, 12);
  EXPECT_EQ(refused_steps, 0);
}

}  // namespace
}  // namespace softcut::cutting
