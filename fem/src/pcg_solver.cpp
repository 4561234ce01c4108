// The "pcg-jacobi" and "pcg-ic" linear solvers: preconditioned conjugate gradients
// (Saad, Iterative Methods for Sparse Linear Systems, 2nd ed., Algorithm 9.1) with warm start.

#include <Eigen/IterativeLinearSolvers>

#include <cmath>
#include <sstream>

#include "linear_solver_backends.h"

namespace softcut::fem::detail {
namespace {

// z = P^-1 r for a symmetric positive definite approximation P of A.
class Preconditioner {
 public:
  virtual ~Preconditioner() = default;
  virtual void compute(const SparseMatrix& matrix) = 0;
  virtual void apply(const Eigen::VectorXd& residual, Eigen::VectorXd& result) const = 0;
  // How many times compute() actually built the preconditioner (-1: every call does).
  virtual int builds() const { return -1; }
  // The system changed (a cut): anything kept across compute() calls is out of date.
  virtual void invalidate() {}
};

class JacobiPreconditioner final : public Preconditioner {
 public:
  void compute(const SparseMatrix& matrix) override {
    inverse_diagonal_ = matrix.diagonal();
    for (Eigen::Index i = 0; i < inverse_diagonal_.size(); ++i) {
      if (!(inverse_diagonal_(i) > 0.0)) {
        std::ostringstream message;
        message << "pcg-jacobi: matrix is not positive definite (diagonal " << i << " = "
                << inverse_diagonal_(i) << ")";
        throw LinearSolverError(message.str());
      }
      inverse_diagonal_(i) = 1.0 / inverse_diagonal_(i);
    }
  }
  void apply(const Eigen::VectorXd& residual, Eigen::VectorXd& result) const override {
    result = inverse_diagonal_.cwiseProduct(residual);
  }

 private:
  Eigen::VectorXd inverse_diagonal_;
};

// Eigen's IncompleteCholesky: the pattern of the lower triangle (plus Eigen's fill rule), AMD
// ordering, and a diagonal shift that Eigen raises until the factorisation succeeds.
class IncompleteCholeskyPreconditioner final : public Preconditioner {
 public:
  void compute(const SparseMatrix& matrix) override {
    factor_.compute(as_column_major(matrix));
    if (factor_.info() != Eigen::Success)
      throw LinearSolverError("pcg-ic: incomplete Cholesky factorisation failed");
  }
  void apply(const Eigen::VectorXd& residual, Eigen::VectorXd& result) const override {
    result = factor_.solve(residual);
  }

 private:
  Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::AMDOrdering<int>> factor_;
};

// The factor of a constant matrix: the first matrix seen (e.g. M + h^2 K0 at rest) is factorised
// by CHOLMOD and kept while the pattern is unchanged, so later solves with the corotated matrix
// cost one factor solve per iteration and no refactorisation. A new pattern (a cut) refactorises.
class ConstantFactorPreconditioner final : public Preconditioner {
 public:
  void compute(const SparseMatrix& matrix) override {
    // changed() also records the pattern, so it is evaluated first.
    if (!pattern_.changed(matrix) && !outdated_) return;
    outdated_ = false;
    try {
      factor_->setup(matrix);
    } catch (const LinearSolverError& error) {
      throw LinearSolverError(std::string("pcg-factor: ") + error.what());
    }
    ++builds_;
  }
  void apply(const Eigen::VectorXd& residual, Eigen::VectorXd& result) const override {
    factor_->solve(residual, result);
  }
  int builds() const override { return builds_; }
  // The constant matrix itself changed (added, removed or re-shaped tets): the next compute()
  // factorises the matrix it is given. The CHOLMOD solver inside re-analyses only if the pattern
  // differs.
  void invalidate() override { outdated_ = true; }

 private:
  bool outdated_ = false;
  std::unique_ptr<LinearSolver> factor_ = make_cholmod_solver(LinearSolverOptions{});
  PatternMemory pattern_;
  int builds_ = 0;
};

class PcgSolver final : public LinearSolver {
 public:
  PcgSolver(std::string name, std::unique_ptr<Preconditioner> preconditioner,
            const LinearSolverOptions& options)
      : name_(std::move(name)), preconditioner_(std::move(preconditioner)), options_(options) {}

