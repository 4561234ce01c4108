#pragma once
// A CHOLMOD Cholesky factor that follows a change of some rows and columns of its matrix in
// place, new rows included (private to the library; used by the cholmod and pcg-factor solvers).
//
// Method (CHOLMOD's Modify module; T. A. Davis and W. W. Hager, "Row modifications of a sparse
// Cholesky factorization", SIAM J. Matrix Anal. Appl. 26(3):621-639, 2005):
//  - The factor is of the padded matrix [A 0; 0 I] of size capacity() >= rows(A), in CHOLMOD's
//    fill-reducing order of A with the spare identity rows last. New rows of a later matrix go
//    into spare rows; being last in the elimination order they add no fill to the old rows.
//  - modify(A_new, changed): cholmod_rowdel turns every changed old row and column into the
//    identity (the factor is then that of A restricted to the unchanged rows, which is also A_new
//    restricted to them); then cholmod_rowadd puts each changed row back, in increasing order,
//    with the entries of A_new in the rows present at that moment (unchanged rows and changed
//    rows already added), so each off-diagonal pair enters once. The result is the factor of
//    [A_new 0; 0 I], equal to a fresh factorisation up to rounding. Each rowdel / rowadd is a
//    rank-one modification along a path of the elimination tree, so the cost grows with the
//    changed rows, not with the matrix.
// Modify works on a simplicial LDL' factor: the supernodal LL' of a full factorisation is
// converted on the first modification (cholmod_change_factor).

#include <cholmod.h>

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "softcut/fem/linear_solver.h"

namespace softcut::fem::detail {

enum class FactorModification {
  modified,                  // the factor now is that of the new matrix
  needs_full_factorization,  // nothing was done: factorise the new matrix from scratch
};

// Limits past which a modification is refused (a full factorisation is then faster or better).
struct FactorModificationLimits {
  double max_changed_fraction = 0.1;  // changed rows / rows of the new matrix
  double max_fill_growth = 1.5;       // nonzeros of the modified L / those right after factorising
  // Estimated work of the modification / that of a full factorisation (both in seconds, see
  // modification_cost_ratio()). Each rowdel / rowadd rewrites the columns of L on the path from
  // its row to the root of the elimination tree; in 3D the top separators lie on every such
  // path, so a few dozen rows near the middle of a mesh cost as much as refactorising.
  double max_cost_ratio = 1.0;
};

class ModifiableCholmodFactor {
 public:
  // `owner` starts every error message (the solver's name).
  explicit ModifiableCholmodFactor(std::string owner, FactorModificationLimits limits = {});
  ~ModifiableCholmodFactor();
  ModifiableCholmodFactor(const ModifiableCholmodFactor&) = delete;
  ModifiableCholmodFactor& operator=(const ModifiableCholmodFactor&) = delete;

  // Spare rows kept by factorize() for a matrix of `rows` rows: 5% of them, at least 192 (64
  // new nodes), enough for several cut steps.
  static int default_spare_rows(int rows);

  // Factorises `matrix` (symmetric, compressed CSR, stored in full or as its lower triangle: the
  // CSC upper triangle that CHOLMOD reads is the CSR lower one, which both hold) from scratch with room for
  // `spare_rows` appended rows. `same_pattern` (the pattern equals that of the last call) reuses
  // the symbolic analysis unless a modification has changed the factor since. Throws
  // LinearSolverError "<owner>: matrix is not positive definite (...)" naming the failed pivot.
  void factorize(const SparseMatrix& matrix, int spare_rows, bool same_pattern);

  // Makes the factor that of `matrix` (stored in full: each changed row is read whole), which
  // differs from the last factorised or modified matrix
  // only in the rows and columns `changed_rows` (sorted, unique; every row beyond the old size
  // must be listed). Refuses (needs_full_factorization, factor untouched) when there is no
  // factor, the new size exceeds capacity(), or a limit is passed. Throws LinearSolverError if
  // the new matrix is not positive definite (the factor is then invalid), std::invalid_argument
  // for a bad `changed_rows`.
  FactorModification modify(const SparseMatrix& matrix, std::span<const int> changed_rows);
  // The same for a matrix stored as `storage`. The modification reads whole rows: from a lower
  // triangle, a changed row's entries right of the diagonal are gathered by one pass over it.
  FactorModification modify(const SparseMatrix& matrix, SymmetricStorage storage, std::span<const int> changed_rows);

  // x = A^-1 b for the current matrix (b of size rows()).
  void solve(const Eigen::VectorXd& rhs, Eigen::VectorXd& solution);

  bool valid() const { return valid_; }
  int rows() const { return rows_; }
  int capacity() const { return capacity_; }
  // The estimated time of modify(changed_rows) over that of factorize() (see the .cpp for the
  // model and its calibration); 0 without a factor.
  double modification_cost_ratio(std::span<const int> changed_rows) const;
  // Symbolic analyses done so far (factorize() re-analyses when it cannot reuse the last one).
  int symbolic_analyses() const { return symbolic_analyses_; }
  // Those of them that kept the matrix's own order: at most 1.25x the flops and the entries of L
  // of CHOLMOD's fill-reducing one, and no modify() asked for before (see the .cpp for why and
  // the measurements).
  int natural_orderings() const { return natural_orderings_; }
  // CHOLMOD's estimate of 1 / cond(A) (cholmod_rcond) of the current factor.
  double reciprocal_condition() const { return rcond_; }
  // Nonzeros of L (with the diagonal), a measure of the fill modifications add.
  std::size_t factor_nonzeros() const;

 private:
  void analyze(const SparseMatrix& matrix);
  void fill_padded_matrix(const SparseMatrix& matrix);
  [[noreturn]] void throw_not_positive_definite(int column, double pivot);

  std::string owner_;
  FactorModificationLimits limits_;
  cholmod_common common_{};
  cholmod_factor* factor_ = nullptr;
  cholmod_sparse* padded_ = nullptr;   // [A 0; 0 I], CSC, upper triangle read (stype +1)
  cholmod_dense* padded_rhs_ = nullptr;
  cholmod_dense* padded_solution_ = nullptr;
  cholmod_dense* solve_workspace_y_ = nullptr;
  cholmod_dense* solve_workspace_e_ = nullptr;
  std::vector<int> position_of_row_;   // inverse of the factor's permutation
  std::vector<int> tree_parent_;       // elimination tree of the padded matrix, in positions (-1: root)
  std::vector<double> path_entries_;   // per position: entries of L on the path from it to the root
  double factorization_flops_ = 0.0;   // CHOLMOD's flop count of the analysed factorisation
  int rows_ = 0;
  int capacity_ = 0;
  bool valid_ = false;
  bool modified_since_analysis_ = false;
  std::size_t nonzeros_after_conversion_ = 0;  // 0: not yet converted to simplicial LDL'
  double rcond_ = 0.0;
  int symbolic_analyses_ = 0;
  int natural_orderings_ = 0;
  bool follows_topology_changes_ = false;  // modify() has been called: fill-reducing orders only
};

// True if `before` and `after` have the same rows except the rows (= columns) `changed_rows`
// (sorted): for every row i not listed, the columns of row i are the same, and A_ij agree to
// `tolerance` (absolute) for every column j not listed. Rows of `after` beyond `before` must be
// listed.
bool equal_outside_rows(const SparseMatrix& before, const SparseMatrix& after,
                        std::span<const int> changed_rows, double tolerance);

}  // namespace softcut::fem::detail
