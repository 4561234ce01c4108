// The "pcg-jacobi" and "pcg-ic" linear solvers: preconditioned conjugate gradients
// (Saad, Iterative Methods for Sparse Linear Systems, 2nd ed., Algorithm 9.1) with warm start.

#include <Eigen/IterativeLinearSolvers>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "cholmod_factor_update.h"
#include "linear_solver_backends.h"

namespace softcut::fem::detail {
namespace {

// z = P^-1 r for a symmetric positive definite approximation P of A.
class Preconditioner {
 public:
  virtual ~Preconditioner() = default;
  // Prepares P for `matrix` and records the work in `counters` (numeric_factorizations counts
  // the builds; a preconditioner kept across setups adds its modifications).
  virtual void compute(const SparseMatrix& matrix, LinearSolverCounters& counters) = 0;
  virtual void apply(const Eigen::VectorXd& residual, Eigen::VectorXd& result) = 0;
  // The system changed (a cut): anything kept across compute() calls is out of date in the
  // rows the change names.
  virtual void invalidate(const LinearSystemChange& change) { (void)change; }
};

class JacobiPreconditioner final : public Preconditioner {
 public:
  void compute(const SparseMatrix& matrix, LinearSolverCounters& counters) override {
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
    ++counters.numeric_factorizations;
  }
  void apply(const Eigen::VectorXd& residual, Eigen::VectorXd& result) override {
    result = inverse_diagonal_.cwiseProduct(residual);
  }

 private:
  Eigen::VectorXd inverse_diagonal_;
};

// Eigen's IncompleteCholesky: the pattern of the lower triangle (plus Eigen's fill rule), AMD
// ordering, and a diagonal shift that Eigen raises until the factorisation succeeds.
class IncompleteCholeskyPreconditioner final : public Preconditioner {
 public:
  void compute(const SparseMatrix& matrix, LinearSolverCounters& counters) override {
    factor_.compute(as_column_major(matrix));
    if (factor_.info() != Eigen::Success)
      throw LinearSolverError("pcg-ic: incomplete Cholesky factorisation failed");
    ++counters.numeric_factorizations;
  }
  void apply(const Eigen::VectorXd& residual, Eigen::VectorXd& result) override {
    result = factor_.solve(residual);
  }

 private:
  Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::AMDOrdering<int>> factor_;
};

// The factor of a constant matrix C: the first matrix seen (e.g. M + h^2 K0 at rest) is
// factorised by CHOLMOD and kept, so later solves with the corotated matrix cost one factor
// solve per iteration and no refactorisation. After a topology change C takes the changed rows
// and columns from the next matrix and keeps its other entries (those of the rows no tet change
// reached, equal in the rebuilt C), and the factor is modified in place in those rows
// (cholmod_factor_update.h) unless the change is too large or the capacity is exhausted; then,
// or if the change names no rows, C is factorised from scratch.
class ConstantFactorPreconditioner final : public Preconditioner {
 public:
  explicit ConstantFactorPreconditioner(const LinearSolverOptions& options) : options_(options) {}

  void compute(const SparseMatrix& matrix, LinearSolverCounters& counters) override {
    // changed() also records the pattern, so it is evaluated first.
    const bool pattern_changed = pattern_.changed(matrix);
    if (pending_change_) {
      pending_change_ = false;
      update_after_change(matrix, counters);
    } else if (pattern_changed || !factor_.valid()) {
      // The first matrix, or another system without notice (another mesh).
      constant_ = matrix;
      factorize(/*same_pattern=*/false, counters);
    }
  }
  void apply(const Eigen::VectorXd& residual, Eigen::VectorXd& result) override {
    factor_.solve(residual, result);
  }
  void invalidate(const LinearSystemChange& change) override {
    if (!pending_change_) {
      change_ = change;
    } else {
      change_.merge(change);
    }
    pending_change_ = true;
  }

