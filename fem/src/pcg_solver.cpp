// The "pcg-jacobi", "pcg-ic" and "pcg-factor" linear solvers: preconditioned conjugate gradients
// (Saad, Iterative Methods for Sparse Linear Systems, 2nd ed., Algorithm 9.1) with warm start.
//
// Where the time goes (one backward Euler step of a 20k-dof beam, benchmarks/
// step_breakdown_benchmark.cpp): the products A p, about 80% of a Jacobi PCG solve. They read
// the lower triangle of the symmetric matrix only (SymmetricProduct), on one thread or, for large
// systems, on row chunks run by a team of threads (PcgSolver). The matrix may be stored in full
// or as its lower triangle (SymmetricStorage); all three preconditioners take both.

#include <Eigen/IterativeLinearSolvers>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>
#include <vector>

#include "cholmod_factor_update.h"
#include "linear_solver_backends.h"
#include "worker_team.h"

namespace softcut::fem::detail {
namespace {

// y = A x for a symmetric A stored in full or as its lower triangle (CSR, sorted columns), from
// its lower triangle only:
// row i adds a_ij x_j to y_i and a_ij x_i to y_j for every j < i, and a_ii x_i to y_i. Half the
// matrix is read, each entry read serving two multiply-adds. On the 20k-dof beam of the step
// benchmark (778k entries) a product alone takes 0.40 ms against 0.52 ms for Eigen's product of
// the full matrix (best of 300), but inside PCG, where the matrix stays in cache between
// products, the solve gains only 5-10% (pcg-jacobi 7.1 against 7.4 ms of thread CPU time for 12
// iterations; 3 x 3 node blocks were no faster). The sums are those of A x in another order,
// and a_ji is taken as a_ij: the result equals A x to rounding for a matrix symmetric to
// rounding (assembled ones are; the solvers' interface requires symmetry, and CHOLMOD reads one
// triangle alone as well). A matrix that is not compressed or lacks a diagonal entry in some
// row is multiplied by Eigen's product (of the full matrix, or of the lower triangle's
// selfadjoint view). apply_rows() reads whole rows: full storage only.
class SymmetricProduct {
 public:
  // Finds the diagonal of every row (again only when the pattern changed).
  void set_matrix(const SparseMatrix& matrix, SymmetricStorage storage, bool pattern_changed) {
    matrix_ = &matrix;
    storage_ = storage;
    if (!pattern_changed && analysed_rows_ == matrix.rows()) return;
    analysed_rows_ = matrix.rows();
    has_every_diagonal_ = find_diagonals(matrix);
  }

  // True if apply_rows() and the chunked product can be used (a compressed matrix with every
  // diagonal entry).
  bool splits_rows() const { return matrix_ != nullptr && matrix_->isCompressed() && has_every_diagonal_; }

  // The chunked product, y = A x from the lower triangle on row chunks run concurrently. Chunk c
  // (rows [b_c, e_c)) adds a_ij x_j to y_i for its rows i and a_ij x_i to y_j for j < i: into y
  // itself when b_c <= j, the rows it owns, else into its own spill buffer, which covers
  // [lowest column of its rows, b_c). finish_chunk() later adds, for the rows of one chunk, the
  // spills of the chunks after it, in chunk order: the sums do not depend on who ran what.
  // Each product reads half the matrix, as the serial one does, at the price of a spill of
  // about the matrix bandwidth per chunk.
  void set_chunks(const std::vector<std::pair<int, int>>& chunk_rows) {
    const int* row_start = matrix_->outerIndexPtr();
    const int* columns = matrix_->innerIndexPtr();
    chunk_rows_ = chunk_rows;
    spill_begin_.resize(chunk_rows.size());
    spill_offset_.resize(chunk_rows.size() + 1);
    spill_offset_[0] = 0;
    for (std::size_t c = 0; c < chunk_rows.size(); ++c) {
      const auto [begin, end] = chunk_rows[c];
      int lowest = begin;
      for (int row = begin; row < end; ++row)
        if (row_start[row + 1] > row_start[row]) lowest = std::min(lowest, columns[row_start[row]]);
      spill_begin_[c] = lowest;
      spill_offset_[c + 1] = spill_offset_[c] + (begin - lowest);
    }
    spill_.resize(static_cast<std::size_t>(spill_offset_.back()));
  }

