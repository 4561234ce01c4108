#include "cholmod_factor_update.h"

#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "linear_solver_backends.h"

namespace softcut::fem::detail {
namespace {

// A view of the CSR arrays as CHOLMOD CSC: the matrix is symmetric and stored in full, so the
// CSR of A is the CSC of A^T = A; stype = +1 makes CHOLMOD read only the upper triangle. Upper,
// not lower: with a fill-reducing permutation, cholmod_factorize builds the lower triangle of
// P A P^T that its supernodal factorisation reads with one permuted transpose from an upper
// matrix and with two from a lower one (cholmod_factorize.c). On the 20k-dof beam the
// transposes fell from 6-7% to 4% of the samples of a step.
cholmod_sparse as_cholmod(const SparseMatrix& matrix) {
  cholmod_sparse view{};
  view.nrow = static_cast<std::size_t>(matrix.rows());
  view.ncol = static_cast<std::size_t>(matrix.cols());
  view.nzmax = static_cast<std::size_t>(matrix.nonZeros());
  view.p = const_cast<int*>(matrix.outerIndexPtr());
  view.i = const_cast<int*>(matrix.innerIndexPtr());
  view.x = const_cast<double*>(matrix.valuePtr());
  view.stype = 1;
  view.itype = CHOLMOD_INT;
  view.xtype = CHOLMOD_REAL;
  view.dtype = CHOLMOD_DOUBLE;
  view.sorted = 1;
  view.packed = 1;
  return view;
}

// CHOLMOD 3 (SuiteSparse 5) runs loops of its supernodal factorisation (the scatter of each
// supernode's updates) in OpenMP regions with a compile-time num_threads(CHOLMOD_OMP_NUM_THREADS)
// = 4, whatever the machine has. On 2 cores the 4 threads' fork and join at every supernode made
// a 20k-dof factorisation 4-5x slower than serial (500 ms instead of ~100 ms of wall time on
// the n = 8 beam of benchmarks/step_breakdown_benchmark.cpp; its CPU time was half the wall
// time: threads waiting for descheduled threads). The bulk of the work, dense BLAS-3 on the
// supernodes, is threaded by the BLAS itself, so CHOLMOD's own loops are run serially: while a
// SerialOpenMpScope lives, OpenMP parallel regions are inactive (max-active-levels 0, OpenMP
// 5.1 sec. 2.6.1: a region beyond that level gets one thread). The library is not compiled
// with OpenMP, so the runtime's two entry points are looked up in the process, where CHOLMOD
// has brought its runtime (libgomp); without one there is nothing to limit. Scopes nest and may
// be entered from several threads: the first in saves the setting, the last out restores it.
class SerialOpenMpScope {
 public:
  SerialOpenMpScope() {
    const Runtime& runtime = openmp_runtime();
    if (runtime.set_max_active_levels == nullptr) return;
    const std::lock_guard lock(mutex());
    if (depth()++ == 0) {
      saved_levels() = runtime.get_max_active_levels();
      runtime.set_max_active_levels(0);
    }
  }
  ~SerialOpenMpScope() {
    const Runtime& runtime = openmp_runtime();
    if (runtime.set_max_active_levels == nullptr) return;
    const std::lock_guard lock(mutex());
    if (--depth() == 0) runtime.set_max_active_levels(saved_levels());
  }
  SerialOpenMpScope(const SerialOpenMpScope&) = delete;
  SerialOpenMpScope& operator=(const SerialOpenMpScope&) = delete;

