#pragma once
// Verification of the local FEM update against a rebuild from scratch (issue 4, "verification
// mode"). After a mesh edit, a FemSystem built anew on the edited mesh must hold what the locally
// updated one holds: every matrix entry and the right-hand side to 1e-12 relative (both sum the
// same element terms in the same order, so they agree far closer than that; a larger difference
// is a bug in the local path), and one step of a fresh integrator on it must give the same
// solution to the solver's tolerance.
//
// A relative difference is max_i |a_i - b_i| / max_i |b_i| (infinity norms, b = the rebuild),
// 0 when both are zero, infinite when the shapes differ.

#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "softcut/fem/fem_state.h"
#include "softcut/fem/fem_system.h"
#include "softcut/fem/integrator.h"

namespace softcut::coupling {

// Matrices and right-hand side agree to this (the bound).
inline constexpr double kVerifyMatrixTolerance = 1e-12;

struct QuantityDifference {
  std::string quantity;  // e.g. "stiffness matrix K(x)"
  double relative_difference = 0.0;
};

// Relative differences between the locally updated and the rebuilt system at `state`: the
// constrained dofs, lumped mass, consistent mass (if used), external forces, elastic forces and
// energy, the entries of K(x), and the right-hand side of the linearised backward-Euler step
// h (f + f_ext - D v - h K v) on the free dofs, D = alpha M + beta K (Baraff & Witkin 1998): what
// every implicit integrator's first solve is built from. `dt` > 0 is the step.
std::vector<QuantityDifference> compare_systems(const fem::FemSystem& local, const fem::FemSystem& rebuilt,
                                                const fem::FemState& state, double dt);

// Relative differences of the step results of the two paths, both started from `start`:
// velocities relative to the rebuilt path's velocity change over the step, positions relative
// to its position change (a difference against a zero change is infinite unless it is zero).
std::vector<QuantityDifference> compare_solutions(const fem::FemState& start, const fem::FemState& local,
                                                  const fem::FemState& rebuilt);

// Entry by entry, whatever the two sparsity layouts: e.g. the system matrices of the two paths'
// linear solves (Integrator::last_system_matrix).
double matrix_relative_difference(const fem::SparseMatrix& local, const fem::SparseMatrix& rebuilt);

// The largest of `differences` (an empty "none" entry with 0 for an empty list).
QuantityDifference largest_difference(std::span<const QuantityDifference> differences);

// The tolerance a step solution of the local path must meet against the rebuilt path, relative
// (see compare_solutions). Direct solvers solve the same matrix the same way: 1e-9 leaves room
// for rounding amplified by the condition number. An iterative solver stops at a relative
// residual `linear_tolerance`, so its solution can differ by up to about the condition number
// times that: 1e4 x, generous for the well-conditioned M + h^2 K of soft tissue. A Newton
// integrator stops at `newton_tolerance`; the two paths can take a different last iteration.
double solution_tolerance(const std::string& linear_solver, const fem::IntegratorOptions& options,
                          const std::string& integrator);

// The local update disagrees with the rebuild: a numerical failure (exit code 3 of softcut run),
// with a message naming the step, the quantity, the difference and the limit.
class FemUpdateMismatch : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace softcut::coupling