  // The chunk's part of y = A x (y's rows of the chunk are overwritten, not accumulated);
  // returns its part of x^T A x, sum over its rows i of x_i (a_ii x_i + 2 sum_{j<i} a_ij x_j).
  double apply_chunk(const Eigen::VectorXd& x, Eigen::VectorXd& y, int chunk) {
    const auto [begin, end] = chunk_rows_[static_cast<std::size_t>(chunk)];
    const int* row_start = matrix_->outerIndexPtr();
    const int* columns = matrix_->innerIndexPtr();
    const double* values = matrix_->valuePtr();
    const double* in = x.data();
    double* out = y.data();
    const int spill_begin = spill_begin_[static_cast<std::size_t>(chunk)];
    double* spill = spill_.data() + spill_offset_[static_cast<std::size_t>(chunk)] - spill_begin;
    std::fill(out + begin, out + end, 0.0);
    std::fill(spill + spill_begin, spill + begin, 0.0);
    double curvature = 0.0;
    for (int row = begin; row < end; ++row) {
      const int diagonal = diagonal_position_[static_cast<std::size_t>(row)];
      const double x_row = in[row];
      double off_diagonal = 0.0;
      int e = row_start[row];
      for (; e < diagonal && columns[e] < begin; ++e) {  // columns sorted: the spilled ones first
        off_diagonal += values[e] * in[columns[e]];
        spill[columns[e]] += values[e] * x_row;
      }
      for (; e < diagonal; ++e) {
        off_diagonal += values[e] * in[columns[e]];
        out[columns[e]] += values[e] * x_row;
      }
      const double diagonal_term = values[diagonal] * x_row;
      out[row] += diagonal_term + off_diagonal;
      curvature += x_row * (diagonal_term + 2.0 * off_diagonal);
    }
    return curvature;
  }

  // Adds to the chunk's rows of y the spills of the later chunks (after every apply_chunk).
  void finish_chunk(Eigen::VectorXd& y, int chunk) const {
    const auto [begin, end] = chunk_rows_[static_cast<std::size_t>(chunk)];
    double* out = y.data();
    for (std::size_t c = static_cast<std::size_t>(chunk) + 1; c < chunk_rows_.size(); ++c) {
      const int spill_begin = spill_begin_[c];
      const int spill_end = chunk_rows_[c].first;
      const double* spill = spill_.data() + spill_offset_[c] - spill_begin;
      for (int row = std::max(begin, spill_begin); row < std::min(end, spill_end); ++row) out[row] += spill[row];
    }
  }

  // y_i = (A x)_i for the rows begin <= i < end, from the full rows (each row's sum in storage
  // order, whatever the split: rows computed apart are the rows computed together).
  void apply_rows(const Eigen::VectorXd& x, Eigen::VectorXd& y, int begin, int end) const {
    const int* row_start = matrix_->outerIndexPtr();
    const int* columns = matrix_->innerIndexPtr();
    const double* values = matrix_->valuePtr();
    const double* in = x.data();
    double* out = y.data();
    for (int row = begin; row < end; ++row) {
      double sum = 0.0;
      for (int e = row_start[row]; e < row_start[row + 1]; ++e) sum += values[e] * in[columns[e]];
      out[row] = sum;
    }
  }

