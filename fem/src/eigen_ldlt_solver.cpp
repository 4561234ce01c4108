// The "eigen-ldlt" linear solver: Eigen's SimplicialLDLT, symbolic analysis reused per pattern.

#include <Eigen/SparseCholesky>

#include <sstream>

#include "linear_solver_backends.h"

namespace softcut::fem::detail {
namespace {

class EigenLdltSolver final : public LinearSolver {
 public:
  std::string_view name() const override { return "eigen-ldlt"; }

  bool accepts(SymmetricStorage) const override { return true; }
  void setup(const SparseMatrix& matrix) override { prepare(matrix, SymmetricStorage::full); }
  void setup_lower_triangle(const SparseMatrix& lower) override { prepare(lower, SymmetricStorage::lower_triangle); }

  LinearSolveReport solve(const Eigen::VectorXd& rhs, Eigen::VectorXd& solution) override {
    if (!factorized_) throw LinearSolverError("eigen-ldlt: solve() without a successful setup()");
    if (!rhs.allFinite()) throw LinearSolverError("eigen-ldlt: the right-hand side is not finite");
    solution = ldlt_.solve(rhs);
    ++counters_.solves;
    const double residual = checked_relative_residual("eigen-ldlt", *matrix_, storage_, rhs, solution);
    return {.converged = true, .iterations = 1, .relative_residual = residual};
  }

  void notify_topology_change(bool pattern_changed) override {
    LinearSolver::notify_topology_change(pattern_changed);
    analysis_outdated_ = analysis_outdated_ || pattern_changed;
    factorized_ = false;
  }

 private:
  // Either storage: the factorisation reads the CSR lower triangle (Eigen::Upper of the
  // column-major view), which both hold, so both give the same factor.
  void prepare(const SparseMatrix& matrix, SymmetricStorage storage) {
    if (!matrix.isCompressed() || matrix.rows() != matrix.cols())
      throw std::invalid_argument("eigen-ldlt: need a square compressed matrix");
    matrix_ = &matrix;
    storage_ = storage;
    factorized_ = false;
    const auto view = as_column_major(matrix);
    if (pattern_.changed(matrix) || analysis_outdated_) {
      analysis_outdated_ = false;
      ldlt_.analyzePattern(view);
      ++counters_.symbolic_analyses;
    }
    ldlt_.factorize(view);
    ++counters_.numeric_factorizations;
    if (ldlt_.info() != Eigen::Success)
      throw LinearSolverError("eigen-ldlt: factorisation failed (zero pivot)");
    // LDL^T exists for indefinite matrices too; the systems here must be SPD, so check D > 0.
    const Eigen::VectorXd& pivots = ldlt_.vectorD();
    Eigen::Index worst = 0;
    if (pivots.size() > 0 && !(pivots.minCoeff(&worst) > 0.0)) {
      std::ostringstream message;
      message << "eigen-ldlt: matrix is not positive definite (pivot " << worst << " = "
              << pivots(worst) << ")";
      throw LinearSolverError(message.str());
    }
    factorized_ = true;
  }

  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double, Eigen::ColMajor, int>, Eigen::Upper> ldlt_;
  const SparseMatrix* matrix_ = nullptr;
  SymmetricStorage storage_ = SymmetricStorage::full;
  PatternMemory pattern_;
  bool factorized_ = false;
  bool analysis_outdated_ = false;
};

}  // namespace

std::unique_ptr<LinearSolver> make_eigen_ldlt_solver(const LinearSolverOptions&) {
  return std::make_unique<EigenLdltSolver>();
}

}  // namespace softcut::fem::detail
