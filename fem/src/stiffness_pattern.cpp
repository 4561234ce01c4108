#include "softcut/fem/stiffness_pattern.h"

#include <algorithm>
#include <atomic>
#include <limits>
#include <stdexcept>
#include <string>

namespace softcut::fem {
namespace {

// N(node): the node itself and every node sharing a live tet with it, sorted.
std::vector<NodeId> neighbourhood(const TetMesh& mesh, NodeId node) {
  std::vector<NodeId> list{node};
  for (TetId tet : mesh.tets_of_node(node))
    for (NodeId other : mesh.tet(tet))
      if (other != node) list.push_back(other);
  std::sort(list.begin(), list.end());
  list.erase(std::unique(list.begin(), list.end()), list.end());
  return list;
}

int rank_in(const std::vector<NodeId>& list, NodeId node) {
  return static_cast<int>(std::lower_bound(list.begin(), list.end(), node) - list.begin());
}

void check_sizes(std::size_t num_nodes, std::size_t total_entries) {
  if (3 * num_nodes > static_cast<std::size_t>(std::numeric_limits<int>::max() / 4))
    throw std::invalid_argument("StiffnessPattern: too many nodes for int indices");
  if (total_entries > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::invalid_argument("StiffnessPattern: too many entries for int indices");
}

constexpr TetNodes kNoNodes{kInvalidNode, kInvalidNode, kInvalidNode, kInvalidNode};

// Per-slot and per-entry arrays keep a quarter of spare capacity: a cut appends slots and entries,
// and re-allocating (and faulting in) all of them would cost more than the whole local update.
template <class T>
void grow_with_headroom(std::vector<T>& values, std::size_t size, const T& value = T{}) {
  if (size > values.capacity()) values.reserve(size + size / 4 + 64);
  if (size > values.size()) values.resize(size, value);
}

}  // namespace

std::uint64_t StiffnessPattern::next_pattern_id() {
  static std::atomic<std::uint64_t> counter{0};
  return ++counter;
}

StiffnessPattern::StiffnessPattern(const TetMesh& mesh) : pattern_id_(next_pattern_id()) {
  const std::size_t num_nodes = mesh.num_nodes();
  check_sizes(num_nodes, 0);
  num_dofs_ = static_cast<int>(3 * num_nodes);

  // Sorted node neighbourhoods (including the node itself).
  neighbours_.assign(num_nodes, {});
  for (std::size_t node = 0; node < num_nodes; ++node) neighbours_[node].push_back(static_cast<NodeId>(node));
  mesh.for_each_tet([&](TetId, const TetNodes& nodes) {
    for (NodeId a : nodes)
      for (NodeId b : nodes)
        if (a != b) neighbours_[static_cast<std::size_t>(a)].push_back(b);
  });
  std::size_t total_entries = 0;
  for (auto& list : neighbours_) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    total_entries += 9 * list.size();
  }
  check_sizes(num_nodes, total_entries);

  row_offsets_.resize(static_cast<std::size_t>(num_dofs_) + 1);
  grow_with_headroom(column_indices_, total_entries);
  grow_with_headroom(local_transposed_, total_entries);
  self_ranks_.resize(num_nodes);
  int offset = 0;
  for (std::size_t node = 0; node < num_nodes; ++node) {
    const auto& list = neighbours_[node];
    self_ranks_[node] = rank_in(list, static_cast<NodeId>(node));
    for (int k = 0; k < 3; ++k) {
      row_offsets_[3 * node + static_cast<std::size_t>(k)] = offset;
      for (NodeId other : list)
        for (int l = 0; l < 3; ++l) column_indices_[static_cast<std::size_t>(offset++)] = 3 * other + l;
    }
  }
  row_offsets_.back() = offset;
  for (std::size_t node = 0; node < num_nodes; ++node)
    for (NodeId other : neighbours_[node]) set_local_transposes(static_cast<NodeId>(node), other);

