// The "cholmod" linear solver: CHOLMOD supernodal LL^T with symbolic-analysis reuse.

#include <cholmod.h>

#include <sstream>

#include "linear_solver_backends.h"

namespace softcut::fem::detail {
namespace {

class CholmodSolver final : public LinearSolver {
 public:
  CholmodSolver() {
    cholmod_start(&common_);
    common_.supernodal = CHOLMOD_SUPERNODAL;
    common_.final_ll = 1;  // keep LL^T (the supernodal factor is LL^T anyway)
    common_.print = 0;     // errors come back as status codes, reported by us
  }
  ~CholmodSolver() override {
    if (factor_ != nullptr) cholmod_free_factor(&factor_, &common_);
    cholmod_finish(&common_);
  }
  CholmodSolver(const CholmodSolver&) = delete;
  CholmodSolver& operator=(const CholmodSolver&) = delete;

  std::string_view name() const override { return "cholmod"; }

  void setup(const SparseMatrix& matrix) override {
    if (!matrix.isCompressed() || matrix.rows() != matrix.cols())
      throw std::invalid_argument("cholmod: need a square compressed matrix");
    matrix_ = &matrix;
    cholmod_sparse view = as_cholmod(matrix);
    // changed() also records the new pattern, so it is evaluated first.
    if (pattern_.changed(matrix) || factor_ == nullptr || analysis_outdated_) {
      analysis_outdated_ = false;
      if (factor_ != nullptr) cholmod_free_factor(&factor_, &common_);
      factor_ = cholmod_analyze(&view, &common_);
      if (factor_ == nullptr || common_.status < CHOLMOD_OK)
        throw LinearSolverError("cholmod: symbolic analysis failed (status " +
                                std::to_string(common_.status) + ")");
      ++counters_.symbolic_analyses;
    }
    const int ok = cholmod_factorize(&view, factor_, &common_);
    ++counters_.numeric_factorizations;
    if (common_.status == CHOLMOD_NOT_POSDEF || factor_->minor < factor_->n) {
      std::ostringstream message;
      message << "cholmod: matrix is not positive definite (pivot " << factor_->minor << " of "
              << factor_->n << " failed)";
      factorized_ = false;
      throw LinearSolverError(message.str());
    }
    if (!ok || common_.status < CHOLMOD_OK)
      throw LinearSolverError("cholmod: numeric factorisation failed (status " +
                              std::to_string(common_.status) + ")");
    rcond_ = cholmod_rcond(factor_, &common_);
    factorized_ = true;
  }

  LinearSolveReport solve(const Eigen::VectorXd& rhs, Eigen::VectorXd& solution) override {
    if (!factorized_) throw LinearSolverError("cholmod: solve() without a successful setup()");
    if (rhs.size() != matrix_->rows()) throw std::invalid_argument("cholmod: rhs has the wrong size");
    if (!rhs.allFinite()) throw LinearSolverError("cholmod: the right-hand side is not finite");
    Eigen::VectorXd rhs_copy = rhs;
    cholmod_dense rhs_view{};
    rhs_view.nrow = static_cast<std::size_t>(rhs.size());
    rhs_view.ncol = 1;
    rhs_view.nzmax = rhs_view.nrow;
    rhs_view.d = rhs_view.nrow;
    rhs_view.x = rhs_copy.data();
    rhs_view.xtype = CHOLMOD_REAL;
    rhs_view.dtype = CHOLMOD_DOUBLE;
    cholmod_dense* result = cholmod_solve(CHOLMOD_A, factor_, &rhs_view, &common_);
    if (result == nullptr) throw LinearSolverError("cholmod: solve failed");
    solution = Eigen::Map<const Eigen::VectorXd>(static_cast<const double*>(result->x), rhs.size());
    cholmod_free_dense(&result, &common_);
    ++counters_.solves;
    const double residual = checked_relative_residual("cholmod", *matrix_, rhs, solution);
    return {.converged = true, .iterations = 1, .relative_residual = residual};
  }

  void notify_topology_change(bool pattern_changed) override {
    LinearSolver::notify_topology_change(pattern_changed);
    analysis_outdated_ = analysis_outdated_ || pattern_changed;
    factorized_ = false;
  }

  std::optional<double> reciprocal_condition_estimate() const override {
    if (!factorized_) return std::nullopt;
    return rcond_;
  }

 private:
  // A view of the CSR arrays as CHOLMOD CSC. The matrix is symmetric and stored in full, so the
  // CSR of A is the CSC of A^T = A; stype = -1 makes CHOLMOD read only the lower triangle.
  static cholmod_sparse as_cholmod(const SparseMatrix& matrix) {
    cholmod_sparse view{};
    view.nrow = static_cast<std::size_t>(matrix.rows());
    view.ncol = static_cast<std::size_t>(matrix.cols());
    view.nzmax = static_cast<std::size_t>(matrix.nonZeros());
    view.p = const_cast<int*>(matrix.outerIndexPtr());
    view.i = const_cast<int*>(matrix.innerIndexPtr());
    view.x = const_cast<double*>(matrix.valuePtr());
    view.stype = -1;
    view.itype = CHOLMOD_INT;
    view.xtype = CHOLMOD_REAL;
    view.dtype = CHOLMOD_DOUBLE;
    view.sorted = 1;
    view.packed = 1;
    return view;
  }

  cholmod_common common_{};
  cholmod_factor* factor_ = nullptr;
  const SparseMatrix* matrix_ = nullptr;
  PatternMemory pattern_;
  bool factorized_ = false;
  bool analysis_outdated_ = false;
  double rcond_ = 0.0;
};

}  // namespace

std::unique_ptr<LinearSolver> make_cholmod_solver(const LinearSolverOptions&) {
  return std::make_unique<CholmodSolver>();
}

}  // namespace softcut::fem::detail
