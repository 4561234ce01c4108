#pragma once
// Helpers of the implicit integrators: system matrices in the stiffness pattern and Dirichlet
// rows (private to the library).

#include <cstdint>
#include <span>

#include "softcut/fem/fem_system.h"
#include "linear_solver_backends.h"

namespace softcut::fem::detail {

// The system matrix an implicit integrator hands its linear solver, stored the way the solver
// takes it: as its lower triangle when the solver accepts that (LinearSolver::accepts; every
// built-in solver does), else in full (a user's solver that reads whole rows). The lower
// triangle halves the matrix and the assembly's scatter (78 of a tet's 144 entries), and the
// built-in solvers read only that triangle of a full matrix anyway (CHOLMOD stype +1 on the CSC
// view, Eigen's Upper of it, PCG's SymmetricProduct), so it costs them no copy. The same rule for
// every implicit integrator (backward-euler, backward-euler-newton, quasi-static, sundials-arkode).
class SolverSystemMatrix {
 public:
  // Makes a zero matrix of `pattern` in the storage `solver` accepts, unless the matrix already
  // is one (same pattern id and storage). Returns whether it was made, for the caller's other
  // matrices of the same storage.
  bool prepare(const StiffnessPattern& pattern, const LinearSolver& solver);
  // Forgets the matrix (after a topology change): full() is null until the next prepare().
  void reset();

  SymmetricStorage storage() const { return storage_; }
  SparseMatrix& matrix() { return matrix_; }
  // setup() or setup_lower_triangle() of `solver` with the matrix, as stored.
  void set_up(LinearSolver& solver);
  // The matrix in full in the pattern's full layout (Integrator::last_system_matrix()): the
  // stored one, or its lower triangle expanded by StiffnessPattern::expand_lower_triangle on the
  // first call after set_up() (a copy kept until the next set_up()). Null before the first
  // prepare() and after reset(). The pattern of the last prepare() must still exist; throws
  // std::logic_error, in either storage, if it has changed since (the integrator's
  // notify_topology_change() resets).
  const SparseMatrix* full() const;

 private:
  SparseMatrix matrix_;
  SymmetricStorage storage_ = SymmetricStorage::full;
  const StiffnessPattern* pattern_ = nullptr;  // of the last prepare()
  std::uint64_t pattern_id_ = 0;               // its id then
  mutable SparseMatrix expanded_;              // matrix_ in full, made by full()
  mutable bool expanded_valid_ = false;
};

// out = mass_weight M + stiffness_weight K, entry by entry in the shared pattern. `out` and
// `stiffness` must come from system.assembler().pattern().make_matrix(storage).
void combine_mass_and_stiffness(const FemSystem& system, double mass_weight, const SparseMatrix& stiffness,
                                double stiffness_weight, SparseMatrix& out,
                                SymmetricStorage storage = SymmetricStorage::full);

// out += mass_weight M in the shared pattern: the diagonal for a lumped mass, every entry for a
// consistent one (those of the lower triangle, for a lower-triangle `out`). With
// CorotationalAssembler::assemble_weighted_tangent this forms the system matrix of the
// linearised implicit step without a pass over K.
void add_mass(const FemSystem& system, double mass_weight, SparseMatrix& out,
              SymmetricStorage storage = SymmetricStorage::full);

// Imposes u_c = values(c) on the dofs `dofs` of A u = rhs while keeping A symmetric and its pattern:
// rhs_r -= A_rc values(c) for free r, then row and column c are zeroed except the diagonal d_c
// (kept, so the scaling of A is unchanged) and rhs_c = d_c values(c). A dof with a zero diagonal
// (a node no tet uses) gets d = 1. With a lower-triangle `a` the same is done on the stored
// entries: row c left of its diagonal holds A_cr for r < c, and column c below it (A_rc for
// r > c) is reached through the full pattern's transposes; the result is the lower triangle of
// the full version's (the rhs uses A_rc where the full version reads A_cr, equal to rounding).
void impose_dirichlet(const StiffnessPattern& pattern, std::span<const int> dofs,
                      const Eigen::VectorXd& values, SparseMatrix& a, Eigen::VectorXd& rhs,
                      SymmetricStorage storage = SymmetricStorage::full);

// Gives massless dofs (no live tet) a unit diagonal so the system stays non-singular; their rhs
// is zero, so they do not move. (Their rows and columns are zero: no tet adds to them.)
void pin_isolated_dofs(const StiffnessPattern& pattern, SparseMatrix& a, Eigen::VectorXd& rhs,
                       SymmetricStorage storage = SymmetricStorage::full);

}  // namespace softcut::fem::detail
