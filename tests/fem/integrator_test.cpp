// The integrators by name: registry, argument checks, constraints and prescribed motion, the
// reported Newton cap, the NaN/Inf stop, and the probes' critical step.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "beam_systems.h"
#include "softcut/fem/integrator.h"
#include "softcut/fem/stability_probes.h"

namespace softcut::fem {
namespace {

TetMesh tiny_beam() { return testing::make_test_beam(1.0, 0.2, 5, 1); }

FemSystemOptions beam_options() {
  FemSystemOptions options;
  options.material = {.youngs_modulus = 1e6, .poisson_ratio = 0.3, .density = 1000};
  options.loads.gravity = Vec3(0, 0, -9.81);
  return options;
}

TEST(IntegratorRegistry, KnowsEveryBuiltInAndNamesThemOnAnUnknownName) {
  const std::vector<std::string> names = integrator_names();
  for (const char* expected : {"backward-euler", "backward-euler-newton", "symplectic-euler",
                               "central-difference", "quasi-static", "sundials-arkode"})
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
  try {
    make_integrator("runge-kutta-4");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("runge-kutta-4"), std::string::npos);
    EXPECT_NE(std::string(error.what()).find("backward-euler"), std::string::npos);
  }
  EXPECT_THROW(make_integrator("backward-euler", IntegratorOptions{.linear_solver = "nope", .linear_solver_options = {}}), std::invalid_argument);
}

class EveryIntegrator : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryIntegrator, RejectsABadTimeStep) {
  const TetMesh mesh = tiny_beam();
  const auto system = testing::make_clamped_system(mesh, beam_options());
  auto integrator = make_integrator(GetParam());
  FemState state = make_rest_state(mesh);
  for (double dt : {0.0, -1e-3, std::nan(""), std::numeric_limits<double>::infinity()}) {
    try {
      integrator->step(*system, state, dt);
      FAIL() << "dt = " << dt;
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find("time step"), std::string::npos) << error.what();
    }
  }
}

// Clamped nodes stay exactly at rest; a node driven by a prescribed motion ends exactly on its
// target; free nodes fall under gravity; time advances by dt.
TEST_P(EveryIntegrator, KeepsConstrainedNodesOnTheirTargetsAndAdvancesTime) {
  const TetMesh mesh = tiny_beam();
  const auto system = testing::make_clamped_system(mesh, beam_options());
  const std::vector<NodeId> tip = nodes_in_box(mesh, Vec3(1.0 - 1e-9, -1, -1), Vec3(2, 2, 2));
  const auto lift = [](const Vec3& rest, double t) { return Vec3(rest + Vec3(0, 0, 0.01 * t)); };
  system->constraints().prescribe(mesh, tip, lift);
  auto integrator = make_integrator(GetParam());
  FemState state = make_rest_state(mesh);
  const double dt = GetParam() == "symplectic-euler" || GetParam() == "central-difference" ? 1e-4 : 1e-2;
  for (int step = 0; step < 5; ++step) integrator->step(*system, state, dt);
  EXPECT_NEAR(state.time, 5 * dt, 1e-15);
  for (NodeId node : system->constraints().constrained_nodes()) {
    const Vec3 expected = system->constraints().target_position(mesh, node, state.time);
    EXPECT_LT((state.positions.segment<3>(3 * node) - expected).norm(), 1e-12) << "node " << node;
  }
  bool some_free_node_moved_down = false;
  for (std::size_t node = 0; node < mesh.num_nodes(); ++node)
    if (!system->constraints().is_constrained(static_cast<NodeId>(node)) &&
        state.positions(3 * static_cast<Eigen::Index>(node) + 2) < mesh.rest_position(static_cast<NodeId>(node)).z() - 1e-12)
      some_free_node_moved_down = true;
  EXPECT_TRUE(some_free_node_moved_down);
}

