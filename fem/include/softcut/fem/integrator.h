#pragma once
// One interface for time integrators of a FemSystem, and a registry that makes one by name.
//
// Built-in names (h = dt, f = elastic force, K = -df/dx, D = alpha M + beta K):
//   backward-euler        linearised implicit Euler (Baraff & Witkin 1998): one solve of
//                         (M + h D + h^2 K) dv = h (f + f_ext - D v - h K v) per step.
//   backward-euler-newton implicit Euler solved by Newton's method on the incremental potential
//                         1/(2h^2) |x - x_n - h v_n|_M^2 + 1/(2h) |x - x_n|_D^2 + E(x) - f_ext.x
//                         (D frozen at x_n), with backtracking line search, to a residual tolerance
//                         and an iteration cap that is reported.
//   symplectic-euler      v += h M^-1 (f + f_ext - alpha M v); x += h v (lumped mass, explicit).
//   central-difference    velocity Verlet form of the central difference method (lumped mass).
//   quasi-static          Newton to the equilibrium f(x) + f_ext = 0 with the constraints at t + h;
//                         velocities set to zero.
//   sundials-arkode       SUNDIALS ARKODE ARKStep, default implicit (DIRK) method with adaptive
//                         internal steps up to t + h, lumped mass; its Newton systems are reduced
//                         to (M + gamma D + gamma^2 K) dv = r and solved by `linear_solver`
//                         through a custom SUNDIALS linear solver.
// Constrained nodes follow their prescribed motion: x_{n+1} = target(t_n + h).

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "softcut/fem/fem_system.h"
#include "softcut/fem/linear_solver.h"

namespace softcut::fem {

struct IntegratorOptions {
  std::string linear_solver = "cholmod";
  LinearSolverOptions linear_solver_options;
  // Newton (backward-euler-newton, quasi-static): stop when the free-dof residual norm is below
  // newton_tolerance times a force scale (|f_ext| + |f(x_start)| + |M (x_start - x_n)| / h^2).
  double newton_tolerance = 1e-8;
  int max_newton_iterations = 30;
  // sundials-arkode: local error tolerances of the adaptive steps (absolute in m and m/s).
  double ode_relative_tolerance = 1e-6;
  double ode_absolute_tolerance = 1e-8;
};

struct StepReport {
  bool converged = true;             // false if Newton hit its cap or an iterative solve did not converge
  int newton_iterations = 0;         // 0 for non-Newton integrators
  int linear_iterations = 0;         // summed over the step's linear solves
  double linear_residual = 0.0;      // largest relative residual of the step's linear solves
  double newton_residual = 0.0;      // final residual / force scale (Newton only)
  int line_search_halvings = 0;
  int inverted_tets = 0;             // at the step's last force evaluation
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual std::string_view name() const = 0;
  // Advances `state` by dt > 0. Throws std::invalid_argument for a bad dt, LinearSolverError from
  // the solver, and SimulationDiverged (stability_probes.h) if the new state is not finite
  // (the state is then left at its last good value).
  virtual StepReport step(const FemSystem& system, FemState& state, double dt) = 0;
  // Tells the integrator that its system's mesh changed (FemSystem::apply_topology_change): it
  // drops every vector and matrix of the old size or pattern and passes the news to its linear
  // solver (LinearSolver::notify_topology_change). Integrators also remake their matrices by
  // themselves when the pattern id changes, but only this call makes pcg-factor rebuild its
  // preconditioner when the pattern stayed the same.
  virtual void notify_topology_change(bool pattern_changed) { (void)pattern_changed; }
  // The linear solver, for its counters (nullptr for explicit integrators).
  virtual const LinearSolver* linear_solver() const { return nullptr; }
  // The SPD system matrix of the last linear solve (Dirichlet rows imposed), for condition
  // probes; nullptr for explicit integrators, before the first step and after
  // notify_topology_change() until the next step. Stored in full in the stiffness pattern's
  // layout even when the solver was given the lower triangle (then expanded by the pattern on
  // the first call after a step), so the system of the last step must still exist. Throws
  // std::logic_error if its stiffness pattern changed (a cut) without notify_topology_change().
  virtual const SparseMatrix* last_system_matrix() const { return nullptr; }
  // Whether step() accepts a system with stiffness-proportional (Rayleigh beta) damping. The
  // explicit integrators do not: it needs K v, the stiffness matrix they are meant to avoid.
  // Lets a scene reject the combination as bad input before it runs.
  virtual bool supports_stiffness_damping() const { return true; }
};

using IntegratorFactory = std::function<std::unique_ptr<Integrator>(const IntegratorOptions&)>;

// Throws std::invalid_argument naming the known integrators if `name` is not registered.
std::unique_ptr<Integrator> make_integrator(std::string_view name, const IntegratorOptions& options = {});
void register_integrator(const std::string& name, IntegratorFactory factory);
std::vector<std::string> integrator_names();

}  // namespace softcut::fem