  void apply(const Eigen::VectorXd& x, Eigen::VectorXd& y) const {
    const SparseMatrix& a = *matrix_;
    if (!has_every_diagonal_) {
      if (storage_ == SymmetricStorage::full)
        y.noalias() = a * x;
      else
        y.noalias() = a.selfadjointView<Eigen::Lower>() * x;
      return;
    }
    const int rows = static_cast<int>(a.rows());
    const int* row_start = a.outerIndexPtr();
    const int* columns = a.innerIndexPtr();
    const double* values = a.valuePtr();
    const double* in = x.data();
    y.setZero(rows);
    double* out = y.data();
    for (int row = 0; row < rows; ++row) {
      const int diagonal = diagonal_position_[static_cast<std::size_t>(row)];
      const double x_row = in[row];
      double sum = values[diagonal] * x_row;
      for (int e = row_start[row]; e < diagonal; ++e) {
        const int column = columns[e];
        sum += values[e] * in[column];
        out[column] += values[e] * x_row;
      }
      out[row] += sum;
    }
  }

 private:
  bool find_diagonals(const SparseMatrix& matrix) {
    const int rows = static_cast<int>(matrix.rows());
    if (!matrix.isCompressed() || matrix.cols() != rows) return false;
    diagonal_position_.assign(static_cast<std::size_t>(rows), 0);
    const int* row_start = matrix.outerIndexPtr();
    const int* columns = matrix.innerIndexPtr();
    for (int row = 0; row < rows; ++row) {
      const int* end = columns + row_start[row + 1];
      const int* found = std::lower_bound(columns + row_start[row], end, row);
      if (found == end || *found != row) return false;
      diagonal_position_[static_cast<std::size_t>(row)] = static_cast<int>(found - columns);
    }
    return true;
  }

  const SparseMatrix* matrix_ = nullptr;
  SymmetricStorage storage_ = SymmetricStorage::full;
  std::vector<std::pair<int, int>> chunk_rows_;  // of the chunked product: rows [begin, end)
  std::vector<int> spill_begin_;                 // per chunk: the first row its spill covers
  std::vector<int> spill_offset_;                // per chunk: where its spill starts in spill_
  std::vector<double> spill_;
  Eigen::Index analysed_rows_ = -1;
  std::vector<int> diagonal_position_;  // per row: the index of its diagonal entry
  bool has_every_diagonal_ = false;
};

// z = P^-1 r for a symmetric positive definite approximation P of A.
class Preconditioner {
 public:
  virtual ~Preconditioner() = default;
  // Prepares P for `matrix`, stored as `storage` (lower_triangle only if accepts_lower_triangle()),
  // whose pattern differs from the last one's if `pattern_changed`, and records the work in
  // `counters` (numeric_factorizations counts the builds; a preconditioner kept across setups adds
  // its modifications or its reuses).
  virtual void compute(const SparseMatrix& matrix, SymmetricStorage storage, bool pattern_changed,
                       LinearSolverCounters& counters) = 0;
  virtual void apply(const Eigen::VectorXd& residual, Eigen::VectorXd& result) = 0;
  // D^-1 if P is the diagonal D (PCG then applies it inside its own passes), else null.
  virtual const Eigen::VectorXd* inverse_diagonal() const { return nullptr; }
  // Whether compute() may be given the lower triangle alone (SymmetricStorage::lower_triangle).
  virtual bool accepts_lower_triangle() const = 0;
  // The system changed (a cut): anything kept across compute() calls is out of date in the
  // rows the change names.
  virtual void invalidate(const LinearSystemChange& change) { (void)change; }
  // The PCG iterations a solve with this preconditioner took (a kept one may decide to rebuild).
  virtual void record_solve(int iterations) { (void)iterations; }
};

class JacobiPreconditioner final : public Preconditioner {
 public:
  void compute(const SparseMatrix& matrix, SymmetricStorage, bool pattern_changed,
               LinearSolverCounters& counters) override {
    // Where each row's diagonal entry is (-1: not stored) is found once per pattern.
    const int rows = static_cast<int>(matrix.rows());
    if (pattern_changed || diagonal_position_.size() != static_cast<std::size_t>(rows)) {
      diagonal_position_.assign(static_cast<std::size_t>(rows), -1);
      const int* row_start = matrix.outerIndexPtr();
      const int* stored = matrix.innerNonZeroPtr();  // null when compressed
      for (int row = 0; row < rows; ++row) {
        const int end = stored != nullptr ? row_start[row] + stored[row] : row_start[row + 1];
        for (int e = row_start[row]; e < end; ++e)
          if (matrix.innerIndexPtr()[e] == row) diagonal_position_[static_cast<std::size_t>(row)] = e;
      }
    }
    inverse_diagonal_.resize(rows);
    for (int i = 0; i < rows; ++i) {
      const int position = diagonal_position_[static_cast<std::size_t>(i)];
      const double diagonal = position >= 0 ? matrix.valuePtr()[position] : 0.0;
      if (!(diagonal > 0.0)) {
        std::ostringstream message;
        message << "pcg-jacobi: matrix is not positive definite (diagonal " << i << " = " << diagonal << ")";
        throw LinearSolverError(message.str());
      }
      inverse_diagonal_(i) = 1.0 / diagonal;
    }
    ++counters.numeric_factorizations;
  }
  void apply(const Eigen::VectorXd& residual, Eigen::VectorXd& result) override {
    result = inverse_diagonal_.cwiseProduct(residual);
  }
  const Eigen::VectorXd* inverse_diagonal() const override { return &inverse_diagonal_; }
  bool accepts_lower_triangle() const override { return true; }  // reads the diagonal only