// Backward Euler with every linear solver follows the same trajectory: 20 steps of the falling
// clamped beam with each solver end within 1e-6 (relative to the displacement) of the direct
// solver's, PCG solving to 1e-9 (the solvers' tolerance times a system condition ~1e2, summed
// over the steps, stays well below). pcg-ic keeps its incomplete factor across the steps
// (preconditioner_refresh_growth) and must land where the others do; it must have reused it.
TEST(BackwardEuler, EveryLinearSolverFollowsTheSameTrajectory) {
  const TetMesh mesh = tiny_beam();
  const auto system = testing::make_clamped_system(mesh, beam_options());
  const auto run = [&](const std::string& solver, double refresh_growth, int* reuses) {
    IntegratorOptions options;
    options.linear_solver = solver;
    options.linear_solver_options.relative_tolerance = 1e-9;
    options.linear_solver_options.preconditioner_refresh_growth = refresh_growth;
    auto integrator = make_integrator("backward-euler", options);
    FemState state = make_rest_state(mesh);
    for (int step = 0; step < 20; ++step) EXPECT_TRUE(integrator->step(*system, state, 1e-2).converged) << solver;
    if (reuses != nullptr) *reuses = integrator->linear_solver()->counters().preconditioner_reuses;
    return state.positions;
  };
  const Eigen::VectorXd rest = make_rest_state(mesh).positions;
  const Eigen::VectorXd reference = run("cholmod", 1.5, nullptr);
  const double displacement = (reference - rest).norm();
  ASSERT_GT(displacement, 0.0);
  int ic_reuses = 0;
  for (const char* solver : {"eigen-ldlt", "pcg-jacobi", "pcg-factor"})
    EXPECT_LT((run(solver, 1.5, nullptr) - reference).norm(), 1e-6 * displacement) << solver;
  EXPECT_LT((run("pcg-ic", 1.5, &ic_reuses) - reference).norm(), 1e-6 * displacement);
  EXPECT_GT(ic_reuses, 0);
  EXPECT_LT((run("pcg-ic", 0.0, &ic_reuses) - reference).norm(), 1e-6 * displacement);
  EXPECT_EQ(ic_reuses, 0);
}

// A non-finite state is never produced: the step throws SimulationDiverged naming the place and
// leaves the state at its last good value.
TEST_P(EveryIntegrator, StopsWithAMessageInsteadOfCarryingNaN) {
  const TetMesh mesh = tiny_beam();
  const auto system = testing::make_clamped_system(mesh, beam_options());
  auto integrator = make_integrator(GetParam());
  FemState state = make_rest_state(mesh);
  state.positions(3 * 7 + 1) = std::nan("");  // node 7 is free (x = 0.2)
  const FemState before = state;
  try {
    integrator->step(*system, state, 1e-4);
    FAIL() << "expected an exception";
  } catch (const SimulationDiverged& error) {
    EXPECT_FALSE(std::string(error.what()).empty());
  } catch (const LinearSolverError& error) {
    EXPECT_NE(std::string(error.what()).find("not finite"), std::string::npos) << error.what();
  }
  EXPECT_TRUE(state.velocities == before.velocities);
  EXPECT_TRUE(std::isnan(state.positions(3 * 7 + 1)));  // untouched
  EXPECT_EQ(state.time, before.time);
}

INSTANTIATE_TEST_SUITE_P(ByName, EveryIntegrator,
                         ::testing::Values("backward-euler", "backward-euler-newton", "symplectic-euler",
                                           "central-difference", "quasi-static", "sundials-arkode"),
                         [](const auto& info) {
                           std::string name = info.param;
                           for (char& c : name)
                             if (c == '-') c = '_';
                           return name;
                         });

// Consistent mass: the implicit integrators use it (the same free fall to first order as with
// lumped mass: a rigid translation has the same momentum in both); the explicit ones, which
// need a diagonal mass, refuse it with a message.
TEST(MassModels, ImplicitIntegratorsUseConsistentMassExplicitOnesRefuseIt) {
  const TetMesh mesh = tiny_beam();
  FemSystemOptions options = beam_options();
  options.mass_model = MassModel::consistent;
  const auto consistent = testing::make_clamped_system(mesh, options);
  const auto lumped = testing::make_clamped_system(mesh, beam_options());
  for (const char* name : {"backward-euler", "backward-euler-newton"}) {
    FemState with_consistent = make_rest_state(mesh), with_lumped = make_rest_state(mesh);
    auto a = make_integrator(name), b = make_integrator(name);
    for (int step = 0; step < 10; ++step) {
      a->step(*consistent, with_consistent, 1e-3);
      b->step(*lumped, with_lumped, 1e-3);
    }
    const double motion = (with_lumped.positions - make_rest_state(mesh).positions).norm();
    ASSERT_GT(motion, 0.0);
    // Same to ~10%: the mass distributions differ, the total (and the gravity load) is the same.
    EXPECT_LT((with_consistent.positions - with_lumped.positions).norm(), 0.1 * motion) << name;
    EXPECT_GT((with_consistent.positions - with_lumped.positions).norm(), 0.0) << name;
  }
  for (const char* name : {"symplectic-euler", "central-difference", "sundials-arkode"}) {
    FemState state = make_rest_state(mesh);
    try {
      make_integrator(name)->step(*consistent, state, 1e-4);
      FAIL() << name;
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find("lumped"), std::string::npos) << error.what();
    }
  }
}

