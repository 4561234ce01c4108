// Sweep (label `long`): random incisions into the real meshes of ../shared/data, simulated in
// verification mode with several integrator / linear solver pairs. After every cut the local FEM
// update must agree with a rebuild from scratch (Simulation throws FemUpdateMismatch if not), the
// mesh must validate and the state stay finite. Each incision is a straight blade, longer than
// the mesh, on a random plane near the middle, entering from outside to a random depth (partial
// or through) and withdrawn. Two more incisions per case use a blade shorter than the mesh, whose
// tip stops near the middle, so the path of the tip ends the cut (cutting/README.md, "The blade
// tip").

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <string>
#include <tuple>

#include "softcut/coupling/simulation.h"
#include "softcut/fem/dirichlet_constraints.h"
#include "softcut/scenes/mesh_reader.h"
#include "test_data.h"

namespace softcut::coupling {
namespace {

constexpr int kIncisionsPerCase = 4;
constexpr int kShortBladeIncisionsPerCase = 2;
constexpr int kStepsPerIncision = 14;  // 10 steps of blade travel, withdrawn, 4 more

struct Bounds {
  fem::Vec3 min = fem::Vec3::Constant(INFINITY);
  fem::Vec3 max = fem::Vec3::Constant(-INFINITY);
};

Bounds bounds_of(const fem::TetMesh& mesh) {
  Bounds b;
  for (std::size_t node = 0; node < mesh.num_nodes(); ++node) {
    const fem::Vec3 x = mesh.rest_position(static_cast<fem::NodeId>(node));
    b.min = b.min.cwiseMin(x);
    b.max = b.max.cwiseMax(x);
  }
  return b;
}

// A random incision: the blade edge along `along`, sweeping along `travel` (both perpendicular
// to the random cut normal), from outside the bounding sphere to a depth between 40% and 120%
// of the diameter (beyond 100% the cut goes through).
// With `short_blade`, the blade's second end (its tip) stops within a fifth of the radius of the
// line through the cut plane's centre instead of beyond the mesh.
CutterSetup random_incision(const Bounds& bounds, const std::string& variant, std::mt19937& rng,
                            bool short_blade = false) {
  std::normal_distribution<double> gaussian;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const fem::Vec3 centre = 0.5 * (bounds.min + bounds.max);
  const double radius = 0.5 * (bounds.max - bounds.min).norm();
  const fem::Vec3 normal = fem::Vec3(gaussian(rng), gaussian(rng), gaussian(rng)).normalized();
  const fem::Vec3 along = normal.unitOrthogonal();
  const fem::Vec3 travel = normal.cross(along);
  const fem::Vec3 through = centre + (unit(rng) - 0.5) * 0.4 * radius * normal;
  const double depth = (0.4 + 0.8 * unit(rng)) * 2.0 * radius;
  CutterSetup cutter;
  cutter.variant = variant;
  const double tip = short_blade ? (unit(rng) - 0.5) * 0.4 * radius : 1.5 * radius;
  cutter.blade_edge = {through - 1.5 * radius * along, through + tip * along};
  const fem::Vec3 start = -1.05 * radius * travel;
  cutter.keyframes = {BladeKeyframe{0.0, start, Eigen::Quaterniond::Identity()},
                      BladeKeyframe{0.1, fem::Vec3(start + depth * travel), Eigen::Quaterniond::Identity()}};
  return cutter;
}

using SweepCase = std::tuple<std::string, std::string, std::string>;  // mesh, integrator, solver

class VerifySweep : public ::testing::TestWithParam<SweepCase> {};

TEST_P(VerifySweep, RandomIncisionsMatchARebuildAfterEveryCut) {
  const auto& [mesh_file, integrator, solver] = GetParam();
  SOFTCUT_EXTERNAL_FILE_OR_RETURN(path, mesh_file);
  const fem::TetMesh original = scenes::read_mesh(path).mesh;
  const Bounds bounds = bounds_of(original);
  const double size = (bounds.max - bounds.min).maxCoeff();
  std::mt19937 rng(20261212);
  int cut_steps = 0;
  double largest_matrix_difference = 0.0, largest_solution_difference = 0.0;
  for (int incision = 0; incision < kIncisionsPerCase + kShortBladeIncisionsPerCase; ++incision) {
    SCOPED_TRACE("incision " + std::to_string(incision));
    SimulationSetup setup;
    // Soft tissue (E = 3e4 Pa, rho = 1000) scaled to the mesh: the sag rho g L / E stays small.
    setup.system.material = fem::Material{.youngs_modulus = 3e4 * size, .poisson_ratio = 0.45, .density = 1000};
    setup.system.damping.mass_coefficient = 2.0;
    setup.system.loads.gravity = fem::Vec3(0, 0, -9.81);
    // One end (the 10% of the longest extent with the lowest coordinate) is held.
    int axis = 0;
    (bounds.max - bounds.min).maxCoeff(&axis);
    fem::Vec3 normal = fem::Vec3::Zero();
    normal[axis] = 1.0;
    fem::Vec3 point = bounds.min;
    point[axis] += 0.1 * (bounds.max[axis] - bounds.min[axis]);
    setup.constraints.push_back(ConstraintSet{fem::nodes_in_half_space(original, point, normal), std::nullopt});
    setup.integrator = integrator;
    setup.integrator_options.linear_solver = solver;
    setup.integrator_options.linear_solver_options.relative_tolerance = 1e-10;
    setup.dt = 0.01;
    setup.fem_update = FemUpdate::verify;
    setup.cutter = random_incision(bounds, incision % 2 == 0 ? "hybrid" : "progressive-ss-shortcut", rng,
                                   incision >= kIncisionsPerCase);
    Simulation simulation(fem::TetMesh(original), setup);
    for (int step = 1; step <= kStepsPerIncision; ++step) {
      StepMetrics m;
      try {
        m = simulation.step();
      } catch (const FemUpdateMismatch& mismatch) {
        FAIL() << "step " << step << ": " << mismatch.what();
      } catch (const std::runtime_error& error) {
        // A step the cutter refuses ("cutting: ...", e.g. a second cut into a crack that has not
        // opened yet) is not a verification failure, so on to the next incision. Anything else (a solver failure) fails the case.
        const std::string message = error.what();
        if (message.rfind("cutting", 0) != 0) FAIL() << "step " << step << ": " << message;
        std::cout << "incision " << incision << " step " << step << " refused by the cutter: " << message << "\n";
        break;
      }
      if (!std::isnan(m.verify_max_rel_diff)) {
        ++cut_steps;
        largest_matrix_difference = std::max(largest_matrix_difference, m.verify_max_rel_diff);
        largest_solution_difference = std::max(largest_solution_difference, m.verify_solution_rel_diff);
      }
      const auto violations = simulation.mesh().validate();
      ASSERT_TRUE(violations.empty()) << "step " << step << ": " << violations.front().message;
      ASSERT_TRUE(simulation.state().positions.allFinite()) << "step " << step;
    }
  }
  std::cout << cut_steps << " verified cutting steps; largest relative difference of matrices and rhs "
            << largest_matrix_difference << ", of the solution " << largest_solution_difference << "\n";
  EXPECT_GE(cut_steps, kIncisionsPerCase) << "too few incisions cut anything to prove the sweep";
}

std::string case_name(const ::testing::TestParamInfo<SweepCase>& info) {
  std::string name = std::get<0>(info.param) + "_" + std::get<1>(info.param) + "_" + std::get<2>(info.param);
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(SharedData, VerifySweep,
                         ::testing::Combine(::testing::Values("sofa/liver.msh", "sofa/liver2.msh", "ipc/bar-2523.msh"),
                                            ::testing::Values("backward-euler", "backward-euler-newton"),
                                            ::testing::Values("cholmod", "pcg-ic", "pcg-factor")),
                         case_name);

}  // namespace
}  // namespace softcut::coupling
