// The paper's hybrid (NonProgressiveCutter with HullCutting::progressive): hull tets cut
// progressively, core tets once after the blade has left them. Valid after every step, the
// progressive cut's tets at the end, fewer during the cut, and a lag in the core only (Fig. 12c).
#include <gtest/gtest.h>

#include "cut_checks.h"

#include <random>
#include <string>

#include "softcut/cutting/non_progressive_cutter.h"
#include "softcut/cutting/progressive_cutter.h"
#include "softcut/fem/mesh_generators.h"
#include "softcut/fem/topology_change.h"

namespace softcut::cutting {
namespace {

using testing::expect_valid;
using testing::box_mesh;
using testing::random_sweep;
using testing::RandomSweep;
using testing::sweep_box;
using testing::tilted_blade;

TEST(Hybrid, HullProgressiveCoreNonProgressiveValidAfterEveryStep) {
  const int steps = 40;
  const auto y_at = [&](int k) { return -0.45 + 1.95 * k / steps; };
  fem::TetMesh reference = box_mesh(6);
  ProgressiveCutter progressive(reference, ShortcutMode::on);
  fem::TetMesh mesh = box_mesh(6);
  const double volume = mesh.total_volume();
  NonProgressiveCutter hybrid(mesh, {}, 0.0, HullCutting::progressive);
  long long tets_progressive = 0, tets_hybrid = 0;
  double worst_hull_lag = 0.0, worst_core_lag = 0.0;
  // Surface points: on an edge or face with a boundary node; core points: two edges deep or more.
  const std::vector<int> depth = surface_depth(mesh, 2);
  const auto farthest = [&](const fem::TetMesh& m, const std::vector<IncisionPoint>& points, bool surface) {
    double y = -1e9;
    for (const IncisionPoint& p : points)
      if ((depth_of(p, depth) == 0) == surface && (surface || depth_of(p, depth) >= 2))
        y = std::max(y, m.rest_position(p.node).y());
    return y;
  };
  for (int k = 0; k < steps; ++k) {
    const std::string context = "step " + std::to_string(k);
    progressive.step(tilted_blade(y_at(k)), tilted_blade(y_at(k + 1)));
    const CutStepReport report = hybrid.step(tilted_blade(y_at(k)), tilted_blade(y_at(k + 1)));
    expect_valid(mesh, volume, context);
    const auto problems = fem::check_topology_change(mesh, to_fem_change(report.change, mesh));
    ASSERT_TRUE(problems.empty()) << context << ": " << problems.front();
    tets_progressive += static_cast<long long>(reference.num_tets());
    tets_hybrid += static_cast<long long>(mesh.num_tets());
    // While the blade is inside (y in [0.2, 0.8]): the hull incision keeps up with the blade, the
    // core's lags.
    if (y_at(k + 1) > 0.2 && y_at(k + 1) < 0.8) {
      const auto points = hybrid.open_incision();
      worst_hull_lag = std::max(worst_hull_lag, y_at(k + 1) - farthest(mesh, points, true));
      worst_core_lag = std::max(worst_core_lag, y_at(k + 1) - farthest(mesh, points, false));
    }
  }
  EXPECT_EQ(mesh.connected_components().count, 2);
  EXPECT_EQ(mesh.num_tets(), reference.num_tets());
  EXPECT_LT(tets_hybrid, tets_progressive);
  EXPECT_GT(hybrid.totals().temporary_updates, 0);  // hull front nodes followed the blade
  EXPECT_GT(hybrid.totals().conformity_refinements, 0);
  // The blade's tilt (0.1 per unit across the box) bounds the hull lag; the core lags by at
  // least a third of a 1/6 cell at its worst.
  EXPECT_LT(worst_hull_lag, 0.1);
  EXPECT_GT(worst_core_lag, worst_hull_lag + 1.0 / 18.0);
  RecordProperty("worst_hull_lag_x1000", static_cast<int>(1000 * worst_hull_lag));
  RecordProperty("worst_core_lag_x1000", static_cast<int>(1000 * worst_core_lag));
}

// Random sweeps, through or withdrawn, with and without core snapping: valid after every step,
// and without snapping the progressive cut's tets at the end. A failure prints its seed.
TEST(Hybrid, RandomSweepsKeepTheMeshValid) {
  int refused = 0, compared = 0, invalid = 0, promoted = 0;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    const RandomSweep sweep = random_sweep(seed);
    const int steps = sweep.steps;
    const auto pose = [&](int k) { return sweep.pose(k); };
    const double snap = seed % 3 == 0 ? 0.15 : 0.0;
    fem::TetMesh mesh = sweep_box();
    fem::TetMesh reference = mesh;
    const double volume = mesh.total_volume();
    NonProgressiveCutter hybrid(mesh, {}, snap, HullCutting::progressive);
    ProgressiveCutter progressive(reference, ShortcutMode::on);
    try {
      for (int k = 0; k < steps; ++k) {
        progressive.step(pose(k), pose(k + 1));
        const CutStepReport report = hybrid.step(pose(k), pose(k + 1));
        const std::string context = "seed " + std::to_string(seed) + " step " + std::to_string(k);
        for (const auto& violation : mesh.validate()) {
          ADD_FAILURE() << context << ": " << violation.message;
          ++invalid;
        }
        if (snap == 0.0) {
          EXPECT_NEAR(mesh.total_volume(), volume, 1e-12 * volume) << context;
        }
        const auto problems = fem::check_topology_change(mesh, to_fem_change(report.change, mesh));
        ASSERT_TRUE(problems.empty()) << context << ": " << problems.front();
      }
      progressive.withdraw();
      const auto report = hybrid.withdraw();
      const auto violations = mesh.validate();
      ASSERT_TRUE(violations.empty()) << "seed " << seed << " withdrawn: " << violations.front().message;
      ASSERT_TRUE(fem::check_topology_change(mesh, to_fem_change(report.change, mesh)).empty());
      mesh.for_each_tet([&](fem::TetId t, const fem::TetNodes&) {
        ASSERT_GT(mesh.signed_volume(t), 0.0) << "seed " << seed << " tet " << t;
      });
      EXPECT_EQ(mesh.connected_components().count, reference.connected_components().count)
          << "seed " << seed;
      if (snap == 0.0) {
        EXPECT_EQ(mesh.num_tets(), reference.num_tets()) << "seed " << seed;
        ++compared;
      }
    } catch (const std::runtime_error& error) {
      ++refused;
      ADD_FAILURE() << "a step was refused (exact contacts are perturbed, never refused): "
          << "seed " << seed << ": " << error.what();
    }
    promoted += hybrid.promoted_core_tets();
  }
  EXPECT_EQ(refused, 0);
  EXPECT_GE(compared, 24);
  EXPECT_EQ(invalid, 0);
  RecordProperty("promoted_core_tets", promoted);
}

}  // namespace
}  // namespace softcut::cutting