// The Newton cap is reported: one iteration is not enough for a large load, so converged is
// false and newton_iterations equals the cap; with the default cap it converges.
// The tiny beam clamped at one end under gravity g (downwards, m/s^2).
auto clamped_tiny_beam_under_gravity(const TetMesh& mesh, double g) {
  FemSystemOptions options = beam_options();
  options.loads.gravity = Vec3(0, 0, -g);
  return testing::make_clamped_system(mesh, options);
}

TEST(NewtonIntegrators, ReportTheirIterationCap) {
  const TetMesh mesh = tiny_beam();
  const auto system = clamped_tiny_beam_under_gravity(mesh, 50.0);
  IntegratorOptions capped_options;
  capped_options.max_newton_iterations = 1;
  for (const char* name : {"backward-euler-newton", "quasi-static"}) {
    FemState capped_state = make_rest_state(mesh);
    const StepReport capped = make_integrator(name, capped_options)
                                  ->step(*system, capped_state, 0.05);
    EXPECT_FALSE(capped.converged) << name;
    EXPECT_EQ(capped.newton_iterations, 1) << name;
    EXPECT_GT(capped.newton_residual, 1e-8) << name;
    FemState state = make_rest_state(mesh);
    const StepReport report = make_integrator(name)->step(*system, state, 0.05);
    EXPECT_TRUE(report.converged) << name;
    EXPECT_GT(report.newton_iterations, 1) << name;
    EXPECT_LE(report.newton_residual, 1e-8) << name;
    EXPECT_GE(report.linear_iterations, report.newton_iterations) << name;
  }
}

// ARKODE's Newton reuses the factor of its last setup (modified Newton, SUNDIALS's rule for a
// matrix-based solver): over a run under gravity it factorises far less often than it iterates,
// and every step still converges.
TEST(SundialsArkode, FactorisesOnlyWhenItsSetupRuleAsks) {
  const TetMesh mesh = tiny_beam();
  const auto system = clamped_tiny_beam_under_gravity(mesh, 9.81);
  IntegratorOptions integrator_options;
  integrator_options.linear_solver = "cholmod";
  auto integrator = make_integrator("sundials-arkode", integrator_options);
  FemState state = make_rest_state(mesh);
  int newton_iterations = 0;
  for (int step = 0; step < 10; ++step) {
    const StepReport report = integrator->step(*system, state, 0.01);
    EXPECT_TRUE(report.converged) << "step " << step;
    newton_iterations += report.newton_iterations;
  }
  const long factorisations = integrator->linear_solver()->counters().numeric_factorizations;
  RecordProperty("newton_iterations", newton_iterations);
  RecordProperty("factorisations", static_cast<int>(factorisations));
  EXPECT_GT(factorisations, 0);
  EXPECT_LT(2 * factorisations, newton_iterations);
}