 private:
  std::vector<int> diagonal_position_;
  Eigen::VectorXd inverse_diagonal_;
};

// Eigen's IncompleteCholesky: the pattern of the (CSR) lower triangle (plus Eigen's fill rule), AMD
// ordering (computed once per pattern), and a diagonal shift that Eigen raises until the
// factorisation succeeds. Building it costs far more than the PCG iterations it saves in one
// solve (about 80 ms of CPU time against 2 ms per iteration on the 20k-dof beam of the step
// benchmark, whose solves take 3 iterations with a fresh factor, 4-5 with a kept one), so the
// factor is kept across setups of the same pattern, as the preconditioner of the later
// matrices (a backward Euler step changes A little): it is still SPD, so PCG converges to the
// same tolerance, in more iterations as A drifts. It is rebuilt at the next setup once a solve
// needed more than LinearSolverOptions::preconditioner_refresh_growth times the iterations of
// the first solve after its build, plus one (and after a topology change, or a new pattern).
class IncompleteCholeskyPreconditioner final : public Preconditioner {
 public:
  explicit IncompleteCholeskyPreconditioner(double refresh_growth) : refresh_growth_(refresh_growth) {}

  void compute(const SparseMatrix& matrix, SymmetricStorage, bool pattern_changed,
               LinearSolverCounters& counters) override {
    const bool reuse = built_ && !pattern_changed && !stale_ && refresh_growth_ > 0.0;
    if (reuse) {
      ++counters.preconditioner_reuses;
      return;
    }
    built_ = false;
    const auto view = as_column_major(matrix);
    if (pattern_changed || !analysed_) {
      factor_.analyzePattern(view);
      analysed_ = true;
    }
    factor_.factorize(view);
    if (factor_.info() != Eigen::Success)
      throw LinearSolverError("pcg-ic: incomplete Cholesky factorisation failed");
    ++counters.numeric_factorizations;
    built_ = true;
    stale_ = false;
    reference_iterations_ = 0;
  }
  void apply(const Eigen::VectorXd& residual, Eigen::VectorXd& result) override {
    result = factor_.solve(residual);
  }
  bool accepts_lower_triangle() const override { return true; }
  void invalidate(const LinearSystemChange& change) override {
    stale_ = true;
    if (change.pattern_changed) analysed_ = false;
  }
  void record_solve(int iterations) override {
    if (iterations == 0) return;  // a zero right-hand side says nothing of the preconditioner
    if (reference_iterations_ == 0) {
      reference_iterations_ = iterations;
    } else if (iterations > refresh_growth_ * reference_iterations_ + 1.0) {
      stale_ = true;
    }
  }

