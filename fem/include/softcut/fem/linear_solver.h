#pragma once
// One interface for the sparse symmetric positive definite solves of the implicit integrators,
// and a registry that makes a solver from its name (a new solver is one class and one
// register_linear_solver line).
//
// Built-in names:
//   cholmod     CHOLMOD supernodal LL^T; the symbolic analysis (ordering + elimination tree) is
//               reused while the matrix pattern stays the same, and only refactorised numerically;
//               a matrix equal to the factorised one (bit for bit) is not refactorised at all.
//   eigen-ldlt  Eigen's SimplicialLDLT (AMD ordering), symbolic analysis reused the same way.
//   pcg-jacobi  preconditioned conjugate gradients, Jacobi (diagonal) preconditioner.
//   pcg-ic      PCG with Eigen's IncompleteCholesky (zero fill-in beyond the pattern, AMD order),
//               kept across setups of the same pattern while it stays effective
//               (LinearSolverOptions::preconditioner_refresh_growth).
//   pcg-factor  PCG preconditioned by the CHOLMOD factor of a constant matrix: the first matrix
//               set up (e.g. M + h^2 K0 at rest) is factorised and kept across setups.
// Iterative solvers start from the `solution` passed in (warm start).
//
// After a cut (notify_topology_change with a LinearSystemChange naming the changed rows), cholmod
// and pcg-factor modify their CHOLMOD factor in place (rows deleted and added again, CHOLMOD's
// Modify module; cholmod_factor_update.h) instead of factorising from scratch:
//   cholmod     when the next matrix differs from the factorised one only in the changed rows
//               (a system matrix constant between cuts; a corotated one changes everywhere and
//               is refactorised as before);
//   pcg-factor  its constant matrix takes the changed rows and columns from the next setup()
//               matrix and keeps its other entries, and its factor follows.
// Both fall back to a full factorisation when the modification would take longer (estimated;
// LinearSolverOptions::max_modification_cost_ratio), when the change is large (> 10% of the
// rows), when the new rows exceed the spare capacity kept in the factor, or when the fill of the
// modified factor has grown by half; the counters tell which happened.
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
  // cholmod, pcg-factor: modify the factor in place after a topology change when they can
  // (false: always factorise from scratch, the reference the in-place path is tested against).
  bool modify_factor_in_place = true;
  // ... but only when the estimated time of the modification is below this fraction of that of a
  // full factorisation (the model, calibrated on this machine, is in cholmod_factor_update.cpp:
  // each changed row costs a pass over the columns of L on its path to the root of the
  // elimination tree, which in 3D crosses the large top separators). Tests raise it to force the
  // in-place path on small meshes, where refactorising is cheap.
  double max_modification_cost_ratio = 1.0;
  // pcg-ic: the incomplete factor of an earlier matrix preconditions the later ones (same
  // pattern, no topology change) until a solve needs more than this times the iterations of the
  // first solve after the factor was built, plus one; the next setup then rebuilds it. The
  // result is unaffected (PCG still stops at relative_tolerance), only the iterations change.
  // 0: rebuild at every setup.
  double preconditioner_refresh_growth = 1.5;
  // pcg-*: threads of the products A p and the vector updates (rows split between them; each
  // iteration has three fork-joins with a team of threads kept by the solver). 0: the count
  // passed to LinearSolver::set_default_num_threads (the implicit integrators pass their
  // system's FemSystemOptions::num_threads), 1 if none was. The result differs from the serial
  // one by rounding only (other sums in other orders).
  int num_threads = 0;
  // ... used only for systems of at least this many rows: below, one iteration is too short for
  // the fork-joins to pay (measured in benchmarks/results/microbenchmarks/step-breakdown.md).
  int parallel_min_rows = 6000;
};

struct LinearSolveReport {
  bool converged = false;
  int iterations = 0;              // 1 for direct solvers
  double relative_residual = 0.0;  // |b - A x| / |b| (0 when b = 0)
};

