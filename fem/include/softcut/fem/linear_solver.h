#pragma once
// One interface for the sparse symmetric positive definite solves of the implicit integrators,
// and a registry that makes a solver from its name (a new solver is one class and one
// register_linear_solver line).
//
// Built-in names:
//   cholmod     CHOLMOD supernodal LL^T; the symbolic analysis (ordering + elimination tree) is
//               reused while the matrix pattern stays the same, and only refactorised numerically.
//   eigen-ldlt  Eigen's SimplicialLDLT (AMD ordering), symbolic analysis reused the same way.
//   pcg-jacobi  preconditioned conjugate gradients, Jacobi (diagonal) preconditioner.
//   pcg-ic      PCG with Eigen's IncompleteCholesky (zero fill-in beyond the pattern, AMD order).
//   pcg-factor  PCG preconditioned by the CHOLMOD factor of a constant matrix: the first matrix
//               set up (e.g. M + h^2 K0 at rest) is factorised and kept until the pattern changes
//               or notify_topology_change() says the mesh changed.
// Iterative solvers start from the `solution` passed in (warm start).
//
// Errors: a matrix that is not positive definite (a non-positive pivot, or p^T A p <= 0 in PCG),
// a breakdown, or a non-finite value throws LinearSolverError; no NaN is ever returned. An
// iterative solver that reaches its iteration cap returns converged = false with its residual.

#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "softcut/fem/fem_types.h"

namespace softcut::fem {

class LinearSolverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct LinearSolverOptions {
  double relative_tolerance = 1e-8;  // iterative: stop when |b - A x| <= tol |b|
  int max_iterations = 0;            // iterative: 0 means the number of unknowns
};

struct LinearSolveReport {
  bool converged = false;
  int iterations = 0;              // 1 for direct solvers
  double relative_residual = 0.0;  // |b - A x| / |b| (0 when b = 0)
};

// How much work the solver has done (tests use these to prove reuse).
struct LinearSolverCounters {
  int symbolic_analyses = 0;
  int numeric_factorizations = 0;  // or preconditioner builds
  int solves = 0;
  int topology_changes = 0;        // notify_topology_change() calls
};

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;

  virtual std::string_view name() const = 0;
  // Prepares solves with `matrix` (symmetric, stored in full). Direct solvers factorise here and
  // throw LinearSolverError if the matrix is not positive definite. The solver keeps a reference:
  // `matrix` must stay alive and unchanged until the last solve() of this setup.
  virtual void setup(const SparseMatrix& matrix) = 0;
  // Solves A x = b for the matrix of the last setup(). `solution` is the initial guess of an
  // iterative solver (reset to zero if its size is wrong).
  virtual LinearSolveReport solve(const Eigen::VectorXd& rhs, Eigen::VectorXd& solution) = 0;
  // Tells the solver that the system's mesh changed (a cut, FemSystem::apply_topology_change).
  // The next setup() redoes the symbolic analysis only if `pattern_changed` (cholmod,
  // eigen-ldlt; they also detect a different pattern themselves), and rebuilds what it keeps
  // across setups in any case (pcg-factor's constant factor, whose matrix has changed values).
  virtual void notify_topology_change(bool pattern_changed) {
    (void)pattern_changed;
    ++counters_.topology_changes;
  }

  // Reciprocal condition estimate of the last factorised matrix, if the backend has one.
  virtual std::optional<double> reciprocal_condition_estimate() const { return std::nullopt; }

  const LinearSolverCounters& counters() const { return counters_; }

 protected:
  LinearSolverCounters counters_;
};

using LinearSolverFactory = std::function<std::unique_ptr<LinearSolver>(const LinearSolverOptions&)>;

// Throws std::invalid_argument naming the known solvers if `name` is not registered.
std::unique_ptr<LinearSolver> make_linear_solver(std::string_view name,
                                                 const LinearSolverOptions& options = {});
// Adds or replaces a factory.
void register_linear_solver(const std::string& name, LinearSolverFactory factory);
std::vector<std::string> linear_solver_names();

}  // namespace softcut::fem