 private:
  double refresh_growth_;
  // Eigen::Upper of the column-major view is the CSR lower triangle, which both storages hold.
  Eigen::IncompleteCholesky<double, Eigen::Upper, Eigen::AMDOrdering<int>> factor_;
  bool analysed_ = false;   // the ordering is that of the current pattern
  bool built_ = false;      // factor_ holds a successful factorisation
  bool stale_ = false;      // rebuild at the next compute()
  int reference_iterations_ = 0;  // of the first solve after the build (0: none yet)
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

  void compute(const SparseMatrix& matrix, SymmetricStorage storage, bool pattern_changed,
               LinearSolverCounters& counters) override {
    if (storage != storage_) pattern_changed = true;  // C is kept in the storage of the matrices
    storage_ = storage;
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
  // The factor is CHOLMOD's (which reads the CSR lower triangle of either storage); its in-place
  // modification reads whole rows of C, gathered from a lower-triangle C by one pass (at a cut only).
  bool accepts_lower_triangle() const override { return true; }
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
        const FactorModification done = factor_.modify(constant_, storage_, change_.changed_rows);
        if (done == FactorModification::modified) {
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
    const int natural_orderings_before = factor_.natural_orderings();
    factor_.factorize(constant_, ModifiableCholmodFactor::default_spare_rows(static_cast<int>(constant_.rows())),
                      same_pattern);
    counters.natural_orderings += factor_.natural_orderings() - natural_orderings_before;
  }

  LinearSolverOptions options_;
  ModifiableCholmodFactor factor_{"pcg-factor", FactorModificationLimits{.max_cost_ratio = options_.max_modification_cost_ratio}};
  SparseMatrix constant_;  // C, the matrix the factor is of, stored as storage_
  SymmetricStorage storage_ = SymmetricStorage::full;
  bool pending_change_ = false;
  LinearSystemChange change_;  // the changes since the last compute(), if pending_change_
};

// Algorithm 9.1 of Saad, with every vector operation done in the pass that produces its operand.
// An iteration is three passes over the rows: (1) q = A p with p.q; (2) x += a p, r -= a q and,
// with a diagonal preconditioner, z = D^-1 r, with r.r and r.z (another preconditioner is applied
// after the pass, on the calling thread); (3) p = z + b p. For a system of at least
// LinearSolverOptions::parallel_min_rows rows and more than one thread, the rows are split into
// kParallelChunks chunks of equal entries that a WorkerTeam runs: the iteration's products read
// the lower triangle with per-chunk spills (SymmetricProduct::apply_chunk), the two products of
// the initial and the true residual read full rows. The sums are accumulated per chunk and added
// in chunk order, so the result is the same for every thread count > 1 (bit for bit), and
// differs from the one-thread result (one chunk) by rounding only.
class PcgSolver final : public LinearSolver {
 public:
  PcgSolver(std::string name, std::unique_ptr<Preconditioner> preconditioner,
            const LinearSolverOptions& options)
      : name_(std::move(name)), preconditioner_(std::move(preconditioner)), options_(options) {}

  std::string_view name() const override { return name_; }

  bool accepts(SymmetricStorage storage) const override {
    return storage == SymmetricStorage::full || preconditioner_->accepts_lower_triangle();
  }
  void setup(const SparseMatrix& matrix) override { prepare(matrix, SymmetricStorage::full); }
  void setup_lower_triangle(const SparseMatrix& lower) override {
    if (!accepts(SymmetricStorage::lower_triangle)) LinearSolver::setup_lower_triangle(lower);  // throws
    prepare(lower, SymmetricStorage::lower_triangle);
  }

