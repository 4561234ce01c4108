// backward-euler (linearised), backward-euler-newton and quasi-static.

#include <algorithm>
#include <cmath>
#include <iterator>
#include <sstream>

#include "integrator_backends.h"
#include "topology_change_forwarder.h"
#include "softcut/fem/stability_probes.h"
#include "system_matrix.h"

namespace softcut::fem::detail {
namespace {

void record(const LinearSolveReport& solve, StepReport& report) {
  report.linear_iterations += solve.iterations;
  report.linear_residual = std::max(report.linear_residual, solve.relative_residual);
  report.converged = report.converged && solve.converged;
}

// Linearised backward Euler (Baraff & Witkin, "Large steps in cloth simulation", SIGGRAPH 1998,
// eq. 16-18 with Rayleigh damping): with K and f at x_n,
//   (M + h D + h^2 K) dv = h (f + f_ext - D v_n - h K v_n),  D = alpha M + beta K,
//   v_{n+1} = v_n + dv,  x_{n+1} = x_n + h v_{n+1}.
// The system matrix is assembled as its lower triangle alone when the linear solver accepts it
// (SolverSystemMatrix): the assembly scatters 78 instead of 144 entries per tet and the matrix
// (and CHOLMOD's copy of it) is half as large. Lower, not upper: CHOLMOD's supernodal
// factorisation reads the CSC upper triangle with one permuted transpose (two from a lower one;
// see cholmod_factor_update.cpp), and in each CSR row the diagonal then comes last.
class LinearizedBackwardEuler final : public Integrator {
 public:
  explicit LinearizedBackwardEuler(const IntegratorOptions& options)
      : solver_(make_linear_solver(options.linear_solver, options.linear_solver_options)) {}

  std::string_view name() const override { return "backward-euler"; }
  void notify_topology_change(bool pattern_changed) override {
    topology_changes_.note(pattern_changed);
    system_matrix_.reset();
    velocity_change_.resize(0);
  }
  const LinearSolver* linear_solver() const override { return solver_.get(); }
  // In full whatever the solver was given (SolverSystemMatrix::full).
  const SparseMatrix* last_system_matrix() const override {
    return solver_->counters().numeric_factorizations > 0 ? system_matrix_.full() : nullptr;
  }

  StepReport step(const FemSystem& system, FemState& state, double dt) override {
    check_time_step(name(), dt);
    const auto& pattern = system.assembler().pattern();
    system_matrix_.prepare(pattern, *solver_);
    const SymmetricStorage storage = system_matrix_.storage();
    SparseMatrix& matrix = system_matrix_.matrix();
    StepReport report;
    ElasticForces forces;
    const double h = dt;
    const double alpha = system.damping().mass_coefficient;
    const double beta = system.damping().stiffness_coefficient;
    const Eigen::VectorXd& v = state.velocities;
    // A = (1 + h alpha) M + (h beta + h^2) K: the assembly writes the stiffness part W and W v
    // directly (K itself is never stored), then the mass is added (the diagonal, if lumped). The
    // rhs term h (beta + h) K v is W v.
    system.assembler().assemble_weighted_tangent(state.positions, v, system.stiffness_mode(), h * beta + h * h,
                                                 forces, storage, matrix, weighted_stiffness_times_v_);
    add_mass(system, 1.0 + h * alpha, matrix, storage);
    report.inverted_tets = forces.inverted_tets;
    Eigen::VectorXd rhs = h * (forces.forces + system.external_forces() - alpha * system.mass().apply(v)) -
                          weighted_stiffness_times_v_;

    const std::vector<int> constrained = system.constraints().constrained_dofs();
    topology_changes_.forward(system, constrained, *solver_);
    solver_->set_default_num_threads(system.assembler().num_threads());
    Eigen::VectorXd prescribed = Eigen::VectorXd::Zero(rhs.size());
    if (!constrained.empty()) {
      Eigen::VectorXd target = state.positions;
      system.constraints().apply_positions(system.mesh(), state.time + h, target);
      for (int dof : constrained) prescribed(dof) = (target(dof) - state.positions(dof)) / h - v(dof);
    }
    impose_dirichlet(pattern, constrained, prescribed, matrix, rhs, storage);
    pin_isolated_dofs(pattern, matrix, rhs, storage);

    system_matrix_.set_up(*solver_);
    if (velocity_change_.size() != rhs.size()) velocity_change_.setZero(rhs.size());
    record(solver_->solve(rhs, velocity_change_), report);

    FemState next = state;
    next.velocities += velocity_change_;
    next.positions += h * next.velocities;
    next.time += h;
    check_finite(next, "backward-euler step at t = " + std::to_string(state.time));
    state = std::move(next);
    return report;
  }