  std::string_view name() const override { return name_; }

  void setup(const SparseMatrix& matrix) override {
    if (matrix.rows() != matrix.cols()) throw std::invalid_argument(name_ + ": matrix is not square");
    matrix_ = &matrix;
    if (pattern_.changed(matrix)) ++counters_.symbolic_analyses;
    preconditioner_->compute(matrix);
    const int builds = preconditioner_->builds();
    counters_.numeric_factorizations = builds >= 0 ? builds : counters_.numeric_factorizations + 1;
  }

  void notify_topology_change(bool pattern_changed) override {
    LinearSolver::notify_topology_change(pattern_changed);
    preconditioner_->invalidate();
    matrix_ = nullptr;
  }

  LinearSolveReport solve(const Eigen::VectorXd& rhs, Eigen::VectorXd& solution) override {
    if (matrix_ == nullptr) throw LinearSolverError(name_ + ": solve() before setup()");
    if (!rhs.allFinite()) throw LinearSolverError(name_ + ": the right-hand side is not finite");
    const SparseMatrix& a = *matrix_;
    if (solution.size() != rhs.size() || !solution.allFinite()) solution.setZero(rhs.size());
    ++counters_.solves;

    const double rhs_norm = rhs.norm();
    if (rhs_norm == 0.0) {
      solution.setZero();
      return {.converged = true, .iterations = 0, .relative_residual = 0.0};
    }
    const double target = options_.relative_tolerance * rhs_norm;
    const int max_iterations =
        options_.max_iterations > 0 ? options_.max_iterations : static_cast<int>(rhs.size());

    Eigen::VectorXd residual = rhs - a * solution;
    Eigen::VectorXd preconditioned, direction, a_direction;
    preconditioner_->apply(residual, preconditioned);
    direction = preconditioned;
    double rz = residual.dot(preconditioned);
    double residual_norm = residual.norm();
    int iteration = 0;
    while (residual_norm > target && iteration < max_iterations) {
      a_direction.noalias() = a * direction;
      const double curvature = direction.dot(a_direction);
      if (!(curvature > 0.0)) {
        std::ostringstream message;
        message << name_ << ": matrix is not positive definite (p^T A p = " << curvature
                << " at iteration " << iteration << ")";
        throw LinearSolverError(message.str());
      }
      const double step = rz / curvature;
      solution.noalias() += step * direction;
      residual.noalias() -= step * a_direction;
      residual_norm = residual.norm();
      preconditioner_->apply(residual, preconditioned);
      const double rz_next = residual.dot(preconditioned);
      if (!std::isfinite(rz_next) || !std::isfinite(residual_norm))
        throw LinearSolverError(name_ + ": breakdown (non-finite residual at iteration " +
                                std::to_string(iteration) + ")");
      direction = preconditioned + (rz_next / rz) * direction;
      rz = rz_next;
      ++iteration;
    }
    // The recurrence residual drifts from the true one; report the true one.
    const double true_residual = checked_relative_residual(name_.c_str(), a, rhs, solution);
    return {.converged = residual_norm <= target,
            .iterations = iteration,
            .relative_residual = true_residual};
  }

 private:
  std::string name_;
  std::unique_ptr<Preconditioner> preconditioner_;
  LinearSolverOptions options_;
  const SparseMatrix* matrix_ = nullptr;
  PatternMemory pattern_;
};

}  // namespace

std::unique_ptr<LinearSolver> make_pcg_jacobi_solver(const LinearSolverOptions& options) {
  return std::make_unique<PcgSolver>("pcg-jacobi", std::make_unique<JacobiPreconditioner>(), options);
}

std::unique_ptr<LinearSolver> make_pcg_constant_factor_solver(const LinearSolverOptions& options) {
  return std::make_unique<PcgSolver>("pcg-factor", std::make_unique<ConstantFactorPreconditioner>(),
                                     options);
}

std::unique_ptr<LinearSolver> make_pcg_incomplete_cholesky_solver(const LinearSolverOptions& options) {
  return std::make_unique<PcgSolver>("pcg-ic", std::make_unique<IncompleteCholeskyPreconditioner>(),
                                     options);
}

}  // namespace softcut::fem::detail