  grow_with_headroom(tet_block_columns_, mesh.tet_slot_count());
  grow_with_headroom(tet_nodes_, mesh.tet_slot_count(), kNoNodes);
  grow_with_headroom(slot_indexed_, mesh.tet_slot_count(), char{0});
  mesh.for_each_tet([&](TetId tet, const TetNodes& nodes) { index_tet(tet, nodes); });
  update_lower_row_offsets();
}

void StiffnessPattern::update_lower_row_offsets() {
  lower_row_offsets_.resize(static_cast<std::size_t>(num_dofs_) + 1);
  int offset = 0;
  for (int row = 0; row < num_dofs_; ++row) {
    lower_row_offsets_[static_cast<std::size_t>(row)] = offset;
    offset += diagonal_entry(row) - row_offsets_[static_cast<std::size_t>(row)] + 1;
  }
  lower_row_offsets_.back() = offset;
}

int StiffnessPattern::local_entry(NodeId i, NodeId j, int k, int l) const {
  const auto& list = neighbours_[static_cast<std::size_t>(i)];
  return k * 3 * static_cast<int>(list.size()) + 3 * rank_in(list, j) + l;
}

void StiffnessPattern::set_local_transposes(NodeId i, NodeId j) {
  const int begin = node_offset(i);
  for (int k = 0; k < 3; ++k)
    for (int l = 0; l < 3; ++l)
      local_transposed_[static_cast<std::size_t>(begin + local_entry(i, j, k, l))] = local_entry(j, i, l, k);
}

void StiffnessPattern::index_tet(TetId tet, const TetNodes& nodes) {
  const auto slot = static_cast<std::size_t>(tet);
  auto& columns = tet_block_columns_[slot];
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b)
      columns[static_cast<std::size_t>(4 * a + b)] = local_entry(nodes[a], nodes[b], 0, 0);
  tet_nodes_[slot] = nodes;
  slot_indexed_[slot] = 1;
}

std::array<int, 144> StiffnessPattern::tet_entries(TetId tet) const {
  std::array<int, 144> entries{};
  const auto& columns = tet_block_columns_[static_cast<std::size_t>(tet)];
  const TetNodes& nodes = tet_nodes_[static_cast<std::size_t>(tet)];
  for (int a = 0; a < 4; ++a) {
    const int offset = node_offset(nodes[a]);
    const int width = node_row_width(nodes[a]);
    for (int b = 0; b < 4; ++b)
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l)
          entries[static_cast<std::size_t>((3 * b + l) * 12 + 3 * a + k)] =
              offset + k * width + columns[static_cast<std::size_t>(4 * a + b)] + l;
  }
  return entries;
}

