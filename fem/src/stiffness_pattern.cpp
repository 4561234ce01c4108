#include "softcut/fem/stiffness_pattern.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace softcut::fem {

StiffnessPattern::StiffnessPattern(const TetMesh& mesh) {
  const std::size_t num_nodes = mesh.num_nodes();
  if (3 * num_nodes > static_cast<std::size_t>(std::numeric_limits<int>::max() / 4))
    throw std::invalid_argument("StiffnessPattern: too many nodes for int indices");
  num_dofs_ = static_cast<int>(3 * num_nodes);

  // Sorted node neighbourhoods (including the node itself).
  std::vector<std::vector<NodeId>> neighbours(num_nodes);
  for (std::size_t node = 0; node < num_nodes; ++node)
    neighbours[node].push_back(static_cast<NodeId>(node));
  mesh.for_each_tet([&](TetId, const TetNodes& nodes) {
    for (NodeId a : nodes)
      for (NodeId b : nodes)
        if (a != b) neighbours[static_cast<std::size_t>(a)].push_back(b);
  });
  std::size_t total_entries = 0;
  for (auto& list : neighbours) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    total_entries += 9 * list.size();
  }
  if (total_entries > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::invalid_argument("StiffnessPattern: too many entries for int indices");

  row_offsets_.resize(static_cast<std::size_t>(num_dofs_) + 1);
  column_indices_.resize(total_entries);
  diagonal_entries_.resize(static_cast<std::size_t>(num_dofs_));
  int offset = 0;
  for (std::size_t node = 0; node < num_nodes; ++node) {
    const auto& list = neighbours[node];
    for (int k = 0; k < 3; ++k) {
      const std::size_t row = 3 * node + static_cast<std::size_t>(k);
      row_offsets_[row] = offset;
      for (NodeId other : list) {
        if (other == static_cast<NodeId>(node)) diagonal_entries_[row] = offset + k;
        for (int l = 0; l < 3; ++l) column_indices_[static_cast<std::size_t>(offset++)] = 3 * other + l;
      }
    }
  }
  row_offsets_.back() = offset;

  // Value index of block (i, j), coordinate (k, l): row_offsets[3 i + k] + 3 * rank(j in N(i)) + l.
  const auto entry_of = [&](NodeId i, NodeId j, int k, int l) {
    const auto& list = neighbours[static_cast<std::size_t>(i)];
    const auto rank = std::lower_bound(list.begin(), list.end(), j) - list.begin();
    return row_offsets_[static_cast<std::size_t>(3 * i + k)] + 3 * static_cast<int>(rank) + l;
  };

  transposed_entries_.resize(total_entries);
  for (std::size_t node = 0; node < num_nodes; ++node) {
    const auto i = static_cast<NodeId>(node);
    for (NodeId j : neighbours[node])
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l)
          transposed_entries_[static_cast<std::size_t>(entry_of(i, j, k, l))] = entry_of(j, i, l, k);
  }

  tet_entries_.resize(mesh.tet_slot_count());
  mesh.for_each_tet([&](TetId tet, const TetNodes& nodes) {
    auto& entries = tet_entries_[static_cast<std::size_t>(tet)];
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b)
        for (int k = 0; k < 3; ++k)
          for (int l = 0; l < 3; ++l)
            entries[static_cast<std::size_t>((3 * b + l) * 12 + 3 * a + k)] =
                entry_of(nodes[a], nodes[b], k, l);
  });
}

SparseMatrix StiffnessPattern::make_matrix() const {
  SparseMatrix matrix(num_dofs_, num_dofs_);
  matrix.resizeNonZeros(num_entries());
  std::copy(row_offsets_.begin(), row_offsets_.end(), matrix.outerIndexPtr());
  std::copy(column_indices_.begin(), column_indices_.end(), matrix.innerIndexPtr());
  std::fill(matrix.valuePtr(), matrix.valuePtr() + num_entries(), 0.0);
  return matrix;
}

}  // namespace softcut::fem
