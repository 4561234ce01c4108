// The "cholmod" linear solver: CHOLMOD supernodal LL^T with symbolic-analysis reuse, no
// refactorisation of an unchanged matrix, and in-place modification of the factor after a
// topology change that leaves the other rows unchanged (cholmod_factor_update.h).

#include <algorithm>

#include "cholmod_factor_update.h"
#include "linear_solver_backends.h"

namespace softcut::fem::detail {
namespace {

// Entries of rows a change did not list may differ by the rounding of a re-ordered assembly
// (the thread partition is redone after a cut): up to this times the largest diagonal entry.
constexpr double kUnchangedEntryTolerance = 1e-14;

class CholmodSolver final : public LinearSolver {
 public:
  explicit CholmodSolver(const LinearSolverOptions& options) : options_(options) {}

  std::string_view name() const override { return "cholmod"; }

  // CHOLMOD reads the CSC upper triangle (stype +1) of either storage, i.e. the CSR lower one
  // (cholmod_factor_update.cpp says why upper): a full matrix and its lower triangle give the
  // same factor, and the lower one is copied into CHOLMOD's matrix at half the cost.
  bool accepts(SymmetricStorage) const override { return true; }
  void setup(const SparseMatrix& matrix) override { prepare(matrix, SymmetricStorage::full); }
  void setup_lower_triangle(const SparseMatrix& lower) override { prepare(lower, SymmetricStorage::lower_triangle); }

  LinearSolveReport solve(const Eigen::VectorXd& rhs, Eigen::VectorXd& solution) override {
    if (!factor_.valid() || matrix_ == nullptr)
      throw LinearSolverError("cholmod: solve() without a successful setup()");
    if (rhs.size() != matrix_->rows()) throw std::invalid_argument("cholmod: rhs has the wrong size");
    if (!rhs.allFinite()) throw LinearSolverError("cholmod: the right-hand side is not finite");
    factor_.solve(rhs, solution);
    ++counters_.solves;
    const double residual = checked_relative_residual("cholmod", *matrix_, storage_, rhs, solution);
    return {.converged = true, .iterations = 1, .relative_residual = residual};
  }

  void notify_topology_change(bool pattern_changed) override {
    notify_topology_change(LinearSystemChange::everything(pattern_changed));
  }

  void notify_topology_change(const LinearSystemChange& change) override {
    LinearSolver::notify_topology_change(change.pattern_changed);
    analysis_outdated_ = analysis_outdated_ || change.pattern_changed;
    // Several changes before a setup add up; one that says nothing of its rows spoils the list.
    if (!pending_change_) {
      change_ = change;
    } else {
      change_.merge(change);
    }
    pending_change_ = true;
    matrix_ = nullptr;
  }

  std::optional<double> reciprocal_condition_estimate() const override {
    if (!factor_.valid() || matrix_ == nullptr) return std::nullopt;
    return factor_.reciprocal_condition();
  }

 private:
  void prepare(const SparseMatrix& matrix, SymmetricStorage storage) {
    if (!matrix.isCompressed() || matrix.rows() != matrix.cols())
      throw std::invalid_argument("cholmod: need a square compressed matrix");
    matrix_ = &matrix;
    storage_ = storage;
    // changed() also records the new pattern, so it is evaluated first.
    const bool same_pattern = !pattern_.changed(matrix) && !analysis_outdated_;
    if (pending_change_) {
      pending_change_ = false;
      if (modify_factor_for(matrix)) return;
      ++counters_.full_refactorizations;
    } else if (same_pattern && factor_.valid() && same_values(matrix)) {
      ++counters_.unchanged_matrix_reuses;
      return;
    }
    factorize(matrix, same_pattern);
  }


  // After a topology change: if `matrix` equals the factorised one outside the changed rows, the
  // factor is modified in place; false if a full factorisation is needed instead.
  bool modify_factor_for(const SparseMatrix& matrix) {
    if (!options_.modify_factor_in_place || change_.all_rows_changed || !factor_.valid()) return false;
    const double tolerance = kUnchangedEntryTolerance * factorised_.diagonal().cwiseAbs().maxCoeff();
    if (!equal_outside_rows(factorised_, matrix, change_.changed_rows, tolerance)) return false;
    const FactorModification done = factor_.modify(matrix, storage_, change_.changed_rows);
    if (done != FactorModification::modified) return false;
    ++counters_.factor_modifications;
    counters_.rows_modified += static_cast<int>(change_.changed_rows.size());
    factorised_ = matrix;
    analysis_outdated_ = false;  // the next full factorisation re-analyses (the factor was modified)
    return true;
  }

  void factorize(const SparseMatrix& matrix, bool same_pattern) {
    analysis_outdated_ = false;
    const int analyses_before = factor_.symbolic_analyses();
    const int natural_orderings_before = factor_.natural_orderings();
    ++counters_.numeric_factorizations;
    // The analysis is counted whether or not the numeric factorisation then fails.
    const auto count_analysis = [&] {
      counters_.symbolic_analyses += factor_.symbolic_analyses() - analyses_before;
      counters_.natural_orderings += factor_.natural_orderings() - natural_orderings_before;
    };
    try {
      factor_.factorize(matrix, ModifiableCholmodFactor::default_spare_rows(static_cast<int>(matrix.rows())),
                        same_pattern);
    } catch (const LinearSolverError&) {
      count_analysis();
      throw;
    }
    count_analysis();
    factorised_ = matrix;
  }

  bool same_values(const SparseMatrix& matrix) const {
    return factorised_.nonZeros() == matrix.nonZeros() &&
           std::equal(matrix.valuePtr(), matrix.valuePtr() + matrix.nonZeros(), factorised_.valuePtr());
  }

  LinearSolverOptions options_;
  ModifiableCholmodFactor factor_{"cholmod", FactorModificationLimits{.max_cost_ratio = options_.max_modification_cost_ratio}};
  SparseMatrix factorised_;  // the matrix the factor is of (compared with the next ones)
  const SparseMatrix* matrix_ = nullptr;
  SymmetricStorage storage_ = SymmetricStorage::full;  // of matrix_ and factorised_
  PatternMemory pattern_;
  bool analysis_outdated_ = false;
  bool pending_change_ = false;
  LinearSystemChange change_;  // the changes since the last setup, if pending_change_
};

}  // namespace

std::unique_ptr<LinearSolver> make_cholmod_solver(const LinearSolverOptions& options) {
  return std::make_unique<CholmodSolver>(options);
}

}  // namespace softcut::fem::detail