PatternPatch StiffnessPattern::patch(const TetMesh& mesh, std::span<const TetId> removed_tets,
                                     std::span<const TetId> added_tets) {
  const std::size_t old_nodes = neighbours_.size();
  const std::size_t num_nodes = mesh.num_nodes();
  if (num_nodes < old_nodes)
    throw std::invalid_argument("StiffnessPattern::patch: the mesh has " + std::to_string(num_nodes) +
                                " nodes, fewer than the pattern's " + std::to_string(old_nodes));
  check_sizes(num_nodes, 0);
  for (TetId tet : removed_tets)
    if (tet < 0 || static_cast<std::size_t>(tet) >= slot_indexed_.size() ||
        !slot_indexed_[static_cast<std::size_t>(tet)])
      throw std::invalid_argument("StiffnessPattern::patch: removed tet " + std::to_string(tet) +
                                  " was not live when the pattern was last updated");
  for (TetId tet : added_tets)
    if (tet < 0 || static_cast<std::size_t>(tet) >= mesh.tet_slot_count() || !mesh.is_live(tet))
      throw std::invalid_argument("StiffnessPattern::patch: added tet " + std::to_string(tet) +
                                  " is not live in the mesh");

  // Touched nodes: those of removed tets (as the pattern saw them), of added tets, and new nodes.
  std::vector<NodeId> touched_nodes;
  for (TetId tet : removed_tets)
    for (NodeId node : tet_nodes_[static_cast<std::size_t>(tet)]) touched_nodes.push_back(node);
  for (TetId tet : added_tets)
    for (NodeId node : mesh.tet(tet)) touched_nodes.push_back(node);
  for (std::size_t node = old_nodes; node < num_nodes; ++node) touched_nodes.push_back(static_cast<NodeId>(node));
  std::sort(touched_nodes.begin(), touched_nodes.end());
  touched_nodes.erase(std::unique(touched_nodes.begin(), touched_nodes.end()), touched_nodes.end());

  PatternPatch result;
  std::vector<std::vector<NodeId>> new_lists;
  for (NodeId node : touched_nodes) {
    std::vector<NodeId> list = neighbourhood(mesh, node);
    if (static_cast<std::size_t>(node) >= old_nodes || list != neighbours_[static_cast<std::size_t>(node)]) {
      result.rewritten_nodes.push_back(node);
      new_lists.push_back(std::move(list));
    }
  }

  // Slot bookkeeping: removed slots are forgotten, then added ones indexed (a re-used slot is in
  // both lists).
  const std::size_t slots = std::max(mesh.tet_slot_count(), tet_block_columns_.size());
  grow_with_headroom(tet_block_columns_, slots);
  grow_with_headroom(tet_nodes_, slots, kNoNodes);
  grow_with_headroom(slot_indexed_, slots, char{0});
  for (TetId tet : removed_tets) slot_indexed_[static_cast<std::size_t>(tet)] = 0;

  result.pattern_changed = !result.rewritten_nodes.empty();
  if (!result.pattern_changed) {
    // Same rows: the added tets connect nodes that were already neighbours.
    for (TetId tet : added_tets) index_tet(tet, mesh.tet(tet));
    result.tets_reindexed = added_tets.size();
    return result;
  }

  // New layout: node blocks in id order. Unchanged blocks keep their content and move.
  result.node_rewritten.assign(num_nodes, 0);
  for (NodeId node : result.rewritten_nodes) result.node_rewritten[static_cast<std::size_t>(node)] = 1;
  result.old_node_offsets.resize(old_nodes);
  for (std::size_t node = 0; node < old_nodes; ++node) result.old_node_offsets[node] = row_offsets_[3 * node];
  neighbours_.resize(num_nodes);
  for (std::size_t r = 0; r < new_lists.size(); ++r)
    neighbours_[static_cast<std::size_t>(result.rewritten_nodes[r])] = std::move(new_lists[r]);
  std::size_t total_entries = 0;
  result.new_node_offsets.resize(num_nodes);
  for (std::size_t node = 0; node < num_nodes; ++node) {
    check_sizes(num_nodes, total_entries);
    result.new_node_offsets[node] = static_cast<int>(total_entries);
    total_entries += 9 * neighbours_[node].size();
  }
  check_sizes(num_nodes, total_entries);

  // The old arrays go to the spare buffers (whose capacity a previous patch left) and are read
  // from there.
  std::swap(column_indices_, spare_columns_);
  std::swap(local_transposed_, spare_transposed_);
  const std::vector<int>& old_columns = spare_columns_;
  const std::vector<int>& old_transposed = spare_transposed_;
  num_dofs_ = static_cast<int>(3 * num_nodes);
  row_offsets_.resize(static_cast<std::size_t>(num_dofs_) + 1);
  column_indices_.resize(0);
  local_transposed_.resize(0);
  grow_with_headroom(column_indices_, total_entries);  // every entry is written below
  grow_with_headroom(local_transposed_, total_entries);
  self_ranks_.resize(num_nodes);
  for (std::size_t node = 0; node < num_nodes; ++node) {
    const int width = 3 * static_cast<int>(neighbours_[node].size());
    for (int k = 0; k < 3; ++k) row_offsets_[3 * node + static_cast<std::size_t>(k)] = result.new_node_offsets[node] + k * width;
  }
  row_offsets_.back() = static_cast<int>(total_entries);

  for (std::size_t node = 0; node < num_nodes; ++node) {
    const std::size_t block = 9 * neighbours_[node].size();
    const auto begin = static_cast<std::ptrdiff_t>(result.new_node_offsets[node]);
    if (!result.node_rewritten[node]) {
      const auto old_begin = static_cast<std::ptrdiff_t>(result.old_node_offsets[node]);
      const auto old_end = old_begin + static_cast<std::ptrdiff_t>(block);
      std::copy(old_columns.begin() + old_begin, old_columns.begin() + old_end, column_indices_.begin() + begin);
      std::copy(old_transposed.begin() + old_begin, old_transposed.begin() + old_end, local_transposed_.begin() + begin);
      continue;
    }
    const auto& list = neighbours_[node];
    self_ranks_[node] = rank_in(list, static_cast<NodeId>(node));
    auto entry = static_cast<std::size_t>(begin);
    for (int k = 0; k < 3; ++k)
      for (NodeId other : list)
        for (int l = 0; l < 3; ++l) column_indices_[entry++] = 3 * other + l;
  }
  // Transposes: every pair (i, j) with i or j rewritten. The blocks of unchanged i with unchanged
  // j were copied: both neighbour lists, hence both local indices, are as before.
  for (NodeId node : result.rewritten_nodes)
    for (NodeId other : neighbours_[static_cast<std::size_t>(node)]) {
      set_local_transposes(node, other);
      if (!result.node_rewritten[static_cast<std::size_t>(other)]) set_local_transposes(other, node);
    }

  // Tets with a rewritten node (all live, found through the mesh) are indexed anew, added ones
  // included; the others keep their block-relative indices.
  std::vector<TetId> reindexed(added_tets.begin(), added_tets.end());
  for (NodeId node : result.rewritten_nodes)
    for (TetId tet : mesh.tets_of_node(node)) reindexed.push_back(tet);
  std::sort(reindexed.begin(), reindexed.end());
  reindexed.erase(std::unique(reindexed.begin(), reindexed.end()), reindexed.end());
  for (TetId tet : reindexed) index_tet(tet, mesh.tet(tet));
  result.tets_reindexed = reindexed.size();
  update_lower_row_offsets();
  pattern_id_ = next_pattern_id();
  return result;
}

