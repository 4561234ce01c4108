// The incision lag metric (Fig. 12): on a box cut by a straight blade, non-progressive cutting
// (mes) lags behind the blade at the surface, progressive cutting does not, and the hybrid lags
// only deep in the core.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "softcut/coupling/incision_lag.h"
#include "softcut/coupling/simulation.h"
#include "softcut/fem/mesh_generators.h"

namespace softcut::coupling {
namespace {

TEST(IncisionLag, MeasuresTheOpenIncisionBehindTheFarthestCrossingPerDepth) {
  // Nodes 0 (surface), 1, 2 (deep) at y = 0, 1, 1; open points 3 (on edge 0-1, y = 0.3) and 4
  // (on edge 1-2, y = 0.1); crossings of edge 0-1 at y = 0.5 and of edge 1-2 at y = 0.9 (x
  // varies along 1-2 only).
  const std::vector<int> depth{0, 2, 2};
  Eigen::VectorXd positions(15);
  positions << 0, 0, 0, 0, 1, 0, 1, 1, 0, 0, 0.3, 0, 0, 0.1, 0;
  const std::vector<cutting::IncisionPoint> open{{3, {0, 1, fem::kInvalidNode}},
                                                 {4, {1, 2, fem::kInvalidNode}}};
  const std::vector<cutting::EdgeCrossing> crossings{{{0, 1}, 0.5}, {{1, 2}, 0.3}};
  // Nodes 1 and 2 both at y = 1: the crossing of 1-2 is at y = 1, open to 0.1.
  const IncisionLag lag = incision_lag(open, crossings, depth, positions, Eigen::Vector3d(0, 0.1, 0));
  EXPECT_NEAR(lag.surface, 0.2, 1e-15);  // crossed to 0.5, open to 0.3
  EXPECT_NEAR(lag.core, 0.9, 1e-15);
  // Nothing open: the lag is all the cut has crossed (edge 0-1 at y = 0.2 to edge 0-2 at 0.5).
  const std::vector<cutting::EdgeCrossing> two{{{0, 1}, 0.2}, {{0, 2}, 0.5}};
  EXPECT_NEAR(incision_lag({}, two, depth, positions, Eigen::Vector3d(0, 1, 0)).surface, 0.3, 1e-15);
  EXPECT_TRUE(std::isnan(incision_lag(open, crossings, depth, positions, Eigen::Vector3d::Zero()).surface));
  EXPECT_TRUE(std::isnan(incision_lag(open, {}, depth, positions, Eigen::Vector3d(0, 1, 0)).core));
}

// A 6 x 6 x 6 box cut by the tilted plane x = 0.37 + 0.1 y + 0.05 z moving along +y through
// it in 40 steps of 0.01 s (backward Euler, node 0 held).
std::unique_ptr<Simulation> box_cut(const std::string& variant) {
  fem::BoxMeshSpec spec;
  spec.cells = {6, 6, 6};
  SimulationSetup setup;
  setup.dt = 0.01;
  setup.integrator = "backward-euler";
  CutterSetup cutter;
  cutter.variant = variant;
  cutter.blade_edge = {fem::Vec3(0.37 - 0.025, 0, -0.5), fem::Vec3(0.37 + 0.08, 0, 1.6)};
  cutter.keyframes = {BladeKeyframe{0.0, fem::Vec3(-0.045, -0.45, 0), Eigen::Quaterniond::Identity()},
                      BladeKeyframe{0.4, fem::Vec3(0.15, 1.5, 0), Eigen::Quaterniond::Identity()}};
  setup.cutter = cutter;
  setup.constraints = {ConstraintSet{{0}, std::nullopt}};
  return std::make_unique<Simulation>(fem::make_box_mesh(spec), setup);
}

// Mean lag over the steps the blade is in the box.
std::pair<double, double> mean_lag(const std::string& variant) {
  const std::unique_ptr<Simulation> simulation = box_cut(variant);
  double surface = 0, core = 0;
  int n_surface = 0, n_core = 0;
  for (int k = 0; k < 40; ++k) {
    const StepMetrics m = simulation->step();
    if (!std::isnan(m.incision_lag_surface)) surface += m.incision_lag_surface, ++n_surface;
    if (!std::isnan(m.incision_lag_core)) core += m.incision_lag_core, ++n_core;
  }
  return {n_surface ? surface / n_surface : NAN, n_core ? core / n_core : NAN};
}

TEST(IncisionLag, NonProgressiveLagsEverywhereTheHybridOnlyInTheCore) {
  const auto [progressive_surface, progressive_core] = mean_lag("progressive-ss");
  const auto [mes_surface, mes_core] = mean_lag("mes");
  const auto [hybrid_surface, hybrid_core] = mean_lag("hybrid");
  RecordProperty("lags", std::to_string(progressive_surface) + " " + std::to_string(progressive_core) + " " +
                             std::to_string(mes_surface) + " " + std::to_string(mes_core) + " " +
                             std::to_string(hybrid_surface) + " " + std::to_string(hybrid_core));
  // Cells are 1/6: progressive cutting opens every crossing at once (lag 0); non-progressive
  // lags by a good fraction of a cell; the hybrid keeps up at the surface and lags in the core.
  EXPECT_EQ(progressive_surface, 0.0);
  EXPECT_EQ(progressive_core, 0.0);
  EXPECT_GT(mes_surface, 0.02);
  EXPECT_LT(hybrid_surface, 0.25 * mes_surface);
  EXPECT_GT(hybrid_core, 0.01);  // measured 0.019: the core tets open after the blade left
}


// The per-tet cut state written into the frames: temporary sub-tets while the hybrid's blade is
// in the box (its hull tets carry SS patterns), none once it has left; cut tets stay marked.
TEST(TetCutStates, MarkTemporaryAndCutTets) {
  const std::unique_ptr<Simulation> box = box_cut("hybrid");
  Simulation& simulation = *box;
  int most_temporary = 0;
  for (int k = 0; k < 45; ++k) {
    simulation.step();
    const std::vector<double> states = simulation.tet_cut_states();
    ASSERT_EQ(states.size(), simulation.mesh().num_tets());
    most_temporary = std::max(most_temporary, static_cast<int>(std::count(states.begin(), states.end(), 2.0)));
  }
  const std::vector<double> states = simulation.tet_cut_states();
  EXPECT_GT(most_temporary, 0);
  EXPECT_EQ(std::count(states.begin(), states.end(), 2.0), 0);  // the blade has left
  EXPECT_GT(std::count(states.begin(), states.end(), 1.0), 100);
  EXPECT_GT(std::count(states.begin(), states.end(), 0.0), 100);
}

}  // namespace
}  // namespace softcut::coupling
