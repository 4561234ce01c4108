#include "softcut/cutting/derived_nodes.h"

#include <algorithm>
#include <set>
#include <stdexcept>
#include <string>

namespace softcut::cutting {

DerivedNodes::Key DerivedNodes::key_of(const MeshPatternNode& node, std::span<const fem::NodeId> parents) {
  if (node.kind != PatternNodeKind::face_midpoint && node.kind != PatternNodeKind::centre)
    throw std::invalid_argument("DerivedNodes: only face midpoints and centres are derived");
  if (parents.size() < 2 || parents.size() > 3)
    throw std::invalid_argument("DerivedNodes: " + std::to_string(parents.size()) +
                                " parents (a derived node has 2 or 3)");
  Key key;
  key.kind = node.kind;
  if (node.kind == PatternNodeKind::face_midpoint)
    key.face = node.face;
  else
    key.tet = node.tet;
  std::copy(parents.begin(), parents.end(), key.parents.begin());
  std::sort(key.parents.begin(), key.parents.end());  // the padding sorts too: one key per set of parents
  return key;
}

fem::NodeId DerivedNodes::find(const MeshPatternNode& key, std::span<const fem::NodeId> parents) const {
  const auto found = node_of_.find(key_of(key, parents));
  return found == node_of_.end() ? fem::kInvalidNode : found->second;
}

CutNode DerivedNodes::placed(fem::NodeId node, const Derivation& derivation, const fem::TetMesh& mesh,
                             std::span<const fem::Vec3> current, fem::Vec3& rest_out,
                             fem::Vec3& current_out) const {
  CutNode record{node, derivation.kind, {fem::kInvalidNode, fem::kInvalidNode, fem::kInvalidNode},
                 {0.0, 0.0, 0.0}, derivation.side};
  const double weight = 1.0 / static_cast<double>(derivation.parents.size());
  rest_out = fem::Vec3::Zero();
  current_out = fem::Vec3::Zero();
  for (std::size_t k = 0; k < derivation.parents.size(); ++k) {
    const fem::NodeId parent = derivation.parents[k];
    record.parents[k] = parent;
    record.weights[k] = weight;
    rest_out += weight * mesh.rest_position(parent);
    current_out += weight * current[static_cast<std::size_t>(parent)];
  }
  return record;
}

void DerivedNodes::forget(fem::NodeId node) {
  const auto found = derivation_.find(node);
  if (found == derivation_.end()) return;
  for (fem::NodeId parent : found->second.parents)
    for (auto [at, end] = derived_from_.equal_range(parent); at != end;)
      at = at->second == node ? derived_from_.erase(at) : std::next(at);
  derivation_.erase(found);
}

void DerivedNodes::release_centres(const fem::TetNodes& tet) {
  fem::TetNodes sorted = tet;
  std::sort(sorted.begin(), sorted.end());
  const auto centres = centres_of_tet_.find(sorted);
  if (centres == centres_of_tet_.end()) return;
  for (const Key& key : centres->second) {
    const auto found = node_of_.find(key);
    if (found == node_of_.end()) continue;
    forget(found->second);
    spare_centres_[sorted].push_back(found->second);
    node_of_.erase(found);
  }
  centres_of_tet_.erase(centres);
}

fem::NodeId DerivedNodes::take_spare_centre(const fem::TetNodes& sorted_tet, const TopologyChange& change) {
  const auto spare = spare_centres_.find(sorted_tet);
  if (spare == spare_centres_.end()) return fem::kInvalidNode;
  std::vector<fem::NodeId>& nodes = spare->second;
  // Not one made in this change: a new node's parents must be older than it.
  const auto reusable = std::find_if(nodes.begin(), nodes.end(), [&](fem::NodeId node) {
    return std::none_of(change.new_nodes.begin(), change.new_nodes.end(),
                        [&](const CutNode& n) { return n.node == node; });
  });
  if (reusable == nodes.end()) return fem::kInvalidNode;
  const fem::NodeId node = *reusable;
  nodes.erase(reusable);
  if (nodes.empty()) spare_centres_.erase(spare);
  return node;
}

fem::NodeId DerivedNodes::make(const MeshPatternNode& node_key, std::span<const fem::NodeId> parents,
                               fem::TetMesh& mesh, TrackingGrid& grid, TopologyChange& change) {
  const Key key = key_of(node_key, parents);
  if (const auto found = node_of_.find(key); found != node_of_.end()) return found->second;
  const Derivation derivation{{parents.begin(), parents.end()}, key.kind, node_key.vertex};
  // A centre the tet had before (released): moved to its new parents' mean and listed as moved (a
  // moved node may name any existing node), instead of staying behind as a node no tet uses.
  fem::NodeId node = key.kind == PatternNodeKind::centre ? take_spare_centre(key.tet, change) : fem::kInvalidNode;
  if (node != fem::kInvalidNode) {
    derivation_.emplace(node, derivation);
    const CutNode record = place(node, mesh, grid);
    std::erase_if(change.moved_nodes, [&](const CutNode& n) { return n.node == node; });
    change.moved_nodes.push_back(record);
  } else {
    fem::Vec3 rest, current;
    CutNode record = placed(fem::kInvalidNode, derivation, mesh, grid.positions(), rest, current);
    node = record.node = mesh.add_node(rest);
    grid.add_node(current);
    change.new_nodes.push_back(record);
    derivation_.emplace(node, derivation);
  }
  node_of_.emplace(key, node);
  if (key.kind == PatternNodeKind::centre) centres_of_tet_[key.tet].push_back(key);
  for (fem::NodeId parent : parents) derived_from_.emplace(parent, node);
  return node;
}

void DerivedNodes::forget_all() {
  node_of_.clear();
  derivation_.clear();
  derived_from_.clear();
  centres_of_tet_.clear();
  spare_centres_.clear();
}

CutNode DerivedNodes::place(fem::NodeId node, fem::TetMesh& mesh, TrackingGrid& grid) const {
  fem::Vec3 rest, current;
  const CutNode record = placed(node, derivation_.at(node), mesh, grid.positions(), rest, current);
  if (mesh.rest_position(node) != rest) mesh.set_rest_position(node, rest);
  if (grid.positions()[static_cast<std::size_t>(node)] != current) grid.move_node(mesh, node, current);
  return record;
}

std::vector<fem::NodeId> DerivedNodes::follow(fem::NodeId parent, fem::TetMesh& mesh,
                                              TrackingGrid& grid) const {
  std::vector<fem::NodeId> moved;
  for (auto [at, end] = derived_from_.equal_range(parent); at != end; ++at) {
    place(at->second, mesh, grid);
    moved.push_back(at->second);
  }
  return moved;
}

std::span<const fem::NodeId> DerivedNodes::parents_of(fem::NodeId node) const {
  const auto found = derivation_.find(node);
  if (found == derivation_.end()) return {};
  return found->second.parents;
}

void DerivedNodes::follow_change(TopologyChange& change, fem::TetMesh& mesh, TrackingGrid& grid,
                                 bool record) const {
  if (derivation_.empty()) return;
  std::set<fem::NodeId> made, moved;
  for (const CutNode& n : change.new_nodes) made.insert(n.node);
  for (const CutNode& n : change.moved_nodes) moved.insert(n.node);
  std::set<fem::NodeId> followers;
  for (const auto* changed : {&made, &moved})
    for (fem::NodeId parent : *changed)
      for (auto [at, end] = derived_from_.equal_range(parent); at != end; ++at) followers.insert(at->second);
  for (fem::NodeId node : followers) {
    const CutNode entry = place(node, mesh, grid);
    bool parent_moves = false;
    for (fem::NodeId parent : derivation_.at(node).parents) parent_moves = parent_moves || moved.count(parent) > 0;
    if (record && (!made.count(node) || parent_moves)) {
      // After its parents' moves: an earlier entry (a centre moved to new parents) goes.
      std::erase_if(change.moved_nodes, [&](const CutNode& n) { return n.node == node; });
      change.moved_nodes.push_back(entry);
    }
  }
}

}  // namespace softcut::cutting