// Power iteration against a dense generalised eigensolver on a tiny system: lambda_max of
// M^-1 K on the free dofs to 1e-4 (the iteration stops at a 1e-6 relative change of the Rayleigh
// quotient, which converges from below).
TEST(StabilityProbes, PowerIterationFindsTheLargestEigenvalueOfMInverseK) {
  const TetMesh mesh = tiny_beam();
  const auto system = testing::make_clamped_system(mesh, beam_options());
  const Eigen::VectorXd rest = make_rest_state(mesh).positions;
  const SpectralEstimate estimate = estimate_largest_eigenvalue(*system, rest, 5000, 1e-10);
  SparseMatrix stiffness = system->assembler().pattern().make_matrix();
  ElasticForces forces;
  system->assembler().assemble_tangent(rest, system->stiffness_mode(), forces, stiffness);
  const Eigen::VectorXd inverse_mass = system->free_inverse_lumped_mass();
  // Symmetric form M^-1/2 K M^-1/2 restricted to the free dofs (zero rows elsewhere).
  const Eigen::VectorXd scale = inverse_mass.cwiseSqrt();
  const Eigen::MatrixXd symmetric = scale.asDiagonal() * Eigen::MatrixXd(stiffness) * scale.asDiagonal();
  const double exact = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(symmetric).eigenvalues().maxCoeff();
  EXPECT_TRUE(estimate.converged);
  EXPECT_NEAR(estimate.largest_eigenvalue, exact, 1e-4 * exact);
  EXPECT_NEAR(estimate.critical_time_step, 2.0 / std::sqrt(exact), 1e-4 * 2.0 / std::sqrt(exact));
}

// Extremal eigenvalues of the backward Euler matrix against a dense eigensolver: the Rayleigh
// quotients stop at a 1e-10 relative change, so 1e-6 is safe.
TEST(StabilityProbes, ConditionEstimateMatchesTheDenseSpectrum) {
  const TetMesh mesh = tiny_beam();
  const auto system = testing::make_clamped_system(mesh, beam_options());
  auto integrator = make_integrator("backward-euler");
  EXPECT_EQ(integrator->last_system_matrix(), nullptr);
  FemState state = make_rest_state(mesh);
  integrator->step(*system, state, 1e-2);
  ASSERT_NE(integrator->last_system_matrix(), nullptr);
  const SparseMatrix& matrix = *integrator->last_system_matrix();
  const ConditionEstimate estimate = estimate_condition_number(matrix, 20000, 1e-10);
  const Eigen::VectorXd eigenvalues =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Eigen::MatrixXd(matrix)).eigenvalues();
  EXPECT_TRUE(estimate.converged);
  EXPECT_NEAR(estimate.largest_eigenvalue, eigenvalues.maxCoeff(), 1e-6 * eigenvalues.maxCoeff());
  EXPECT_NEAR(estimate.smallest_eigenvalue, eigenvalues.minCoeff(), 1e-6 * eigenvalues.minCoeff());
  EXPECT_GT(estimate.condition_number, 1.0);
  EXPECT_EQ(make_integrator("central-difference")->last_system_matrix(), nullptr);
}

TEST(StabilityProbes, MonitorRecordsEnergiesSolverStatsAndCondition) {
  const TetMesh mesh = tiny_beam();
  const auto system = testing::make_clamped_system(mesh, beam_options());
  auto integrator = make_integrator("backward-euler");
  FemState state = make_rest_state(mesh);
  StabilityMonitor monitor(StabilityProbeOptions{
      .condition_estimate = true, .spectral_estimate = true, .eigenvalue_condition_estimate = true});
  const StabilityRecord initial = monitor.record(*system, state);
  EXPECT_EQ(initial.energy_drift, 0.0);
  EXPECT_FALSE(initial.reciprocal_condition.has_value());  // no solve yet
  const StepReport report = integrator->step(*system, state, 1e-2);
  const StabilityRecord after = monitor.record(*system, state, report, integrator.get());
  EXPECT_GT(after.energies.kinetic, 0.0);
  EXPECT_GT(after.energies.elastic, 0.0);
  EXPECT_LT(after.energies.gravitational, initial.energies.gravitational);  // it fell
  EXPECT_EQ(after.linear_iterations, 1);
  ASSERT_TRUE(after.reciprocal_condition.has_value());
  EXPECT_GT(*after.reciprocal_condition, 0.0);
  ASSERT_TRUE(after.condition.has_value());
  EXPECT_GT(after.condition->condition_number, 1.0);
  ASSERT_TRUE(after.spectral.has_value());
  EXPECT_GT(after.spectral->critical_time_step, 0.0);
  EXPECT_EQ(after.inverted_tets, 0);

  FemState broken = state;
  broken.positions(5) = INFINITY;
  try {
    monitor.record(*system, broken);
    FAIL() << "expected SimulationDiverged";
  } catch (const SimulationDiverged& error) {
    EXPECT_NE(std::string(error.what()).find("node 1"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace softcut::fem