  void notify_topology_change(bool pattern_changed) override {
    notify_topology_change(LinearSystemChange::everything(pattern_changed));
  }
  void notify_topology_change(const LinearSystemChange& change) override {
    LinearSolver::notify_topology_change(change.pattern_changed);
    preconditioner_->invalidate(change);
    matrix_ = nullptr;
  }

  void set_default_num_threads(int num_threads) override {
    if (num_threads < 1)
      throw std::invalid_argument(name_ + ": set_default_num_threads needs >= 1 (got " + std::to_string(num_threads) + ")");
    default_num_threads_ = num_threads;
  }

  LinearSolveReport solve(const Eigen::VectorXd& rhs, Eigen::VectorXd& solution) override {
    if (matrix_ == nullptr) throw LinearSolverError(name_ + ": solve() before setup()");
    if (rhs.size() != matrix_->rows()) throw std::invalid_argument(name_ + ": rhs has the wrong size");
    if (!rhs.allFinite()) throw LinearSolverError(name_ + ": the right-hand side is not finite");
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
    prepare_team(static_cast<int>(rhs.size()));
    if (team_->size() > 1) ++counters_.parallel_solves;

    // The work vectors are members: a solve allocates nothing once they have the size.
    const int rows = static_cast<int>(rhs.size());
    residual_.resize(rows);
    preconditioned_.resize(rows);
    direction_.resize(rows);
    a_direction_.resize(rows);
    const double* b = rhs.data();
    double* x = solution.data();
    double* r = residual_.data();
    double* z = preconditioned_.data();
    double* p = direction_.data();
    double* q = a_direction_.data();
    const Eigen::VectorXd* inverse_diagonal = preconditioner_->inverse_diagonal();
    const double* d = inverse_diagonal != nullptr ? inverse_diagonal->data() : nullptr;

    // r = b - A x0.
    multiply_then(solution, [&](int chunk, int begin, int end) {
      double rr = 0.0;
      for (int i = begin; i < end; ++i) {
        r[i] = b[i] - q[i];
        rr += r[i] * r[i];
      }
      partials_[static_cast<std::size_t>(chunk)] = {rr, 0.0};
    });
    // A warm start farther from the solution than zero is dropped: it only costs iterations, and
    // when b is tiny against A x0 (a body at rest, where b is roundoff) the target tol |b| lies
    // below the rounding of A x0 and could never be reached from it.
    if (std::sqrt(partial_sum().first) > rhs_norm) {
      solution.setZero();
      residual_ = rhs;
    }
    // z = P^-1 r, p = z.
    double residual_norm = 0.0, rz = 0.0;
    precondition_and_sum(d, [](int) {}, residual_norm, rz, /*update_direction=*/true);

    int iteration = 0;
    while (residual_norm > target && iteration < max_iterations) {
      run_passes([&](int chunk, int begin, int end) {
        double pq = 0.0;
        if (chunk_rows_.size() == 1) {
          product_.apply(direction_, a_direction_);
          for (int i = begin; i < end; ++i) pq += p[i] * q[i];
        } else {
          pq = product_.apply_chunk(direction_, a_direction_, chunk);
        }
        partials_[static_cast<std::size_t>(chunk)] = {pq, 0.0};
      });
      const double curvature = partial_sum().first;
      if (!(curvature > 0.0)) {
        std::ostringstream message;
        message << name_ << ": matrix is not positive definite (p^T A p = " << curvature
                << " at iteration " << iteration << ")";
        throw LinearSolverError(message.str());
      }
      const double step = rz / curvature;
      double rz_next = 0.0;
      precondition_and_sum(
          d,
          [&](int i) {
            x[i] += step * p[i];
            r[i] -= step * q[i];
          },
          residual_norm, rz_next, /*update_direction=*/false, /*finish_product=*/true);
      if (!std::isfinite(rz_next) || !std::isfinite(residual_norm))
        throw LinearSolverError(name_ + ": breakdown (non-finite residual at iteration " +
                                std::to_string(iteration) + ")");
      const double beta = rz_next / rz;
      rz = rz_next;
      ++iteration;
      if (residual_norm <= target || iteration >= max_iterations) break;
      run_passes([&](int, int begin, int end) {
        for (int i = begin; i < end; ++i) p[i] = z[i] + beta * p[i];
      });
    }
    // The recurrence residual drifts from the true one; report the true one.
    const double true_residual = checked_true_residual(rhs, solution);
    preconditioner_->record_solve(iteration);
    return {.converged = residual_norm <= target,
            .iterations = iteration,
            .relative_residual = true_residual};
  }

