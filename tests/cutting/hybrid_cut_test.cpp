// The hybrid variant (CoreFronts::frozen): core front nodes stay in place between state changes,
// hull ones follow the blade. Same topology as progressive cutting everywhere, valid after
// every step.
#include <gtest/gtest.h>

#include "cut_checks.h"

#include <random>
#include <string>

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

TEST(HybridCut, FrozenCoreFrontsGiveTheProgressiveTopologyWithFewerMovedNodes) {
  for (const ShortcutMode shortcuts : {ShortcutMode::off, ShortcutMode::on}) {
    int moved[2] = {0, 0};
    std::size_t tets[2] = {0, 0};
    int frozen = 0;
    for (const CoreFronts core : {CoreFronts::follow, CoreFronts::frozen}) {
      const int variant = core == CoreFronts::frozen;
      fem::TetMesh mesh = box_mesh(6);
      const double volume = mesh.total_volume();
      ProgressiveCutter cutter(mesh, shortcuts, {}, core);
      const int steps = 40;
      for (int k = 0; k < steps; ++k) {
        const std::string context = "variant " + std::to_string(variant) + " step " + std::to_string(k);
        const double y0 = -0.45 + 1.95 * k / steps, y1 = -0.45 + 1.95 * (k + 1) / steps;
        const CutStepReport report = cutter.step(tilted_blade(y0), tilted_blade(y1));
        expect_valid(mesh, volume, context);
        const auto problems = fem::check_topology_change(mesh, to_fem_change(report.change, mesh));
        ASSERT_TRUE(problems.empty()) << context << ": " << problems.front();
        moved[variant] += static_cast<int>(report.change.moved_nodes.size());
      }
      EXPECT_EQ(mesh.connected_components().count, 2);
      tets[variant] = mesh.num_tets();
      if (variant) frozen = cutter.totals().frozen_fronts;
      else EXPECT_EQ(cutter.totals().frozen_fronts, 0);
    }
    // Decisions never look at front nodes, so both variants make the same sub-tets.
    EXPECT_EQ(tets[0], tets[1]);
    EXPECT_GT(frozen, 0);
    EXPECT_EQ(moved[1], moved[0] - frozen);
    RecordProperty(shortcuts == ShortcutMode::on ? "moved_follow_shortcuts" : "moved_follow",
                   moved[0]);
    RecordProperty(shortcuts == ShortcutMode::on ? "frozen_shortcuts" : "frozen", frozen);
  }
}

// Random planes over a box with a core, many small steps, through or withdrawn midway: valid
// after every step. A failure prints its seed.
TEST(HybridCut, RandomSweepsWithFrozenCoreFrontsKeepTheMeshValid) {
  int frozen = 0, refused = 0;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    const RandomSweep sweep = random_sweep(seed);
    fem::TetMesh mesh = sweep_box();
    const double volume = mesh.total_volume();
    ProgressiveCutter cutter(mesh, seed % 2 ? ShortcutMode::on : ShortcutMode::off, {},
                             CoreFronts::frozen);
    try {
      for (int k = 0; k < sweep.steps; ++k) {
        const CutStepReport report = cutter.step(sweep.pose(k), sweep.pose(k + 1));
        expect_valid(mesh, volume, "seed " + std::to_string(seed) + " step " + std::to_string(k));
        const auto problems = fem::check_topology_change(mesh, to_fem_change(report.change, mesh));
        ASSERT_TRUE(problems.empty()) << "seed " << seed << " step " << k << ": " << problems.front();
      }
      cutter.withdraw();
      expect_valid(mesh, volume, "seed " + std::to_string(seed) + " withdrawn");
    } catch (const std::runtime_error& error) {
      ++refused;
      ADD_FAILURE() << "a step was refused (exact contacts are perturbed, never refused): "
          << "seed " << seed << ": " << error.what();
    }
    frozen += cutter.totals().frozen_fronts;
  }
  EXPECT_GT(frozen, 0);
  EXPECT_EQ(refused, 0);
}

}  // namespace
}  // namespace softcut::cutting
