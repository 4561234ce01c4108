#pragma once
// Helpers of the implicit integrators: system matrices in the stiffness pattern and Dirichlet
// rows (private to the library).

#include <span>

#include "softcut/fem/fem_system.h"

namespace softcut::fem::detail {

// out = mass_weight M + stiffness_weight K, entry by entry in the shared pattern. `out` and
// `stiffness` must come from system.assembler().pattern().make_matrix().
void combine_mass_and_stiffness(const FemSystem& system, double mass_weight, const SparseMatrix& stiffness,
                                double stiffness_weight, SparseMatrix& out);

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