 private:
  struct alignas(64) PartialSums {  // one cache line per chunk: no false sharing
    double first = 0.0;
    double second = 0.0;
  };

  // Chunks per pass on more than one thread: 8 per member of a two-thread team, so that a member
  // that starts late (descheduled) leaves little to wait for.
  static constexpr int kParallelChunks = 16;

  void prepare(const SparseMatrix& matrix, SymmetricStorage storage) {
    if (matrix.rows() != matrix.cols()) throw std::invalid_argument(name_ + ": matrix is not square");
    matrix_ = &matrix;
    storage_ = storage;
    const bool pattern_changed = pattern_.changed(matrix);
    if (pattern_changed) ++counters_.symbolic_analyses;
    product_.set_matrix(matrix, storage, pattern_changed);
    preconditioner_->compute(matrix, storage, pattern_changed, counters_);
  }

  void prepare_team(int rows) {
    const int wanted = options_.num_threads > 0 ? options_.num_threads : default_num_threads_;
    const int threads = rows >= options_.parallel_min_rows && product_.splits_rows() ? wanted : 1;
    if (!team_ || team_->size() != threads) team_ = std::make_unique<WorkerTeam>(threads);
    const int chunks = threads == 1 ? 1 : std::min(kParallelChunks, rows);
    partials_.assign(static_cast<std::size_t>(chunks), PartialSums{});
    chunk_rows_.resize(static_cast<std::size_t>(chunks));
    for (int chunk = 0; chunk < chunks; ++chunk)
      chunk_rows_[static_cast<std::size_t>(chunk)] =
          chunks == 1 ? std::pair{0, rows} : WorkerTeam::balanced_range(matrix_->outerIndexPtr(), rows, chunk, chunks);
    if (chunks > 1) product_.set_chunks(chunk_rows_);
  }

  // pass(chunk, begin, end) for every chunk, with its rows.
  template <class Pass>
  void run_passes(Pass&& pass) {
    team_->for_each_chunk(static_cast<int>(chunk_rows_.size()), [&](int chunk) {
      const auto [begin, end] = chunk_rows_[static_cast<std::size_t>(chunk)];
      pass(chunk, begin, end);
    });
  }

  std::pair<double, double> partial_sum() const {
    double first = 0.0, second = 0.0;
    for (const PartialSums& sums : partials_) {
      first += sums.first;
      second += sums.second;
    }
    return {first, second};
  }

  // a_direction_ = A in, then after(chunk, begin, end) on every chunk once its rows of A in are
  // final. A lone chunk: the lower-triangle product of all rows. Several, full storage: each
  // chunk's rows from their whole rows, in the same pass as `after`. Several, lower triangle:
  // the chunked lower-triangle product, then its spills added in the pass of `after`.
  template <class After>
  void multiply_then(const Eigen::VectorXd& in, After&& after) {
    if (chunk_rows_.size() == 1) {
      run_passes([&](int chunk, int begin, int end) {
        product_.apply(in, a_direction_);
        after(chunk, begin, end);
      });
    } else if (storage_ == SymmetricStorage::full) {
      run_passes([&](int chunk, int begin, int end) {
        product_.apply_rows(in, a_direction_, begin, end);
        after(chunk, begin, end);
      });
    } else {
      run_passes([&](int chunk, int, int) { product_.apply_chunk(in, a_direction_, chunk); });
      run_passes([&](int chunk, int begin, int end) {
        product_.finish_chunk(a_direction_, chunk);
        after(chunk, begin, end);
      });
    }
  }

