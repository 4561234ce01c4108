#pragma once
// Factories of the built-in linear solvers (private to the library; the registry names them).

#include <memory>

#include "softcut/fem/linear_solver.h"

namespace softcut::fem::detail {

std::unique_ptr<LinearSolver> make_cholmod_solver(const LinearSolverOptions& options);
std::unique_ptr<LinearSolver> make_eigen_ldlt_solver(const LinearSolverOptions& options);
std::unique_ptr<LinearSolver> make_pcg_jacobi_solver(const LinearSolverOptions& options);
std::unique_ptr<LinearSolver> make_pcg_incomplete_cholesky_solver(const LinearSolverOptions& options);
std::unique_ptr<LinearSolver> make_pcg_constant_factor_solver(const LinearSolverOptions& options);

// A u for a symmetric A stored as `storage` (for the lower triangle L: A = L + L^T - diag L).
Eigen::VectorXd symmetric_product(const SparseMatrix& a, SymmetricStorage storage, const Eigen::VectorXd& u);

// |b - A x| / |b|, or |A x| if b = 0, for `matrix` stored as `storage`. Throws LinearSolverError
// naming `solver` on a non-finite x.
double checked_relative_residual(const char* solver, const SparseMatrix& matrix, SymmetricStorage storage,
                                 const Eigen::VectorXd& rhs, const Eigen::VectorXd& solution);

// The same CSR arrays read as a column-major matrix: equal to `matrix`, which is symmetric, if
// stored in full. Its upper triangle (Eigen::Upper) is the CSR lower triangle, which both storages
// hold: the direct solvers and pcg-ic read that one, so a full matrix and its lower triangle give
// them the same values.
inline Eigen::Map<const Eigen::SparseMatrix<double, Eigen::ColMajor, int>> as_column_major(
    const SparseMatrix& matrix) {
  return {matrix.rows(), matrix.cols(), matrix.nonZeros(), matrix.outerIndexPtr(),
          matrix.innerIndexPtr(), matrix.valuePtr()};
}

// Remembers a pattern and tells whether a new matrix has the same one.
class PatternMemory {
 public:
  // True if `matrix` has a different pattern than the last call (or this is the first call).
  bool changed(const SparseMatrix& matrix);

 private:
  std::vector<int> outer_;
  std::vector<int> inner_;
};

}  // namespace softcut::fem::detail
