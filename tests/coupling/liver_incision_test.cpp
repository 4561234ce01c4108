// A partial incision into a real organ mesh made by others (SOFA's liver, ../shared/data): the
// liver hangs from its left lobe under gravity while a scalpel wider than the organ's thickness
// enters from the top, stops part way down and is withdrawn. Every step the mesh must validate,
// stay one piece (the cut does not go through), the energies stay finite, and, in verification
// mode, the local FEM update must agree with a rebuild from scratch (Simulation throws if not).

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "softcut/coupling/simulation.h"
#include "softcut/fem/dirichlet_constraints.h"
#include "softcut/scenes/mesh_reader.h"
#include "test_data.h"

namespace softcut::coupling {
namespace {

// The liver of SOFA (share/mesh/liver.msh): 181 nodes, 596 tets, bounds about
// x [-4.7, 1.8], y [0.2, 5.2], z [-1.7, 2.7] (lengths in its own unit, read as metres here).
constexpr double kDt = 0.01;
constexpr int kSteps = 20;  // the blade enters over steps 1-10 and is withdrawn at step 10

SimulationSetup liver_setup(const fem::TetMesh& mesh, const std::string& variant) {
  SimulationSetup setup;
  // Stiff enough that the organ sags a few per cent under its weight: rho g L / E ~ 5e4 / 1e6.
  setup.system.material = fem::Material{.youngs_modulus = 1e6, .poisson_ratio = 0.45, .density = 1000};
  setup.system.damping.mass_coefficient = 1.0;
  setup.system.loads.gravity = fem::Vec3(0, -9.81, 0);
  // The left end (x < -4) is held.
  setup.constraints.push_back(
      ConstraintSet{fem::nodes_in_half_space(mesh, fem::Vec3(-4.0, 0, 0), fem::Vec3(1, 0, 0)), std::nullopt});
  setup.integrator = "backward-euler";
  setup.integrator_options.linear_solver = "cholmod";
  setup.dt = kDt;
  setup.probe_energy = true;
  setup.fem_update = FemUpdate::verify;
  CutterSetup cutter;
  cutter.variant = variant;
  // A straight edge along z through the whole thickness, in the plane x = -0.4137 (off every
  // vertex, so no cut point sits next to one), moving down from above the organ
  // (y = 5.6) to y = 3.1, about half its height; the cut stops there and is withdrawn.
  cutter.blade_edge = {fem::Vec3(-0.4137, 0, -3.0), fem::Vec3(-0.4137, 0, 4.0)};
  cutter.keyframes = {BladeKeyframe{0.0, fem::Vec3(0, 5.6137, 0), Eigen::Quaterniond::Identity()},
                      BladeKeyframe{0.1, fem::Vec3(0, 3.1137, 0), Eigen::Quaterniond::Identity()}};
  setup.cutter = cutter;
  return setup;
}

class LiverIncision : public ::testing::TestWithParam<std::string> {};

TEST_P(LiverIncision, PartialCutKeepsOneValidPieceAndMatchesARebuild) {
  SOFTCUT_EXTERNAL_FILE_OR_RETURN(path, "sofa/liver.msh");
  fem::TetMesh mesh = scenes::read_mesh(path).mesh;
  ASSERT_EQ(mesh.num_tets(), 596u);
  const SimulationSetup setup = liver_setup(mesh, GetParam());
  ASSERT_FALSE(setup.constraints.front().nodes.empty());
  const double volume = mesh.total_volume();
  Simulation simulation(std::move(mesh), setup);
  const std::size_t initial_tets = simulation.mesh().num_tets();
  int verified_steps = 0;
  for (int step = 1; step <= kSteps; ++step) {
    StepMetrics m;
    // A mismatch between the local update and the rebuild throws FemUpdateMismatch here.
    ASSERT_NO_THROW(m = simulation.step()) << "step " << step;
    const auto violations = simulation.mesh().validate();
    ASSERT_TRUE(violations.empty()) << "step " << step << ": " << violations.front().message;
    ASSERT_EQ(simulation.mesh().connected_components().count, 1) << "step " << step << ": a partial cut split the liver";
    ASSERT_TRUE(std::isfinite(m.kinetic_energy) && std::isfinite(m.elastic_energy) && std::isfinite(m.potential_energy))
        << "step " << step;
    if (!std::isnan(m.verify_max_rel_diff)) {
      ++verified_steps;
      EXPECT_LE(m.verify_max_rel_diff, 1e-12) << "step " << step;
      EXPECT_LE(m.verify_solution_rel_diff, 1e-9) << "step " << step;
    }
  }
  EXPECT_GT(simulation.mesh().num_tets(), initial_tets) << "the blade cut nothing";
  EXPECT_GE(verified_steps, 3) << "the blade was inside the liver over several steps";
  // Cutting conserves the rest volume: sub-tets fill their parents (rounding only, 1e-12).
  EXPECT_NEAR(simulation.mesh().total_volume(), volume, 1e-12 * volume);
  // The organ sags under gravity (it does not fly away or stay put): the mean displacement is
  // downwards and small against its 5-unit height.
  double mean_dy = 0.0;
  const std::vector<double> u = simulation.displacements();
  for (std::size_t node = 0; node < simulation.mesh().num_nodes(); ++node) mean_dy += u[3 * node + 1];
  mean_dy /= static_cast<double>(simulation.mesh().num_nodes());
  EXPECT_LT(mean_dy, 0.0);
  EXPECT_GT(mean_dy, -0.5);
}

INSTANTIATE_TEST_SUITE_P(SharedData, LiverIncision, ::testing::Values("hybrid", "progressive-ss-shortcut"),
                         [](const auto& info) {
                           std::string name = info.param;
                           for (char& c : name)
                             if (c == '-') c = '_';
                           return name;
                         });

}  // namespace
}  // namespace softcut::coupling