 private:
  struct Runtime {
    void (*set_max_active_levels)(int) = nullptr;
    int (*get_max_active_levels)() = nullptr;
  };
  static const Runtime& openmp_runtime() {
    static const Runtime runtime = [] {
      Runtime found;
      // dlsym returns void*; POSIX guarantees it converts to a function pointer.
      found.set_max_active_levels =
          reinterpret_cast<void (*)(int)>(dlsym(RTLD_DEFAULT, "omp_set_max_active_levels"));
      found.get_max_active_levels = reinterpret_cast<int (*)()>(dlsym(RTLD_DEFAULT, "omp_get_max_active_levels"));
      if (found.get_max_active_levels == nullptr) found.set_max_active_levels = nullptr;
      return found;
    }();
    return runtime;
  }
  static std::mutex& mutex() {
    static std::mutex instance;
    return instance;
  }
  static int& depth() {
    static int instance = 0;
    return instance;
  }
  static int& saved_levels() {
    static int instance = 0;
    return instance;
  }
};

// Diagonal of column `column` of a simplicial LDL' factor: D(column).
double ldl_pivot(const cholmod_factor& factor, int column) {
  const int* column_start = static_cast<const int*>(factor.p);
  return static_cast<const double*>(factor.x)[column_start[column]];
}

}  // namespace

ModifiableCholmodFactor::ModifiableCholmodFactor(std::string owner, FactorModificationLimits limits)
    : owner_(std::move(owner)), limits_(limits) {
  cholmod_start(&common_);
  common_.supernodal = CHOLMOD_SUPERNODAL;
  common_.final_ll = 1;  // the supernodal factor is LL^T anyway
  common_.print = 0;     // errors come back as status codes, reported by us
}

ModifiableCholmodFactor::~ModifiableCholmodFactor() {
  if (factor_ != nullptr) cholmod_free_factor(&factor_, &common_);
  if (padded_ != nullptr) cholmod_free_sparse(&padded_, &common_);
  for (cholmod_dense** dense : {&padded_rhs_, &padded_solution_, &solve_workspace_y_, &solve_workspace_e_})
    if (*dense != nullptr) cholmod_free_dense(dense, &common_);
  cholmod_finish(&common_);
}

int ModifiableCholmodFactor::default_spare_rows(int rows) { return std::max(192, rows / 20); }

std::size_t ModifiableCholmodFactor::factor_nonzeros() const {
  if (factor_ == nullptr) return 0;
  if (factor_->is_super) return factor_->xsize;
  const int* counts = static_cast<const int*>(factor_->nz);
  std::size_t total = 0;
  for (std::size_t column = 0; column < factor_->n; ++column) total += static_cast<std::size_t>(counts[column]);
  return total;
}

void ModifiableCholmodFactor::fill_padded_matrix(const SparseMatrix& matrix) {
  const int n = static_cast<int>(matrix.rows());
  const int entries = static_cast<int>(matrix.nonZeros());
  int* column_start = static_cast<int*>(padded_->p);
  int* row_index = static_cast<int*>(padded_->i);
  double* value = static_cast<double*>(padded_->x);
  std::memcpy(column_start, matrix.outerIndexPtr(), sizeof(int) * static_cast<std::size_t>(n + 1));
  std::memcpy(row_index, matrix.innerIndexPtr(), sizeof(int) * static_cast<std::size_t>(entries));
  std::memcpy(value, matrix.valuePtr(), sizeof(double) * static_cast<std::size_t>(entries));
  for (int spare = n; spare < capacity_; ++spare) {
    row_index[entries + spare - n] = spare;
    value[entries + spare - n] = 1.0;
    column_start[spare + 1] = entries + spare - n + 1;
  }
}

void ModifiableCholmodFactor::analyze(const SparseMatrix& matrix) {
  const SerialOpenMpScope serial_cholmod;
  if (factor_ != nullptr) cholmod_free_factor(&factor_, &common_);
  if (padded_ != nullptr) cholmod_free_sparse(&padded_, &common_);
  const int n = static_cast<int>(matrix.rows());
  const std::size_t spare = static_cast<std::size_t>(capacity_ - n);
  padded_ = cholmod_allocate_sparse(static_cast<std::size_t>(capacity_), static_cast<std::size_t>(capacity_),
                                    static_cast<std::size_t>(matrix.nonZeros()) + spare, 1, 1, 1, CHOLMOD_REAL,
                                    &common_);
  if (padded_ == nullptr) throw LinearSolverError(owner_ + ": out of memory for the padded matrix");
  fill_padded_matrix(matrix);

  // The fill-reducing order of A itself (AMD, or METIS when CHOLMOD finds it better), then the
  // spare rows after it: the padded matrix is analysed with that order as given, without a
  // postorder that could move the spare rows (the order of A is postordered already).
  cholmod_sparse view = as_cholmod(matrix);
  cholmod_factor* ordering = cholmod_analyze(&view, &common_);
  if (ordering == nullptr || common_.status < CHOLMOD_OK)
    throw LinearSolverError(owner_ + ": symbolic analysis failed (status " + std::to_string(common_.status) + ")");
  // The matrix's own order (postordered) instead, unless it costs more than
  // kNaturalOrderAllowance times the flops or the entries of L of CHOLMOD's fill-reducing one. A
  // mesh numbered slice by slice along its longest axis (make_beam_mesh) gives a banded matrix,
  // with fewer flops than a fill-reducing order or with larger supernodes (whole slices) whose
  // flops run faster. Measured on the beams (step-at-direct-accuracy.md):
  //   3075 dofs:  1.15x AMD's flops and 1.16x its entries, factorised in 0.7x its time;
  //   19683 dofs: 1.43 GFlop against 2.36 (AMD) and 1.94 (METIS), the same entries: the
  //               factorisation in 76 against 111 ms, the step 3.3 against 4.3 us per tet;
  //   61347 dofs: 18.2 GFlop against 19.8 (METIS), but 1.31x its entries and 5% slower: METIS
  //               stays.
  // CHOLMOD's own choice among several methods goes by the entries alone. The natural analysis
  // costs 1-27 ms on those beams, against 6-380 ms for CHOLMOD's.
  // Not for a factor that has been asked to follow a topology change (modify()): a band's
  // elimination tree is a chain, every row's path to the root holds most of L, and the cost
  // model refuses every in-place modification. pcg-factor on the 19683-dof beam, cuts of one
  // bisection (27 rows): 280-300 ms of refactorisation at every cut on the band, against 25 ms
  // for a modification on AMD's order.
  constexpr double kNaturalOrderAllowance = 1.25;
  if (!follows_topology_changes_) {
    const double fill_reducing_flops = common_.fl, fill_reducing_entries = common_.lnz;
    const int saved_methods = common_.nmethods, saved_ordering = common_.method[0].ordering;
    common_.nmethods = 1;
    common_.method[0].ordering = CHOLMOD_NATURAL;
    cholmod_factor* natural = cholmod_analyze(&view, &common_);
    common_.nmethods = saved_methods;
    common_.method[0].ordering = saved_ordering;
    const bool keep_natural = natural != nullptr && common_.status >= CHOLMOD_OK &&
                              common_.fl <= kNaturalOrderAllowance * fill_reducing_flops &&
                              common_.lnz <= kNaturalOrderAllowance * fill_reducing_entries;
    if (keep_natural) {
      std::swap(ordering, natural);
      ++natural_orderings_;
    }
    if (natural != nullptr) cholmod_free_factor(&natural, &common_);
  }
  std::vector<int> permutation(static_cast<std::size_t>(capacity_));
  std::copy_n(static_cast<const int*>(ordering->Perm), n, permutation.begin());
  cholmod_free_factor(&ordering, &common_);
  for (int spare_row = n; spare_row < capacity_; ++spare_row) permutation[static_cast<std::size_t>(spare_row)] = spare_row;

  const int saved_methods = common_.nmethods, saved_ordering = common_.method[0].ordering;
  const int saved_postorder = common_.postorder;
  common_.nmethods = 1;
  common_.method[0].ordering = CHOLMOD_GIVEN;
  common_.postorder = 0;
  factor_ = cholmod_analyze_p(padded_, permutation.data(), nullptr, 0, &common_);
  common_.nmethods = saved_methods;
  common_.method[0].ordering = saved_ordering;
  common_.postorder = saved_postorder;
  if (factor_ == nullptr || common_.status < CHOLMOD_OK)
    throw LinearSolverError(owner_ + ": symbolic analysis failed (status " + std::to_string(common_.status) + ")");

  position_of_row_.assign(static_cast<std::size_t>(capacity_), 0);
  const int* perm = static_cast<const int*>(factor_->Perm);
  for (int position = 0; position < capacity_; ++position) position_of_row_[static_cast<std::size_t>(perm[position])] = position;
  modified_since_analysis_ = false;

  // For the cost model: the elimination tree of P A P^T (cholmod_etree reads an upper
  // triangle: the permuted transpose of the upper padded matrix is the lower triangle of
  // P A P^T, and its transpose the upper one) and, per position, the entries of L on its path to
  // the root (column counts of the analysis), summed from the root down: the tree is in
  // topological order (a parent comes after its children).
  factorization_flops_ = common_.fl;
  cholmod_sparse* permuted_lower = cholmod_ptranspose(padded_, 0, permutation.data(), nullptr, 0, &common_);
  cholmod_sparse* permuted_upper =
      permuted_lower != nullptr ? cholmod_ptranspose(permuted_lower, 0, nullptr, nullptr, 0, &common_) : nullptr;
  if (permuted_lower != nullptr) cholmod_free_sparse(&permuted_lower, &common_);
  tree_parent_.assign(static_cast<std::size_t>(capacity_), -1);
  if (permuted_upper == nullptr || !cholmod_etree(permuted_upper, tree_parent_.data(), &common_)) {
    if (permuted_upper != nullptr) cholmod_free_sparse(&permuted_upper, &common_);
    throw LinearSolverError(owner_ + ": elimination tree failed (status " + std::to_string(common_.status) + ")");
  }
  cholmod_free_sparse(&permuted_upper, &common_);
  const int* column_counts = static_cast<const int*>(factor_->ColCount);
  path_entries_.assign(static_cast<std::size_t>(capacity_), 0.0);
  for (int position = capacity_ - 1; position >= 0; --position) {
    const int parent = tree_parent_[static_cast<std::size_t>(position)];
    path_entries_[static_cast<std::size_t>(position)] =
        column_counts[position] + (parent >= 0 ? path_entries_[static_cast<std::size_t>(parent)] : 0.0);
  }
  ++symbolic_analyses_;
}

void ModifiableCholmodFactor::factorize(const SparseMatrix& matrix, int spare_rows, bool same_pattern) {
  if (!matrix.isCompressed() || matrix.rows() != matrix.cols())
    throw std::invalid_argument(owner_ + ": need a square compressed matrix");
  if (spare_rows < 0) throw std::invalid_argument(owner_ + ": spare_rows must be >= 0");
  const SerialOpenMpScope serial_cholmod;
  valid_ = false;
  const int n = static_cast<int>(matrix.rows());
  const bool reuse_analysis = same_pattern && factor_ != nullptr && !modified_since_analysis_ &&
                              rows_ == n && capacity_ == n + spare_rows;
  rows_ = n;
  capacity_ = n + spare_rows;
  if (reuse_analysis)
    fill_padded_matrix(matrix);
  else
    analyze(matrix);

  const int ok = cholmod_factorize(padded_, factor_, &common_);
  if (common_.status == CHOLMOD_NOT_POSDEF || factor_->minor < factor_->n) {
    std::ostringstream message;
    message << owner_ << ": matrix is not positive definite (pivot " << factor_->minor << " of " << n
            << " failed)";
    throw LinearSolverError(message.str());
  }
  if (!ok || common_.status < CHOLMOD_OK)
    throw LinearSolverError(owner_ + ": numeric factorisation failed (status " + std::to_string(common_.status) + ")");
  rcond_ = cholmod_rcond(factor_, &common_);
  nonzeros_after_conversion_ = 0;
  valid_ = true;
}

void ModifiableCholmodFactor::throw_not_positive_definite(int column, double pivot) {
  valid_ = false;
  const int row = static_cast<const int*>(factor_->Perm)[column];
  std::ostringstream message;
  message << owner_ << ": matrix is not positive definite after the in-place modification (pivot of row "
          << row << " = " << pivot << ")";
  throw LinearSolverError(message.str());
}

namespace {

// The changed rows of a symmetric matrix, each whole (left and right of the diagonal): what
// modify() puts back into the factor. Row changed_rows[k] has the entries [start[k], start[k+1]),
// in no particular order (modify maps them to the factor's order anyway).
struct WholeRows {
  std::vector<int> start;
  std::vector<int> columns;
  std::vector<double> values;
  int longest() const {
    int longest = 0;
    for (std::size_t k = 0; k + 1 < start.size(); ++k) longest = std::max(longest, start[k + 1] - start[k]);
    return longest;
  }
};

// From a full matrix the rows are copied. From a lower triangle, row r is its own entries (left of
// and on the diagonal) followed by the entries right of the diagonal, which are those of later
// rows in column r: one pass over the triangle finds them, reading each entry once and writing
// only the changed rows' (Eigen's expansion of the whole matrix to both triangles, which this
// replaces, wrote a matrix twice the triangle's size before a single row was read).
WholeRows whole_changed_rows(const SparseMatrix& matrix, SymmetricStorage storage, std::span<const int> changed_rows) {
  const int* outer = matrix.outerIndexPtr();
  const int* inner = matrix.innerIndexPtr();
  const double* value = matrix.valuePtr();
  WholeRows rows;
  rows.start.assign(changed_rows.size() + 1, 0);
  const bool lower = storage == SymmetricStorage::lower_triangle;
  // A row's own entries: all of them, or in a lower triangle those left of and on the diagonal
  // (anything right of it is not part of the triangle, as Eigen's expansion ignored it too).
  const auto own_end = [&](int row) {
    if (!lower) return outer[row + 1];
    return static_cast<int>(std::upper_bound(inner + outer[row], inner + outer[row + 1], row) - inner);
  };
  for (std::size_t k = 0; k < changed_rows.size(); ++k)
    rows.start[k + 1] = own_end(changed_rows[k]) - outer[changed_rows[k]];
  // Lower triangle: slot[r] = k if r = changed_rows[k], else -1; and a visit of every entry
  // (row, r) below the diagonal in the column r of a changed row, i.e. (r, row) right of it.
  std::vector<int> slot;
  const auto for_each_entry_right_of_diagonal = [&](auto&& visit) {
    for (int row = 0; row < matrix.rows(); ++row)
      for (int e = outer[row]; e < outer[row + 1]; ++e) {
        if (inner[e] >= row) continue;
        const int k = slot[static_cast<std::size_t>(inner[e])];
        if (k >= 0) visit(static_cast<std::size_t>(k), row, value[e]);
      }
  };
  if (lower) {
    slot.assign(static_cast<std::size_t>(matrix.rows()), -1);
    for (std::size_t k = 0; k < changed_rows.size(); ++k) slot[static_cast<std::size_t>(changed_rows[k])] = static_cast<int>(k);
    for_each_entry_right_of_diagonal([&](std::size_t k, int, double) { ++rows.start[k + 1]; });
  }
  for (std::size_t k = 0; k < changed_rows.size(); ++k) rows.start[k + 1] += rows.start[k];
  rows.columns.resize(static_cast<std::size_t>(rows.start.back()));
  rows.values.resize(rows.columns.size());
  std::vector<int> next(rows.start.begin(), rows.start.end() - 1);  // where row k's next entry goes
  for (std::size_t k = 0; k < changed_rows.size(); ++k) {
    const int row = changed_rows[k];
    const int end = own_end(row);
    for (int e = outer[row]; e < end; ++e) {
      rows.columns[static_cast<std::size_t>(next[k])] = inner[e];
      rows.values[static_cast<std::size_t>(next[k]++)] = value[e];
    }
  }
  if (lower) {
    for_each_entry_right_of_diagonal([&](std::size_t k, int column, double entry) {
      rows.columns[static_cast<std::size_t>(next[k])] = column;
      rows.values[static_cast<std::size_t>(next[k]++)] = entry;
    });
  }
  return rows;
}

}  // namespace

FactorModification ModifiableCholmodFactor::modify(const SparseMatrix& matrix, std::span<const int> changed_rows) {
  return modify(matrix, SymmetricStorage::full, changed_rows);
}

FactorModification ModifiableCholmodFactor::modify(const SparseMatrix& matrix, SymmetricStorage storage,
                                                   std::span<const int> changed_rows) {
  follows_topology_changes_ = true;  // from now on analyses keep to fill-reducing orders
  if (!matrix.isCompressed() || matrix.rows() != matrix.cols())
    throw std::invalid_argument(owner_ + ": need a square compressed matrix");
  const int new_rows = static_cast<int>(matrix.rows());
  const int old_rows = rows_;
  for (std::size_t k = 0; k < changed_rows.size(); ++k) {
    const int row = changed_rows[k];
    if (row < 0 || row >= new_rows || (k > 0 && row <= changed_rows[k - 1]))
      throw std::invalid_argument(owner_ + ": changed rows must be sorted, unique and < " +
                                  std::to_string(new_rows) + " (row " + std::to_string(row) + ")");
  }
  const std::size_t old_rows_listed = static_cast<std::size_t>(
      std::lower_bound(changed_rows.begin(), changed_rows.end(), old_rows) - changed_rows.begin());
  if (new_rows > old_rows && changed_rows.size() - old_rows_listed != static_cast<std::size_t>(new_rows - old_rows))
    throw std::invalid_argument(owner_ + ": every new row (" + std::to_string(old_rows) + " to " +
                                std::to_string(new_rows - 1) + ") must be among the changed rows");

  if (!valid_ || new_rows < old_rows || new_rows > capacity_) return FactorModification::needs_full_factorization;
  if (static_cast<double>(changed_rows.size()) > limits_.max_changed_fraction * new_rows)
    return FactorModification::needs_full_factorization;
  if (nonzeros_after_conversion_ > 0 &&
      static_cast<double>(factor_nonzeros()) > limits_.max_fill_growth * static_cast<double>(nonzeros_after_conversion_))
    return FactorModification::needs_full_factorization;
  if (changed_rows.empty()) return FactorModification::modified;
  if (modification_cost_ratio(changed_rows) > limits_.max_cost_ratio) return FactorModification::needs_full_factorization;
  const SerialOpenMpScope serial_cholmod;

  // Modify needs a simplicial LDL' factor, unpacked so that its columns can grow.
  if (factor_->is_super || factor_->is_ll) {
    if (!cholmod_change_factor(CHOLMOD_REAL, 0, 0, 0, 0, factor_, &common_))
      throw LinearSolverError(owner_ + ": converting the factor to LDL' failed (status " +
                              std::to_string(common_.status) + ")");
    nonzeros_after_conversion_ = factor_nonzeros();
  }
  modified_since_analysis_ = true;
  valid_ = false;  // until every row is back

  for (int row : changed_rows) {
    if (row >= old_rows) break;
    if (!cholmod_rowdel(static_cast<std::size_t>(position_of_row_[static_cast<std::size_t>(row)]), nullptr, factor_,
                        &common_))
      throw LinearSolverError(owner_ + ": cholmod_rowdel failed on row " + std::to_string(row) + " (status " +
                              std::to_string(common_.status) + ")");
  }

  // Column `row` of P A_new P^T over the rows present: R holds it, in the factor's positions.
  const WholeRows whole_rows = whole_changed_rows(matrix, storage, changed_rows);
  std::vector<char> pending(static_cast<std::size_t>(new_rows), 0);
  for (int row : changed_rows) pending[static_cast<std::size_t>(row)] = 1;
  const int longest_row = whole_rows.longest();
  cholmod_sparse* column = cholmod_allocate_sparse(static_cast<std::size_t>(capacity_), 1,
                                                   static_cast<std::size_t>(std::max(longest_row, 1)), 0, 1, 0,
                                                   CHOLMOD_REAL, &common_);
  if (column == nullptr) throw LinearSolverError(owner_ + ": out of memory for a factor modification");
  int* column_start = static_cast<int*>(column->p);
  int* column_rows = static_cast<int*>(column->i);
  double* column_values = static_cast<double*>(column->x);
  bool ok = true;
  for (std::size_t k = 0; k < changed_rows.size(); ++k) {
    const int row = changed_rows[k];
    int count = 0;
    for (int e = whole_rows.start[k]; e < whole_rows.start[k + 1]; ++e) {
      const int other = whole_rows.columns[static_cast<std::size_t>(e)];
      if (other != row && pending[static_cast<std::size_t>(other)]) continue;
      column_rows[count] = position_of_row_[static_cast<std::size_t>(other)];
      column_values[count] = whole_rows.values[static_cast<std::size_t>(e)];
      ++count;
    }
    column_start[0] = 0;
    column_start[1] = count;
    const int position = position_of_row_[static_cast<std::size_t>(row)];
    if (!cholmod_rowadd(static_cast<std::size_t>(position), column, factor_, &common_)) {
      ok = false;
      break;
    }
    pending[static_cast<std::size_t>(row)] = 0;
    // rowadd does not refuse a non-positive pivot (it then updates instead of downdating), so
    // check it here: D(k) = A_kk - l_k^T D l_k must be > 0 for A_new to be positive definite.
    const double pivot = ldl_pivot(*factor_, position);
    if (!(pivot > 0.0) || !std::isfinite(pivot)) {
      cholmod_free_sparse(&column, &common_);
      throw_not_positive_definite(position, pivot);
    }
  }
  cholmod_free_sparse(&column, &common_);
  if (!ok)
    throw LinearSolverError(owner_ + ": cholmod_rowadd failed (status " + std::to_string(common_.status) + ")");

  // A row added early is re-scaled by the rank-one updates of later ones: check every pivot.
  for (int position = 0; position < capacity_; ++position) {
    const double pivot = ldl_pivot(*factor_, position);
    if (!(pivot > 0.0) || !std::isfinite(pivot)) throw_not_positive_definite(position, pivot);
  }
  rows_ = new_rows;
  rcond_ = cholmod_rcond(factor_, &common_);
  valid_ = true;
  return FactorModification::modified;
}

void ModifiableCholmodFactor::solve(const Eigen::VectorXd& rhs, Eigen::VectorXd& solution) {
  if (!valid_) throw LinearSolverError(owner_ + ": solve without a valid factor");
  if (rhs.size() != rows_) throw std::invalid_argument(owner_ + ": rhs has the wrong size");
  const SerialOpenMpScope serial_cholmod;
  if (padded_rhs_ == nullptr || padded_rhs_->nrow != static_cast<std::size_t>(capacity_)) {
    if (padded_rhs_ != nullptr) cholmod_free_dense(&padded_rhs_, &common_);
    padded_rhs_ = cholmod_zeros(static_cast<std::size_t>(capacity_), 1, CHOLMOD_REAL, &common_);
    if (padded_rhs_ == nullptr) throw LinearSolverError(owner_ + ": out of memory for the right-hand side");
  }
  double* padded = static_cast<double*>(padded_rhs_->x);
  std::copy_n(rhs.data(), rows_, padded);
  std::fill(padded + rows_, padded + capacity_, 0.0);
  if (!cholmod_solve2(CHOLMOD_A, factor_, padded_rhs_, nullptr, &padded_solution_, nullptr, &solve_workspace_y_,
                      &solve_workspace_e_, &common_))
    throw LinearSolverError(owner_ + ": solve failed (status " + std::to_string(common_.status) + ")");
  solution = Eigen::Map<const Eigen::VectorXd>(static_cast<const double*>(padded_solution_->x), rows_);
}

// Cost model. A rowdel or rowadd at position k is dominated by one rank-one update of the
// columns on the path from k to the root (Davis & Hager), a memory-bound pass over their entries;
// a rowadd also solves with the rows above k, about as much again. The full factorisation does
// CHOLMOD's flop count in supernodal BLAS-3 blocks. Calibrated on this machine (2 cores, box
// meshes of 50k and 200k tets, benchmarks/fem_benchmark.cpp factor_after_cut_step):
// a path entry of a row modification costs about kSecondsPerPathEntry, a flop of the
// supernodal factorisation (analysis included) about kSecondsPerFactorFlop.
constexpr double kSecondsPerPathEntry = 3.0e-9;
constexpr double kSecondsPerFactorFlop = 1.0e-10;

double ModifiableCholmodFactor::modification_cost_ratio(std::span<const int> changed_rows) const {
  if (factor_ == nullptr || !(factorization_flops_ > 0.0)) return 0.0;
  double entries = 0.0;
  for (int row : changed_rows) {
    if (row < 0 || row >= capacity_) continue;
    const double path = path_entries_[static_cast<std::size_t>(position_of_row_[static_cast<std::size_t>(row)])];
    entries += (row < rows_ ? 2.0 : 1.0) * path;  // rowdel + rowadd, or rowadd of a new row
  }
  return (kSecondsPerPathEntry * entries) / (kSecondsPerFactorFlop * factorization_flops_);
}

bool equal_outside_rows(const SparseMatrix& before, const SparseMatrix& after, std::span<const int> changed_rows,
                        double tolerance) {
  const int old_rows = static_cast<int>(before.rows());
  const int new_rows = static_cast<int>(after.rows());
  if (new_rows < old_rows) return false;
  std::vector<char> changed(static_cast<std::size_t>(new_rows), 0);
  for (int row : changed_rows)
    if (row >= 0 && row < new_rows) changed[static_cast<std::size_t>(row)] = 1;
  for (int row = old_rows; row < new_rows; ++row)
    if (!changed[static_cast<std::size_t>(row)]) return false;
  for (int row = 0; row < old_rows; ++row) {
    if (changed[static_cast<std::size_t>(row)]) continue;
    const int begin_before = before.outerIndexPtr()[row], end_before = before.outerIndexPtr()[row + 1];
    const int begin_after = after.outerIndexPtr()[row], end_after = after.outerIndexPtr()[row + 1];
    if (end_before - begin_before != end_after - begin_after) return false;
    for (int k = 0; k < end_before - begin_before; ++k) {
      const int column = before.innerIndexPtr()[begin_before + k];
      if (column != after.innerIndexPtr()[begin_after + k]) return false;
      if (changed[static_cast<std::size_t>(column)]) continue;
      if (!(std::abs(before.valuePtr()[begin_before + k] - after.valuePtr()[begin_after + k]) <= tolerance))
        return false;
    }
  }
  return true;
}

}  // namespace softcut::fem::detail