  // update(i) on every row (it changes r), then z = P^-1 r, and (update_direction) p = z;
  // returns |r| and r.z.
  template <class Update>
  void precondition_and_sum(const double* inverse_diagonal, Update&& update, double& residual_norm, double& rz,
                            bool update_direction, bool finish_product = false) {
    const bool finish = finish_product && chunk_rows_.size() > 1;
    double* r = residual_.data();
    double* z = preconditioned_.data();
    double* p = direction_.data();
    if (inverse_diagonal != nullptr) {
      run_passes([&](int chunk, int begin, int end) {
        if (finish) product_.finish_chunk(a_direction_, chunk);
        double rr = 0.0, rz_part = 0.0;
        for (int i = begin; i < end; ++i) {
          update(i);
          z[i] = inverse_diagonal[i] * r[i];
          rr += r[i] * r[i];
          rz_part += r[i] * z[i];
        }
        if (update_direction)
          for (int i = begin; i < end; ++i) p[i] = z[i];
        partials_[static_cast<std::size_t>(chunk)] = {rr, rz_part};
      });
      const auto [rr, rz_sum] = partial_sum();
      residual_norm = std::sqrt(rr);
      rz = rz_sum;
      return;
    }
    run_passes([&](int chunk, int begin, int end) {
      if (finish) product_.finish_chunk(a_direction_, chunk);
      double rr = 0.0;
      for (int i = begin; i < end; ++i) {
        update(i);
        rr += r[i] * r[i];
      }
      partials_[static_cast<std::size_t>(chunk)] = {rr, 0.0};
    });
    residual_norm = std::sqrt(partial_sum().first);
    preconditioner_->apply(residual_, preconditioned_);
    run_passes([&](int chunk, int begin, int end) {
      double rz_part = 0.0;
      for (int i = begin; i < end; ++i) rz_part += r[i] * z[i];
      if (update_direction)
        for (int i = begin; i < end; ++i) p[i] = z[i];
      partials_[static_cast<std::size_t>(chunk)] = {rz_part, 0.0};
    });
    rz = partial_sum().first;
  }

  // |b - A x| / |b| (b != 0) with the solver's products; throws on a non-finite x.
  double checked_true_residual(const Eigen::VectorXd& rhs, const Eigen::VectorXd& solution) {
    if (!solution.allFinite()) throw LinearSolverError(name_ + ": the solution is not finite");
    const double* b = rhs.data();
    const double* ax = a_direction_.data();
    multiply_then(solution, [&](int chunk, int begin, int end) {
      double squared = 0.0;
      for (int i = begin; i < end; ++i) squared += (b[i] - ax[i]) * (b[i] - ax[i]);
      partials_[static_cast<std::size_t>(chunk)] = {squared, 0.0};
    });
    return std::sqrt(partial_sum().first) / rhs.norm();
  }

  std::string name_;
  std::unique_ptr<Preconditioner> preconditioner_;
  LinearSolverOptions options_;
  int default_num_threads_ = 1;
  const SparseMatrix* matrix_ = nullptr;
  SymmetricStorage storage_ = SymmetricStorage::full;  // of matrix_
  PatternMemory pattern_;
  SymmetricProduct product_;
  Eigen::VectorXd residual_, preconditioned_, direction_, a_direction_;
  std::unique_ptr<WorkerTeam> team_;
  std::vector<std::pair<int, int>> chunk_rows_;  // per chunk: its rows [begin, end)
  std::vector<PartialSums> partials_;            // per chunk: its share of the current sums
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
  return std::make_unique<PcgSolver>("pcg-ic", std::make_unique<IncompleteCholeskyPreconditioner>(options.preconditioner_refresh_growth),
                                     options);
}

}  // namespace softcut::fem::detail
