#pragma once
// The sparsity pattern of every global FEM matrix (stiffness, consistent mass, system matrix) and,
// per tet, where its 144 element entries live in the value array (16 block positions, see
// tet_block_columns): assembly is a scatter with no search.
//
// Layout: node-block CSR. Row 3 i + k holds, for each node j adjacent to node i (sharing a live
// tet, or j = i) in increasing id order, the columns 3 j, 3 j + 1, 3 j + 2. Every node has its
// diagonal block, even one no tet uses, so M + h^2 K has a full diagonal. The pattern is
// symmetric and stored in full; its lower triangle (SymmetricStorage::lower_triangle) is a layout
// of its own, derived from it (lower_triangle_entry).

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "softcut/fem/fem_types.h"
#include "softcut/fem/tet_mesh.h"

namespace softcut::fem {

// What StiffnessPattern::patch() did, and what a holder of values in the old layout needs to
// carry them over (MassMatrix does, for the consistent mass).
struct PatternPatch {
  bool pattern_changed = false;        // some row's columns changed, or rows were added
  std::vector<NodeId> rewritten_nodes; // nodes whose 3 rows were rebuilt (new or changed columns)
  std::vector<char> node_rewritten;    // per node after the patch: 1 if rewritten
  std::vector<int> old_node_offsets;   // per node before the patch: first value index of its rows
  std::vector<int> new_node_offsets;   // per node after it (both empty when the pattern is unchanged)
  std::size_t tets_reindexed = 0;      // tets whose entry indices (tet_block_columns) were searched
                                       // anew (added ones and those with a rewritten node)
  int rows_patched() const { return 3 * static_cast<int>(rewritten_nodes.size()); }
};

class StiffnessPattern {
 public:
  explicit StiffnessPattern(const TetMesh& mesh);

  // Updates the pattern to the mesh after a cut (see topology_change.h): `removed_tets` are slots
  // freed (or re-used) since the last build or patch, `added_tets` live tets made since then, and
  // nodes from num_dofs() / 3 to mesh.num_nodes() are new. Only the rows of nodes of removed and
  // added tets and of new nodes are rebuilt (their neighbour lists are read from the mesh's
  // node-to-tet incidence); the other rows keep their columns and are moved as blocks (one copy
  // of the index arrays), and tets away from rewritten rows keep their block-relative indices:
  // the work outside the touched rows is a memory copy and a prefix sum over nodes. Throws
  // std::invalid_argument if the lists do not match the mesh.
  PatternPatch patch(const TetMesh& mesh, std::span<const TetId> removed_tets,
                     std::span<const TetId> added_tets);
  // Copies values laid out in the pattern before `patch` to the layout after it, for the rows
  // that were not rewritten; rewritten rows are set to zero. `old_values` has the old entry count.
  void relocate_values(const PatternPatch& patch, const double* old_values, double* new_values) const;

  // Unique in the process and renewed whenever the pattern changes: a holder of matrices of this
  // pattern (an integrator) remakes them when the id differs from the one it made them for.
  std::uint64_t pattern_id() const { return pattern_id_; }
  // The nodes of tet slot `tet` as the pattern last saw it (also for slots since freed).
  const TetNodes& tet_nodes(TetId tet) const { return tet_nodes_[static_cast<std::size_t>(tet)]; }

  int num_dofs() const { return num_dofs_; }
  // Tet slots of the mesh when the pattern was built or last patched.
  std::size_t num_tet_slots() const { return tet_block_columns_.size(); }
  int num_entries() const { return static_cast<int>(column_indices_.size()); }

  // A matrix of this pattern with all values zero. Matrices made here share the pattern exactly
  // (same index arrays), so their value arrays can be combined entry by entry.
  SparseMatrix make_matrix() const;
  // The same in the given storage: with lower_triangle, row r holds the prefix of full row r up
  // to and including its diagonal (lower_triangle_entry), lower_triangle_entries() entries.
  SparseMatrix make_matrix(SymmetricStorage storage) const;
  int num_entries(SymmetricStorage storage) const {
    return storage == SymmetricStorage::full ? num_entries() : lower_row_offsets_.back();
  }