 private:
  std::unique_ptr<LinearSolver> solver_;
  TopologyChangeForwarder topology_changes_;
  SolverSystemMatrix system_matrix_;  // A
  Eigen::VectorXd velocity_change_;  // warm start of iterative solvers
  Eigen::VectorXd weighted_stiffness_times_v_;  // (h beta + h^2) K v
};

// Newton's method with backtracking (Armijo) line search on
//   Phi(x) = m/2 |x - x_tilde|_M^2 + d/2 |x - x_n|_D^2 + E(x) - f_ext . x,
// gradient g = m M (x - x_tilde) + d D (x - x_n) - f(x) - f_ext, Hessian m M + d D + K(x).
// Backward Euler: m = 1/h^2, d = 1/h, x_tilde = x_n + h v_n, D = alpha M + beta K(x_n) frozen so
// that Phi exists. Quasi-static: m = d = 0. If the exact tangent makes the Hessian indefinite,
// that iteration uses the warped stiffness (which is PSD) instead.
class NewtonIntegrator final : public Integrator {
 public:
  NewtonIntegrator(const IntegratorOptions& options, bool dynamic)
      : options_(options),
        dynamic_(dynamic),
        solver_(make_linear_solver(options.linear_solver, options.linear_solver_options)) {}

  std::string_view name() const override { return dynamic_ ? "backward-euler-newton" : "quasi-static"; }
  void notify_topology_change(bool pattern_changed) override {
    topology_changes_.note(pattern_changed);
    system_matrix_.reset();
    stiffness_ = SparseMatrix();
    damping_stiffness_ = SparseMatrix();
  }
  const LinearSolver* linear_solver() const override { return solver_.get(); }
  // In full whatever the solver was given (SolverSystemMatrix::full).
  const SparseMatrix* last_system_matrix() const override {
    return solver_->counters().numeric_factorizations > 0 ? system_matrix_.full() : nullptr;
  }

  StepReport step(const FemSystem& system, FemState& state, double dt) override {
    check_time_step(name(), dt);
    const auto& pattern = system.assembler().pattern();
    // K and K_n in the storage of the Hessian they are summed into.
    if (system_matrix_.prepare(pattern, *solver_)) {
      stiffness_ = pattern.make_matrix(system_matrix_.storage());
      damping_stiffness_ = pattern.make_matrix(system_matrix_.storage());
    }
    const SymmetricStorage storage = system_matrix_.storage();
    const double h = dt;
    const double mass_weight = dynamic_ ? 1.0 / (h * h) : 0.0;
    const double damping_weight = dynamic_ ? 1.0 / h : 0.0;
    const double alpha = dynamic_ ? system.damping().mass_coefficient : 0.0;
    const double beta = dynamic_ ? system.damping().stiffness_coefficient : 0.0;
    const Eigen::VectorXd& x_n = state.positions;
    const Eigen::VectorXd inertial_target = dynamic_ ? Eigen::VectorXd(x_n + h * state.velocities) : x_n;
    const std::vector<int> constrained = system.constraints().constrained_dofs();
    topology_changes_.forward(system, constrained, *solver_);
    solver_->set_default_num_threads(system.assembler().num_threads());
    const Eigen::VectorXd free_mask = Eigen::VectorXd::Ones(x_n.size()) - system.constrained_dof_mask();
    ElasticForces forces;
    if (beta > 0.0)
      system.assembler().assemble_tangent(x_n, StiffnessMode::warped, forces, storage, damping_stiffness_);

    // Potential and its gradient at x.
    const auto damping_times = [&](const Eigen::VectorXd& u) {
      Eigen::VectorXd result = alpha * system.mass().apply(u);
      if (beta > 0.0) result += beta * symmetric_product(damping_stiffness_, storage, u);
      return result;
    };
    const auto potential = [&](const Eigen::VectorXd& x, double elastic_energy) {
      const Eigen::VectorXd inertial = x - inertial_target;
      const Eigen::VectorXd moved = x - x_n;
      return 0.5 * mass_weight * inertial.dot(system.mass().apply(inertial)) +
             0.5 * damping_weight * moved.dot(damping_times(moved)) + elastic_energy -
             system.external_forces().dot(x);
    };
    const auto gradient = [&](const Eigen::VectorXd& x, const ElasticForces& at_x) {
      Eigen::VectorXd g = -at_x.forces - system.external_forces();
      if (dynamic_) g += mass_weight * system.mass().apply(x - inertial_target) + damping_weight * damping_times(x - x_n);
      return Eigen::VectorXd(g.cwiseProduct(free_mask));
    };

    Eigen::VectorXd x = inertial_target;
    system.constraints().apply_positions(system.mesh(), state.time + h, x);

    StepReport report;
    report.converged = false;
    double force_scale = 0.0;
    Eigen::VectorXd step_direction = Eigen::VectorXd::Zero(x.size());
    for (int iteration = 0;; ++iteration) {
      system.assembler().assemble_tangent(x, system.stiffness_mode(), forces, storage, stiffness_);
      report.inverted_tets = forces.inverted_tets;
      const Eigen::VectorXd g = gradient(x, forces);
      if (iteration == 0) {
        force_scale = system.external_forces().norm() + forces.forces.norm() +
                      mass_weight * system.mass().apply(x - x_n).norm();
        if (!(force_scale > 0.0)) force_scale = 1.0;
      }
      report.newton_residual = g.norm() / force_scale;
      if (!std::isfinite(report.newton_residual))
        throw SimulationDiverged(std::string(name()) + ": non-finite residual at t = " + std::to_string(state.time));
      if (report.newton_residual <= options_.newton_tolerance) {
        report.converged = true;
        break;
      }
      if (iteration == options_.max_newton_iterations) break;
      report.newton_iterations = iteration + 1;

      Eigen::VectorXd rhs = -g;
      solve_newton_system(system, mass_weight, damping_weight, alpha, beta, x, forces, constrained, rhs,
                          step_direction, report, /*force_warped=*/false);
      double slope = g.dot(step_direction);
      if (!(slope < 0.0) && system.stiffness_mode() == StiffnessMode::exact_tangent) {
        // The exact tangent is indefinite here (strongly compressed elements) and an iterative
        // solver returned no descent direction: this iteration uses the warped stiffness (PSD).
        solve_newton_system(system, mass_weight, damping_weight, alpha, beta, x, forces, constrained, rhs,
                            step_direction, report, /*force_warped=*/true);
        slope = g.dot(step_direction);
      }

      // Backtracking line search: Armijo with c = 1e-4, at most 20 halvings.
      const double phi = potential(x, forces.elastic_energy);
      double fraction = 1.0;
      ElasticForces trial_forces;
      Eigen::VectorXd trial;
      for (int halving = 0;; ++halving) {
        trial = x + fraction * step_direction;
        system.assembler().assemble_forces(trial, trial_forces);
        const double trial_phi = potential(trial, trial_forces.elastic_energy);
        // The second test accepts steps whose change is below the rounding of Phi.
        if (trial_phi <= phi + 1e-4 * fraction * slope ||
            std::abs(trial_phi - phi) <= 1e-14 * (std::abs(phi) + std::abs(forces.elastic_energy)) ||
            halving == 20)
          break;
        fraction *= 0.5;
        ++report.line_search_halvings;
      }
      x = trial;
    }

    FemState next = state;
    next.positions = x;
    next.velocities = dynamic_ ? Eigen::VectorXd((x - x_n) / h) : Eigen::VectorXd::Zero(x.size());
    next.time += h;
    check_finite(next, std::string(name()) + " step at t = " + std::to_string(state.time));
    state = std::move(next);
    return report;
  }