// How much work the solver has done (tests use these to prove reuse).
struct LinearSolverCounters {
  int symbolic_analyses = 0;
  int numeric_factorizations = 0;  // full ones, or preconditioner builds
  int solves = 0;
  int topology_changes = 0;        // notify_topology_change() calls
  // How the factor followed topology changes (cholmod, pcg-factor):
  int factor_modifications = 0;    // changes absorbed by modifying the factor in place
  int rows_modified = 0;           // rows deleted and re-added (or added) by those modifications
  int full_refactorizations = 0;   // changes answered by a full factorisation instead
  // cholmod, pcg-factor: symbolic analyses that kept the matrix's own (postordered) row order,
  // at most 1.25x the flops and the entries of L of CHOLMOD's fill-reducing order (a banded
  // matrix: a mesh numbered slice by slice along its longest axis, as make_beam_mesh does);
  // never once the factor has been asked to follow a topology change in place.
  int natural_orderings = 0;
  int unchanged_matrix_reuses = 0; // cholmod: setups whose matrix equalled the factorised one
  int preconditioner_reuses = 0;   // pcg-ic: setups that kept the factor of an earlier matrix
  int parallel_solves = 0;         // pcg-*: solves whose iterations ran on more than one thread
};

// What a topology change did to the linear systems (LinearSolver::notify_topology_change).
// Rows keep their numbers across a change; new rows are appended. The rows not listed keep
// their entries: every entry A_ij with neither i nor j listed is the same before and after.
struct LinearSystemChange {
  bool pattern_changed = false;  // the sparsity pattern differs (new rows, or new or lost entries)
  // The rows (= columns, the matrices are symmetric) whose entries may differ, sorted, without
  // duplicates, each < num_rows; rows >= the old size are new. Ignored if all_rows_changed.
  std::vector<int> changed_rows;
  bool all_rows_changed = false;  // nothing is known (the bool overload says this)
  int num_rows = 0;               // the size of the matrices from now on (0: unknown)

  static LinearSystemChange everything(bool pattern_changed) {
    LinearSystemChange change;
    change.pattern_changed = pattern_changed;
    change.all_rows_changed = true;
    return change;
  }
  // Adds a later change that arrives before the solver has seen this one (several changes before
  // one setup add up): the pattern changed if either says so, all rows if either says so, else
  // the union of the rows; the size is the later one's.
  void merge(const LinearSystemChange& later);
};

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;

  virtual std::string_view name() const = 0;
  // Prepares solves with `matrix` (symmetric, stored in full). Direct solvers factorise here and
  // throw LinearSolverError if the matrix is not positive definite. The solver keeps a reference:
  // `matrix` must stay alive and unchanged until the last solve() of this setup.
  virtual void setup(const SparseMatrix& matrix) = 0;

  // Whether setup_lower_triangle() may be called: the solver reads a symmetric matrix from its
  // lower triangle alone (SymmetricStorage::lower_triangle). Every solver takes full storage;
  // the default answer for the lower triangle is no, so a solver that reads whole rows (a user's
  // own, registered with register_linear_solver) is always given the whole matrix. Every
  // built-in solver says yes (cholmod and pcg-factor gather the changed rows whole from it for the
  // in-place modification of their factor at a cut). Every implicit integrator
  // (backward-euler, backward-euler-newton, quasi-static, sundials-arkode) asks, and assembles
  // only the lower triangle (half the memory, 78 of 144 entries per tet scattered) for a solver
  // that says yes.
  virtual bool accepts(SymmetricStorage storage) const { return storage == SymmetricStorage::full; }
  // setup() for a symmetric matrix of which `lower` stores the lower triangle (rows hold their
  // columns <= row, sorted, the diagonal last). Same contract as setup(); the default throws
  // std::logic_error (accepts(lower_triangle) is false).
  virtual void setup_lower_triangle(const SparseMatrix& lower);
  // Solves A x = b for the matrix of the last setup(). `solution` is the initial guess of an
  // iterative solver (reset to zero if its size is wrong).
  virtual LinearSolveReport solve(const Eigen::VectorXd& rhs, Eigen::VectorXd& solution) = 0;
  // Tells the solver that the system's mesh changed (a cut, FemSystem::apply_topology_change).
  // The next setup() redoes the symbolic analysis only if `pattern_changed` (cholmod,
  // eigen-ldlt; they also detect a different pattern themselves), and rebuilds what it keeps
  // across setups in any case (pcg-factor's constant factor, whose matrix has changed values).
  // The bool overload says nothing of which rows changed (everything may have).
  virtual void notify_topology_change(bool pattern_changed) {
    (void)pattern_changed;
    ++counters_.topology_changes;
  }
  // The same news with the changed rows, so that a solver can modify what it keeps instead of
  // rebuilding it. A solver that does not override this treats it as the bool overload, which
  // is always correct.
  virtual void notify_topology_change(const LinearSystemChange& change) {
    notify_topology_change(change.pattern_changed);
  }

  // The thread count to use when LinearSolverOptions::num_threads is 0 (>= 1; solvers without
  // threads ignore it).
  virtual void set_default_num_threads(int num_threads) { (void)num_threads; }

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
