#pragma once
// The sparsity pattern of every global FEM matrix (stiffness, consistent mass, system matrix) and,
// per tet, where its 144 element entries live in the value array: assembly is a scatter with no
// search.
//
// Layout: node-block CSR. Row 3 i + k holds, for each node j adjacent to node i (sharing a live
// tet, or j = i) in increasing id order, the columns 3 j, 3 j + 1, 3 j + 2. Every node has its
// diagonal block, even one no tet uses, so M + h^2 K has a full diagonal. The pattern is
// symmetric and stored in full.

#include <array>
#include <vector>

#include "softcut/fem/fem_types.h"
#include "softcut/fem/tet_mesh.h"

namespace softcut::fem {

class StiffnessPattern {
 public:
  explicit StiffnessPattern(const TetMesh& mesh);

  int num_dofs() const { return num_dofs_; }
  // Tet slots of the mesh when the pattern was built.
  std::size_t num_tet_slots() const { return tet_entries_.size(); }
  int num_entries() const { return static_cast<int>(column_indices_.size()); }

  // A matrix of this pattern with all values zero. Matrices made here share the pattern exactly
  // (same index arrays), so their value arrays can be combined entry by entry.
  SparseMatrix make_matrix() const;

  // For tet slot `tet`: entry (c * 12 + r) is the value-array index of element entry (r, c),
  // i.e. of global entry (dof of local row r, dof of local column c). Only for tets that were
  // live when the pattern was built.
  const std::array<int, 144>& tet_entries(TetId tet) const {
    return tet_entries_[static_cast<std::size_t>(tet)];
  }
  // Value-array index of the diagonal entry of `dof`.
  int diagonal_entry(int dof) const { return diagonal_entries_[static_cast<std::size_t>(dof)]; }
  // Value-array index of entry (c, r) given that of entry (r, c).
  int transposed_entry(int entry) const { return transposed_entries_[static_cast<std::size_t>(entry)]; }

  const std::vector<int>& row_offsets() const { return row_offsets_; }
  const std::vector<int>& column_indices() const { return column_indices_; }

 private:
  int num_dofs_ = 0;
  std::vector<int> row_offsets_;     // num_dofs + 1
  std::vector<int> column_indices_;  // sorted within each row
  std::vector<int> diagonal_entries_;
  std::vector<int> transposed_entries_;
  std::vector<std::array<int, 144>> tet_entries_;  // per tet slot
};

}  // namespace softcut::fem