  // For tet slot `tet`: entry (c * 12 + r) is the value-array index of element entry (r, c),
  // i.e. of global entry (dof of local row r, dof of local column c). Only for tets live when the
  // pattern was built or last patched. (Computed on call from tet_block_columns.)
  std::array<int, 144> tet_entries(TetId tet) const;
  // What the pattern stores per tet instead of 144 indices: for local nodes a, b, entry 4 a + b
  // is the position of node b's 3 columns within the rows of node a,
  //   3 rank(nodes[b] in N(nodes[a])),
  // so element entry (3 a + k, 3 b + l) sits at
  //   node_offset(nodes[a]) + k * node_row_width(nodes[a]) + tet_block_columns(tet)[4 a + b] + l.
  // 64 bytes per tet (a cache line) instead of 576. Unchanged by a patch unless a node of the tet
  // had its rows rewritten.
  const std::array<int, 16>& tet_block_columns(TetId tet) const {
    return tet_block_columns_[static_cast<std::size_t>(tet)];
  }
  // Value-array index of the first entry of node `node`'s rows (= row_offsets()[3 node]).
  int node_offset(NodeId node) const { return row_offsets_[3 * static_cast<std::size_t>(node)]; }
  // Entries in each of the 3 rows of node `node`: 3 |N(node)|.
  int node_row_width(NodeId node) const {
    return row_offsets_[3 * static_cast<std::size_t>(node) + 1] - row_offsets_[3 * static_cast<std::size_t>(node)];
  }
  // Value-array index of the diagonal entry of `dof`.
  int diagonal_entry(int dof) const {
    return row_offsets_[static_cast<std::size_t>(dof)] + 3 * self_ranks_[static_cast<std::size_t>(dof / 3)] + dof % 3;
  }
  // The lower-triangle layout (SymmetricStorage::lower_triangle). As N(i) is sorted, the
  // neighbours below i come first in it, so row 3 i + k of the lower triangle is the prefix of
  // the full row: the 3 s_i columns of the nodes below i (s_i = rank of i in N(i)), then the
  // k + 1 columns 3 i .. 3 i + k of the diagonal block. The position of node b's columns within
  // the rows of node a (tet_block_columns) is therefore the same in both layouts for every
  // block at or below the diagonal. Node i's 3 rows (widths 3 s_i + 1, + 2, + 3) are contiguous.
  // Value-array index, in the lower-triangle layout, of the entry at `full_entry` (an index of
  // the full layout in row `row`, at or left of the diagonal).
  int lower_triangle_entry(int row, int full_entry) const {
    return lower_row_offsets_[static_cast<std::size_t>(row)] + full_entry - row_offsets_[static_cast<std::size_t>(row)];
  }
  // First entry of node `node`'s 3 rows in the lower-triangle layout.
  int lower_node_offset(NodeId node) const { return lower_row_offsets_[3 * static_cast<std::size_t>(node)]; }
  // 3 s_i: the entries of row 3 i + k left of the diagonal block (row widths 3 s_i + k + 1).
  int lower_block_width(NodeId node) const { return 3 * self_ranks_[static_cast<std::size_t>(node)]; }
  // The diagonal entry of `dof` in the lower-triangle layout (its row's last).
  int lower_diagonal_entry(int dof) const { return lower_row_offsets_[static_cast<std::size_t>(dof) + 1] - 1; }
  int diagonal_entry(int dof, SymmetricStorage storage) const {
    return storage == SymmetricStorage::full ? diagonal_entry(dof) : lower_diagonal_entry(dof);
  }
  const std::vector<int>& lower_row_offsets() const { return lower_row_offsets_; }
  // Writes the full matrix `full` (of make_matrix()) from its lower triangle `lower` (of
  // make_matrix(SymmetricStorage::lower_triangle)): A_ij = A_ji for j > i.
  void expand_lower_triangle(const SparseMatrix& lower, SparseMatrix& full) const;

  // Value-array index of entry (c, r) given that of entry (r, c).
  int transposed_entry(int entry) const {
    return node_offset(column_indices_[static_cast<std::size_t>(entry)] / 3) +
           local_transposed_[static_cast<std::size_t>(entry)];
  }

  const std::vector<int>& row_offsets() const { return row_offsets_; }
  const std::vector<int>& column_indices() const { return column_indices_; }

 private:
  // Layout: the rows of node i form one block of 3 rows of width w_i = 3 |N(i)| starting at
  // node_offset(i); entry (i, j, k, l) (row 3 i + k, column 3 j + l) sits at local index
  // k w_i + 3 rank(j in N(i)) + l within it.
  int local_entry(NodeId i, NodeId j, int k, int l) const;
  void index_tet(TetId tet, const TetNodes& nodes);
  // local_transposed_ of the entries of block i that pair it with node j.
  void set_local_transposes(NodeId i, NodeId j);
  static std::uint64_t next_pattern_id();
  void update_lower_row_offsets();

  int num_dofs_ = 0;
  std::vector<int> row_offsets_;     // num_dofs + 1
  std::vector<int> lower_row_offsets_;  // num_dofs + 1: row offsets of the lower-triangle layout
  std::vector<int> column_indices_;  // sorted within each row
  std::vector<int> local_transposed_;  // per entry: index of its transpose within its column node's block
  std::vector<int> self_ranks_;        // per node: rank of i in N(i)
  std::vector<std::array<int, 16>> tet_block_columns_;  // per tet slot
  std::vector<std::vector<NodeId>> neighbours_;  // per node: sorted N(i), i included
  std::vector<TetNodes> tet_nodes_;              // per tet slot (invalid nodes for never-live slots)
  std::vector<char> slot_indexed_;               // per tet slot: tet_block_columns_ holds its indices
  std::uint64_t pattern_id_ = 0;
  std::vector<int> spare_columns_, spare_transposed_;  // the previous layout, during a patch
};

}  // namespace softcut::fem
