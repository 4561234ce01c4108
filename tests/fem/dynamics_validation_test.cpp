// Dynamic validation: explicit energy behaviour around the estimated critical step, backward
// Euler's dissipativity, extreme parameters, and every integrator x linear solver against the
// reference (cholmod + backward-euler-newton).

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "beam_systems.h"
#include "softcut/fem/fem_state.h"
#include "softcut/fem/fem_system.h"
#include "softcut/fem/integrator.h"
#include "softcut/fem/mesh_generators.h"
#include "softcut/fem/stability_probes.h"

namespace softcut::fem {
namespace {

// A 1 x 0.2 x 0.2 beam, 10 x 2 x 2 cells (240 tets), clamped at x = 0.
TetMesh small_beam() { return testing::make_test_beam(1.0, 0.2, 10, 2); }

FemSystemOptions soft_options() {
  FemSystemOptions options;
  options.material = {.youngs_modulus = 1e5, .poisson_ratio = 0.3, .density = 1000};
  return options;
}

// A smooth bending velocity v_z = 0.05 (x / L)^2 m/s: mostly the lowest modes, little energy in
// the high-frequency ones (whose measured energy an explicit method near its limit distorts).
FemState bending_state(const TetMesh& mesh) {
  FemState state = make_rest_state(mesh);
  for (std::size_t node = 0; node < mesh.num_nodes(); ++node) {
    const double x = mesh.rest_position(static_cast<NodeId>(node)).x();
    state.velocities(3 * static_cast<Eigen::Index>(node) + 2) = 0.05 * x * x;
  }
  return state;
}

class ExplicitIntegrators : public ::testing::TestWithParam<std::string> {};

// Below the critical step (2 / sqrt(lambda_max), lambda_max by power iteration at rest) an
// undamped explicit run over one period of the fundamental mode keeps the total energy within 1%
// (issue 3). Both methods are symplectic, so the energy error stays bounded and does not drift.
// Central differences measure it at synchronised x_n, v_n: error O((h omega)^2), and 0.9 of the
// critical step passes. Symplectic Euler's v_{n+1} is the leapfrog velocity half a step off x:
// its measured energy oscillates by O(h omega) (1.2% at 0.9), so it runs at 0.5.
TEST_P(ExplicitIntegrators, EnergyStaysWithinOnePercentBelowTheCriticalStep) {
  const TetMesh mesh = small_beam();
  const auto system = testing::make_clamped_system(mesh, soft_options());
  const SpectralEstimate spectral = estimate_largest_eigenvalue(*system, make_rest_state(mesh).positions);
  ASSERT_TRUE(spectral.converged);
  const double dt = (GetParam() == "central-difference" ? 0.9 : 0.5) * spectral.critical_time_step;
  FemState state = bending_state(mesh);
  auto integrator = make_integrator(GetParam());
  StabilityMonitor monitor;
  monitor.record(*system, state);
  const double period = 3.2;  // fundamental: omega_1 = 3.516 sqrt(E I / (rho A L^4)) ~ 2 rad/s
  while (state.time < period) {
    const StepReport report = integrator->step(*system, state, dt);
    monitor.record(*system, state, report, integrator.get());
  }
  EXPECT_LT(monitor.worst_energy_drift(), 0.01) << "dt = " << dt;
}

// At 1.1x and 1.5x the critical step the highest mode grows by |lambda| = 2.4 (resp. ~4) per
// step; the monitor reports the divergence (energy growth past the limit, or a non-finite state)
// with a SimulationDiverged naming the time, well within 2000 steps.
TEST_P(ExplicitIntegrators, DivergesAboveTheCriticalStepAndTheProbeReportsIt) {
  const TetMesh mesh = small_beam();
  const auto system = testing::make_clamped_system(mesh, soft_options());
  const SpectralEstimate spectral = estimate_largest_eigenvalue(*system, make_rest_state(mesh).positions);
  for (double factor : {1.1, 1.5}) {
    FemState state = bending_state(mesh);
    auto integrator = make_integrator(GetParam());
    StabilityMonitor monitor(StabilityProbeOptions{.energy_growth_limit = 1.0});
    monitor.record(*system, state);
    bool diverged = false;
    std::string message;
    for (int step = 0; step < 2000 && !diverged; ++step) {
      try {
        const StepReport report = integrator->step(*system, state, factor * spectral.critical_time_step);
        monitor.record(*system, state, report, integrator.get());
      } catch (const SimulationDiverged& error) {
        diverged = true;
        message = error.what();
      }
    }
    EXPECT_TRUE(diverged) << "factor " << factor;
    EXPECT_NE(message.find("diverged"), std::string::npos) << message;
    EXPECT_TRUE(state.positions.allFinite());  // the last good state is kept
  }
}

INSTANTIATE_TEST_SUITE_P(Explicit, ExplicitIntegrators,
                         ::testing::Values("symplectic-euler", "central-difference"),
                         [](const auto& info) {
                           return info.param == "symplectic-euler" ? std::string("SymplecticEuler")
                                                                   : std::string("CentralDifference");
                         });

class ImplicitIntegrators : public ::testing::TestWithParam<std::string> {};

// Backward Euler without damping or external work (gravity is in the total energy as a
// potential) never increases the total energy: E_{n+1} <= E_n + 1e-9 |E_0| per step (the slack
// is rounding of the energy sums, ~1e-13 relative). Large and small steps. Newton's version
// minimises the incremental potential, which makes it dissipative even for the soft beam's large
// rotations (E = 1e5). The linearised one takes one tangent step; with rotations of tens of
// degrees per step it can gain a few percent (measured at E = 1e5, dt = 0.05), so it is held to
// the claim where its linearisation holds: E = 1e7, small rotations.
TEST_P(ImplicitIntegrators, BackwardEulerNeverGainsEnergy) {
  const TetMesh mesh = small_beam();
  FemSystemOptions options = soft_options();
  if (GetParam() == "backward-euler") options.material.youngs_modulus = 1e7;
  options.loads.gravity = Vec3(0, 0, -9.81);
  const auto system = testing::make_clamped_system(mesh, options);
  for (double dt : {0.002, 0.05}) {
    FemState state = bending_state(mesh);
    auto integrator = make_integrator(GetParam());
    double previous = system->energies(state).total();
    const double slack = 1e-9 * std::max(std::abs(previous), 1.0);
    double first = previous;
    for (int step = 0; step < 100; ++step) {
      integrator->step(*system, state, dt);
      const double total = system->energies(state).total();
      ASSERT_LE(total, previous + slack) << "dt " << dt << " step " << step;
      previous = total;
    }
    EXPECT_LT(previous, first);  // and it does dissipate
  }
}

INSTANTIATE_TEST_SUITE_P(Implicit, ImplicitIntegrators,
                         ::testing::Values("backward-euler", "backward-euler-newton"),
                         [](const auto& info) {
                           return info.param == "backward-euler" ? std::string("Linearized")
                                                                 : std::string("Newton");
                         });

// Extremes (the helper is in beam_systems.h): the corners of the range here; the full grid is
// the `long` sweep in validation_sweeps_test.cpp.
using testing::Extreme;
using testing::expect_bounded;

TEST(Extremes, CornersOfTheParameterRangeStayFiniteAndBounded) {
  for (double nu : {0.49, 0.499})
    for (double e : {1e2, 1e9})
      for (double dt : {1e-5, 1e-1}) expect_bounded({nu, e, dt});
}

// The condition of A = M + h^2 K follows theory. CHOLMOD's rcond is (min L_jj / max L_jj)^2:
//  - mass dominated (h^2 E / (rho l^2) ~ 1e-4 here): A ~ M, so rcond is the ratio of the smallest
//    to the largest lumped mass (to ~1%);
//  - as E h^2 grows past rho l^2 the stiffness takes over and the estimate falls;
//  - stiffness dominated, the factor's diagonal follows that of A, which grows with lambda + 2 mu:
//    ~10x from nu = 0.49 to 0.499 (measured 8.5; accepted within [5, 20]).
TEST(Extremes, ConditionEstimateGrowsAsTheoryPredicts) {
  std::optional<double> mass_dominated, stiffness_dominated;
  expect_bounded({0.3, 1e2, 1e-3}, &mass_dominated);
  expect_bounded({0.3, 1e8, 1e-1}, &stiffness_dominated);
  ASSERT_TRUE(mass_dominated.has_value() && stiffness_dominated.has_value());
  const TetMesh mesh = small_beam();
  const auto system = testing::make_clamped_system(mesh, soft_options());
  const Eigen::VectorXd& masses = system->mass().lumped();
  const double mass_ratio = masses.minCoeff() / masses.maxCoeff();
  EXPECT_NEAR(*mass_dominated, mass_ratio, 0.01 * mass_ratio);
  EXPECT_LT(*stiffness_dominated, 0.5 * *mass_dominated);

  std::optional<double> rcond_049, rcond_0499;
  expect_bounded({0.49, 1e9, 1e-1}, &rcond_049);
  expect_bounded({0.499, 1e9, 1e-1}, &rcond_0499);
  const double ratio = *rcond_049 / *rcond_0499;
  std::printf("rcond: mass dominated %g (mass ratio %g), stiffness dominated %g; nu 0.49 / 0.499: %g\n",
              *mass_dominated, mass_ratio, *stiffness_dominated, ratio);
  EXPECT_GT(ratio, 5.0);
  EXPECT_LT(ratio, 20.0);

  // The eigenvalue estimate (power and inverse iteration on A) resolves the two ends. With h^2 K
  // dominating, lambda_max(A) ~ h^2 (lambda + 2 mu) / (rho l^2) (the dilatational mode), so it
  // grows by (lambda + 2 mu) ratio = 501 / 51 = 9.8 from nu = 0.49 to 0.499 (accepted within
  // 10%). lambda_min (the first bending mode) should not depend on lambda, but linear tets lock
  // volumetrically and it grows too (measured 2.4x), so cond grows by ~4x, not 9.8x: the checks
  // are the lambda_max ratio and growth of cond by more than 2.
  std::vector<ConditionEstimate> estimates;
  for (double nu : {0.49, 0.499}) {
    const TetMesh mesh = small_beam();
    FemSystemOptions options;
    options.material = {.youngs_modulus = 1e9, .poisson_ratio = nu, .density = 1000};
    const auto system = testing::make_clamped_system(mesh, options);
    auto integrator = make_integrator("backward-euler");
    FemState state = make_rest_state(mesh);
    integrator->step(*system, state, 1e-1);
    estimates.push_back(estimate_condition_number(*integrator->last_system_matrix()));
    ASSERT_TRUE(estimates.back().converged);
  }
  const double largest_ratio = estimates[1].largest_eigenvalue / estimates[0].largest_eigenvalue;
  const double condition_ratio = estimates[1].condition_number / estimates[0].condition_number;
  std::printf("eigenvalue condition numbers: nu 0.49 %g, nu 0.499 %g (ratio %g); lambda_max ratio %g\n",
              estimates[0].condition_number, estimates[1].condition_number, condition_ratio, largest_ratio);
  EXPECT_NEAR(largest_ratio, 501.0 / 51.0, 0.1 * 501.0 / 51.0);
  EXPECT_GT(condition_ratio, 2.0);
}

// Every integrator and linear solver on the same damped beam under gravity (alpha = 1/s,
// dt = 1e-3 s, 100 steps from rest) against the reference: cholmod + backward-euler-newton with
// Newton tolerance 1e-10. Errors are |x - x_ref| / |x_ref - X| at t = 0.1 s.
struct Trajectory {
  Eigen::VectorXd positions;
  Eigen::VectorXd rest;
};

Trajectory run_damped_beam(const std::string& integrator_name, const std::string& solver_name, int steps = 100) {
  const TetMesh mesh = small_beam();
  FemSystemOptions options = soft_options();
  options.loads.gravity = Vec3(0, 0, -9.81);
  options.damping.mass_coefficient = 1.0;
  // The soft beam's static sag (3.7 m on a 1 m beam by Euler-Bernoulli) is no equilibrium Newton
  // reaches from rest; quasi-static runs the same beam 100x stiffer (sag 0.037 m).
  if (integrator_name == "quasi-static") options.material.youngs_modulus = 1e7;
  const auto system = testing::make_clamped_system(mesh, options);
  IntegratorOptions integrator_options;
  integrator_options.linear_solver = solver_name;
  integrator_options.linear_solver_options.relative_tolerance = 1e-12;
  integrator_options.newton_tolerance = 1e-10;
  auto integrator = make_integrator(integrator_name, integrator_options);
  FemState state = make_rest_state(mesh);
  if (integrator_name == "quasi-static") steps = 1;
  for (int step = 0; step < steps; ++step) {
    const StepReport report = integrator->step(*system, state, 1e-3);
    EXPECT_TRUE(report.converged) << integrator_name << " + " << solver_name << " step " << step;
  }
  return {state.positions, make_rest_state(mesh).positions};
}

double relative_error(const Trajectory& run, const Trajectory& reference) {
  return (run.positions - reference.positions).norm() / (reference.positions - reference.rest).norm();
}

// The same integrator with any linear solver: the solves differ by their tolerance (1e-12
// relative residual for PCG, rounding for the direct ones) amplified by cond(A) ~ 1e2 and the
// steps, so 1e-7 is ample. ARKODE (20 steps: it solves ~13 systems per step) adapts its steps to
// error estimates that the solver changes in the last digits, so it gets 1e-6.
TEST(IntegratorsAndSolvers, EverySolverGivesTheSameTrajectoryAsCholmod) {
  for (const std::string integrator : {"backward-euler", "backward-euler-newton", "quasi-static", "sundials-arkode"}) {
    const int steps = integrator == "sundials-arkode" ? 20 : 100;
    const double bound = integrator == "sundials-arkode" ? 1e-6 : 1e-7;
    const Trajectory with_cholmod = run_damped_beam(integrator, "cholmod", steps);
    for (const std::string& solver : linear_solver_names()) {
      if (solver == "cholmod") continue;
      const double error = relative_error(run_damped_beam(integrator, solver, steps), with_cholmod);
      EXPECT_LT(error, bound) << integrator << " + " << solver;
    }
  }
}

// Different integrators against the reference. The linearised backward Euler differs from
// Newton's only by the per-step linearisation error O(h^2 |dK/dx| |v|): bound 1e-3. The explicit
// methods (second or first order) and ARKODE (adaptive, higher order, local tolerance 1e-6) are
// more accurate than the reference, whose own global error at t = 0.1 s with h = 1e-3 is
// ~h / t = 1% of the motion of the slow modes: bound 3%.
TEST(IntegratorsAndSolvers, EveryIntegratorAgreesWithTheReference) {
  const Trajectory reference = run_damped_beam("backward-euler-newton", "cholmod");
  const std::vector<std::pair<std::string, double>> bounds{
      {"backward-euler", 1e-3}, {"symplectic-euler", 3e-2}, {"central-difference", 3e-2},
      {"sundials-arkode", 3e-2}};
  for (const auto& [integrator, bound] : bounds) {
    const double error = relative_error(run_damped_beam(integrator, "cholmod"), reference);
    std::printf("%s vs reference: %.3g\n", integrator.c_str(), error);
    EXPECT_LT(error, bound) << integrator;
  }
}

// "At equal tolerance" with a direct solver (issue 3's benchmark compares a PCG step at 1e-14
// with VegaFEM's direct step): on the beam (make_beam_mesh(4), E = 1e4, nu = 0.45,
// rho = 1000, gravity, x = 0 fixed, dt = 0.01, no damping), a 50-step fall with pcg-jacobi at a
// relative residual of 1e-14 ends where the cholmod fall does. Each solve is off by about
// cond(A) x 1e-14 of its step (cond ~ 18 here by CHOLMOD's rcond, which estimates it from the
// factor's diagonal, a lower bound), and backward Euler does not amplify earlier errors, so the
// falls should differ by ~2e-13 of the displacement at worst: bound 1e-12 (measured 6e-16). At
// 1e-10 they differ by 3.5e-12 and the test fails. PCG stops on its recurrence residual and
// reports the true one, which may end a little above the tolerance (9.1e-15 at most here): the
// reported residual is held to 2e-14.
TEST(IntegratorsAndSolvers, PcgAtDirectAccuracyFollowsTheCholmodFall) {
  const TetMesh mesh = make_beam_mesh(4);
  FemSystemOptions options;
  options.material = {.youngs_modulus = 1e4, .poisson_ratio = 0.45, .density = 1000};
  options.loads.gravity = Vec3(0, 0, -9.81);
  const auto system = testing::make_clamped_system(mesh, options);
  constexpr double kDirectAccuracy = 1e-14;
  const auto fall = [&](const std::string& solver) {
    IntegratorOptions integrator_options;
    integrator_options.linear_solver = solver;
    integrator_options.linear_solver_options.relative_tolerance = kDirectAccuracy;
    auto integrator = make_integrator("backward-euler", integrator_options);
    FemState state = make_rest_state(mesh);
    for (int step = 0; step < 50; ++step) {
      const StepReport report = integrator->step(*system, state, 0.01);
      EXPECT_TRUE(report.converged) << solver << " step " << step;
      EXPECT_LE(report.linear_residual, 2 * kDirectAccuracy) << solver << " step " << step;
    }
    return state.positions;
  };
  const Eigen::VectorXd with_cholmod = fall("cholmod");
  const Eigen::VectorXd with_pcg = fall("pcg-jacobi");
  const double displacement = (with_cholmod - make_rest_state(mesh).positions).norm();
  ASSERT_GT(displacement, 0.1);  // the beam has fallen (its tip by tens of cm)
  EXPECT_LT((with_pcg - with_cholmod).norm() / displacement, 1e-12);
}

}  // namespace
}  // namespace softcut::fem