 private:
  void solve_newton_system(const FemSystem& system, double mass_weight, double damping_weight, double alpha,
                           double beta, const Eigen::VectorXd& x, ElasticForces& forces,
                           const std::vector<int>& constrained, const Eigen::VectorXd& rhs,
                           Eigen::VectorXd& direction, StepReport& report, bool force_warped) {
    const auto& pattern = system.assembler().pattern();
    const SymmetricStorage storage = system_matrix_.storage();
    SparseMatrix& matrix = system_matrix_.matrix();
    const auto build_and_solve = [&](const SparseMatrix& stiffness) {
      // H = (m + d alpha) M + K + d beta K_n, all three in `storage`.
      combine_mass_and_stiffness(system, mass_weight + damping_weight * alpha, stiffness, 1.0, matrix, storage);
      if (beta > 0.0) {
        const double weight = damping_weight * beta;
        for (int e = 0; e < pattern.num_entries(storage); ++e)
          matrix.valuePtr()[e] += weight * damping_stiffness_.valuePtr()[e];
      }
      Eigen::VectorXd b = rhs;
      impose_dirichlet(pattern, constrained, Eigen::VectorXd::Zero(b.size()), matrix, b, storage);
      pin_isolated_dofs(pattern, matrix, b, storage);
      system_matrix_.set_up(*solver_);
      record(solver_->solve(b, direction), report);
    };
    if (force_warped) {
      system.assembler().assemble_tangent(x, StiffnessMode::warped, forces, storage, stiffness_);
      build_and_solve(stiffness_);
      return;
    }
    try {
      build_and_solve(stiffness_);
    } catch (const LinearSolverError&) {
      if (system.stiffness_mode() != StiffnessMode::exact_tangent) throw;
      system.assembler().assemble_tangent(x, StiffnessMode::warped, forces, storage, stiffness_);
      build_and_solve(stiffness_);
    }
  }

  IntegratorOptions options_;
  bool dynamic_;
  std::unique_ptr<LinearSolver> solver_;
  TopologyChangeForwarder topology_changes_;
  SolverSystemMatrix system_matrix_;            // the Hessian H
  SparseMatrix stiffness_, damping_stiffness_;  // K(x) and K_n, stored like H
};

}  // namespace

std::unique_ptr<Integrator> make_linearized_backward_euler(const IntegratorOptions& options) {
  return std::make_unique<LinearizedBackwardEuler>(options);
}
std::unique_ptr<Integrator> make_newton_backward_euler(const IntegratorOptions& options) {
  return std::make_unique<NewtonIntegrator>(options, true);
}
std::unique_ptr<Integrator> make_quasi_static(const IntegratorOptions& options) {
  return std::make_unique<NewtonIntegrator>(options, false);
}

}  // namespace softcut::fem::detail