void StiffnessPattern::relocate_values(const PatternPatch& patch, const double* old_values,
                                       double* new_values) const {
  if (!patch.pattern_changed) {
    std::copy(old_values, old_values + num_entries(), new_values);
    return;
  }
  for (std::size_t node = 0; node < neighbours_.size(); ++node) {
    const std::size_t block = 9 * neighbours_[node].size();
    double* target = new_values + patch.new_node_offsets[node];
    if (patch.node_rewritten[node])
      std::fill(target, target + block, 0.0);
    else
      std::copy(old_values + patch.old_node_offsets[node], old_values + patch.old_node_offsets[node] + block, target);
  }
}

SparseMatrix StiffnessPattern::make_matrix() const {
  SparseMatrix matrix(num_dofs_, num_dofs_);
  matrix.resizeNonZeros(num_entries());
  std::copy(row_offsets_.begin(), row_offsets_.end(), matrix.outerIndexPtr());
  std::copy(column_indices_.begin(), column_indices_.end(), matrix.innerIndexPtr());
  std::fill(matrix.valuePtr(), matrix.valuePtr() + num_entries(), 0.0);
  return matrix;
}

SparseMatrix StiffnessPattern::make_matrix(SymmetricStorage storage) const {
  if (storage == SymmetricStorage::full) return make_matrix();
  const int entries = num_entries(storage);
  SparseMatrix matrix(num_dofs_, num_dofs_);
  matrix.resizeNonZeros(entries);
  std::copy(lower_row_offsets_.begin(), lower_row_offsets_.end(), matrix.outerIndexPtr());
  int* columns = matrix.innerIndexPtr();
  for (int row = 0; row < num_dofs_; ++row)
    std::copy(column_indices_.begin() + row_offsets_[static_cast<std::size_t>(row)],
              column_indices_.begin() + diagonal_entry(row) + 1,
              columns + lower_row_offsets_[static_cast<std::size_t>(row)]);
  std::fill(matrix.valuePtr(), matrix.valuePtr() + entries, 0.0);
  return matrix;
}

void StiffnessPattern::expand_lower_triangle(const SparseMatrix& lower, SparseMatrix& full) const {
  if (lower.nonZeros() != num_entries(SymmetricStorage::lower_triangle) || lower.rows() != num_dofs_ ||
      full.nonZeros() != num_entries() || full.rows() != num_dofs_)
    throw std::invalid_argument("StiffnessPattern::expand_lower_triangle: the matrices do not have the pattern");
  const double* from = lower.valuePtr();
  double* to = full.valuePtr();
  for (int row = 0; row < num_dofs_; ++row) {
    const int diagonal = diagonal_entry(row);
    for (int e = row_offsets_[static_cast<std::size_t>(row)]; e <= diagonal; ++e) to[e] = from[lower_triangle_entry(row, e)];
    for (int e = diagonal + 1; e < row_offsets_[static_cast<std::size_t>(row) + 1]; ++e)
      to[e] = from[lower_triangle_entry(column_indices_[static_cast<std::size_t>(e)], transposed_entry(e))];
  }
}

}  // namespace softcut::fem