 private:
  void update_after_change(const SparseMatrix& matrix, LinearSolverCounters& counters) {
    if (change_.all_rows_changed || !factor_.valid() || !take_changed_rows(matrix)) {
      constant_ = matrix;
      ++counters.full_refactorizations;
      factorize(/*same_pattern=*/false, counters);
      return;
    }
    if (options_.modify_factor_in_place) {
      try {
        if (factor_.modify(constant_, change_.changed_rows) == FactorModification::modified) {
          ++counters.factor_modifications;
          counters.rows_modified += static_cast<int>(change_.changed_rows.size());
          return;
        }
      } catch (const LinearSolverError&) {
        // The kept entries and the new rows make an indefinite C (the new rows are corotated,
        // the kept ones are not): handled below.
      }
    }
    ++counters.full_refactorizations;
    try {
      factorize(/*same_pattern=*/false, counters);
    } catch (const LinearSolverError&) {
      // The merged C is indefinite (a large rotation in the changed rows against rest entries
      // elsewhere, e.g. beam-cut's drooping end): take the whole current matrix instead, which
      // is positive definite whenever the system is (the behaviour before in-place updates).
      constant_ = matrix;
      factorize(/*same_pattern=*/false, counters);
    }
  }

  // C <- C with rows and columns change_.changed_rows taken from `matrix`. False if `matrix`
  // differs from C in the pattern of an unchanged row (the change did not say everything).
  bool take_changed_rows(const SparseMatrix& matrix) {
    const int old_rows = static_cast<int>(constant_.rows());
    const int new_rows = static_cast<int>(matrix.rows());
    if (new_rows < old_rows) return false;
    std::vector<char> changed(static_cast<std::size_t>(new_rows), 0);
    for (int row : change_.changed_rows)
      if (row >= 0 && row < new_rows) changed[static_cast<std::size_t>(row)] = 1;
    SparseMatrix merged = matrix;
    for (int row = 0; row < new_rows; ++row) {
      if (changed[static_cast<std::size_t>(row)]) continue;
      if (row >= old_rows) return false;
      const int begin = matrix.outerIndexPtr()[row], end = matrix.outerIndexPtr()[row + 1];
      const int kept_begin = constant_.outerIndexPtr()[row];
      if (constant_.outerIndexPtr()[row + 1] - kept_begin != end - begin) return false;
      for (int k = 0; k < end - begin; ++k) {
        const int column = matrix.innerIndexPtr()[begin + k];
        if (constant_.innerIndexPtr()[kept_begin + k] != column) return false;
        if (!changed[static_cast<std::size_t>(column)])
          merged.valuePtr()[begin + k] = constant_.valuePtr()[kept_begin + k];
      }
    }
    constant_ = std::move(merged);
    return true;
  }

  void factorize(bool same_pattern, LinearSolverCounters& counters) {
    ++counters.numeric_factorizations;
    factor_.factorize(constant_, ModifiableCholmodFactor::default_spare_rows(static_cast<int>(constant_.rows())),
                      same_pattern);
  }

  LinearSolverOptions options_;
  ModifiableCholmodFactor factor_{"pcg-factor", FactorModificationLimits{.max_cost_ratio = options_.max_modification_cost_ratio}};
  SparseMatrix constant_;  // C, the matrix the factor is of
  PatternMemory pattern_;
  bool pending_change_ = false;
  LinearSystemChange change_;  // the changes since the last compute(), if pending_change_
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
    preconditioner_->compute(matrix, counters_);
  }

  void notify_topology_change(bool pattern_changed) override {
    notify_topology_change(LinearSystemChange::everything(pattern_changed));
  }
  void notify_topology_change(const LinearSystemChange& change) override {
    LinearSolver::notify_topology_change(change.pattern_changed);
    preconditioner_->invalidate(change);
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
    // A warm start farther from the solution than zero is dropped: it only costs iterations, and
    // when b is tiny against A x0 (a body at rest, where b is roundoff) the target tol |b| lies
    // below the rounding of A x0 and could never be reached from it.
    if (residual.norm() > rhs_norm) {
      solution.setZero();
      residual = rhs;
    }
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
  return std::make_unique<PcgSolver>("pcg-factor", std::make_unique<ConstantFactorPreconditioner>(options),
                                     options);
}

std::unique_ptr<LinearSolver> make_pcg_incomplete_cholesky_solver(const LinearSolverOptions& options) {
  return std::make_unique<PcgSolver>("pcg-ic", std::make_unique<IncompleteCholeskyPreconditioner>(),
                                     options);
}

}  // namespace softcut::fem::detail
