#include "system_matrix.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace softcut::fem::detail {

bool SolverSystemMatrix::prepare(const StiffnessPattern& pattern, const LinearSolver& solver) {
  const SymmetricStorage storage =
      solver.accepts(SymmetricStorage::lower_triangle) ? SymmetricStorage::lower_triangle : SymmetricStorage::full;
  expanded_valid_ = false;
  if (pattern_ == &pattern && pattern_id_ == pattern.pattern_id() && storage_ == storage && matrix_.rows() > 0)
    return false;
  pattern_ = &pattern;
  pattern_id_ = pattern.pattern_id();
  storage_ = storage;
  matrix_ = pattern.make_matrix(storage);
  expanded_ = SparseMatrix();
  return true;
}

void SolverSystemMatrix::reset() {
  matrix_ = SparseMatrix();
  expanded_ = SparseMatrix();
  expanded_valid_ = false;
  pattern_ = nullptr;
  pattern_id_ = 0;
}

void SolverSystemMatrix::set_up(LinearSolver& solver) {
  expanded_valid_ = false;
  if (storage_ == SymmetricStorage::lower_triangle)
    solver.setup_lower_triangle(matrix_);
  else
    solver.setup(matrix_);
}

const SparseMatrix* SolverSystemMatrix::full() const {
  if (pattern_ == nullptr || matrix_.rows() == 0) return nullptr;
  if (pattern_->pattern_id() != pattern_id_)
    throw std::logic_error("last_system_matrix: the stiffness pattern changed since the last step "
                           "(notify_topology_change() was not called)");
  if (storage_ == SymmetricStorage::full) return &matrix_;
  if (!expanded_valid_) {
    if (expanded_.rows() == 0) expanded_ = pattern_->make_matrix();
    pattern_->expand_lower_triangle(matrix_, expanded_);
    expanded_valid_ = true;
  }
  return &expanded_;
}

void add_mass(const FemSystem& system, double mass_weight, SparseMatrix& out, SymmetricStorage storage) {
  const StiffnessPattern& pattern = system.assembler().pattern();
  if (out.nonZeros() != pattern.num_entries(storage) || out.rows() != pattern.num_dofs())
    throw std::invalid_argument("add_mass: the matrix does not have the pattern");
  const MassMatrix& mass = system.mass();
  double* result = out.valuePtr();
  if (mass.model() == MassModel::consistent) {
    const double* m = mass.consistent().valuePtr();
    if (storage == SymmetricStorage::full) {
      for (int e = 0; e < pattern.num_entries(); ++e) result[e] += mass_weight * m[e];
      return;
    }
    const auto& rows = pattern.row_offsets();
    for (int row = 0; row < pattern.num_dofs(); ++row) {  // the prefix of each full row
      double* lower_row = result + pattern.lower_triangle_entry(row, rows[static_cast<std::size_t>(row)]);
      const int begin = rows[static_cast<std::size_t>(row)];
      for (int e = begin; e <= pattern.diagonal_entry(row); ++e) lower_row[e - begin] += mass_weight * m[e];
    }
  } else {
    const Eigen::VectorXd& lumped = mass.lumped();
    for (int dof = 0; dof < pattern.num_dofs(); ++dof)
      result[pattern.diagonal_entry(dof, storage)] += mass_weight * lumped(dof);
  }
}

void combine_mass_and_stiffness(const FemSystem& system, double mass_weight, const SparseMatrix& stiffness,
                                double stiffness_weight, SparseMatrix& out, SymmetricStorage storage) {
  const StiffnessPattern& pattern = system.assembler().pattern();
  const int entries = pattern.num_entries(storage);
  if (stiffness.nonZeros() != entries || out.nonZeros() != entries || !stiffness.isCompressed() ||
      stiffness.rows() != pattern.num_dofs())
    throw std::invalid_argument("combine_mass_and_stiffness: matrices do not have the pattern");
  const double* k = stiffness.valuePtr();
  double* result = out.valuePtr();
  for (int e = 0; e < entries; ++e) result[e] = stiffness_weight * k[e];
  add_mass(system, mass_weight, out, storage);
}

void impose_dirichlet(const StiffnessPattern& pattern, std::span<const int> dofs,
                      const Eigen::VectorXd& values, SparseMatrix& a, Eigen::VectorXd& rhs,
                      SymmetricStorage storage) {
  if (dofs.empty()) return;
  if (a.nonZeros() != pattern.num_entries(storage) || a.rows() != pattern.num_dofs())
    throw std::invalid_argument("impose_dirichlet: the matrix does not have the pattern");
  std::vector<char> constrained(static_cast<std::size_t>(pattern.num_dofs()), 0);
  for (int dof : dofs) constrained[static_cast<std::size_t>(dof)] = 1;
  double* entries = a.valuePtr();
  const auto& rows = pattern.row_offsets();
  const auto& columns = pattern.column_indices();
  const bool lower = storage == SymmetricStorage::lower_triangle;
  for (int c : dofs) {
    const double value = values(c);
    const int diagonal = pattern.diagonal_entry(c);
    for (int e = rows[static_cast<std::size_t>(c)]; e < rows[static_cast<std::size_t>(c) + 1]; ++e) {
      if (e == diagonal) continue;
      const int r = columns[static_cast<std::size_t>(e)];
      if (!lower) {
        if (!constrained[static_cast<std::size_t>(r)]) rhs(r) -= entries[e] * value;  // A_rc = A_cr
        entries[e] = 0.0;
        entries[pattern.transposed_entry(e)] = 0.0;
        continue;
      }
      // The stored one of A_cr (row c, r < c) and A_rc (row r, r > c).
      const int stored = r < c ? pattern.lower_triangle_entry(c, e) : pattern.lower_triangle_entry(r, pattern.transposed_entry(e));
      if (!constrained[static_cast<std::size_t>(r)]) rhs(r) -= entries[stored] * value;
      entries[stored] = 0.0;
    }
    const int stored_diagonal = pattern.diagonal_entry(c, storage);
    if (entries[stored_diagonal] == 0.0) entries[stored_diagonal] = 1.0;
    rhs(c) = entries[stored_diagonal] * value;
  }
}

void pin_isolated_dofs(const StiffnessPattern& pattern, SparseMatrix& a, Eigen::VectorXd& rhs,
                       SymmetricStorage storage) {
  if (a.nonZeros() != pattern.num_entries(storage) || a.rows() != pattern.num_dofs())
    throw std::invalid_argument("pin_isolated_dofs: the matrix does not have the pattern");
  double* entries = a.valuePtr();
  for (int dof = 0; dof < pattern.num_dofs(); ++dof) {
    const int diagonal = pattern.diagonal_entry(dof, storage);
    if (entries[diagonal] == 0.0) {
      entries[diagonal] = 1.0;
      rhs(dof) = 0.0;
    }
  }
}

}  // namespace softcut::fem::detail
