#include "softcut/cutting/topology_change.h"

namespace softcut::cutting {
namespace {

fem::NodePlacement placement_of(const CutNode& node) {
  fem::NodePlacement p;
  p.node = node.node;
  for (std::size_t i = 0; i < 3; ++i) {
    if (node.parents[i] == fem::kInvalidNode) continue;
    p.parents[static_cast<std::size_t>(p.num_parents)] = node.parents[i];
    p.weights[static_cast<std::size_t>(p.num_parents)] = node.weights[i];
    ++p.num_parents;
  }
  return p;
}

}  // namespace

fem::TopologyChange to_fem_change(const TopologyChange& change, const fem::TetMesh& mesh) {
  fem::TopologyChange fem_change;
  fem_change.first_new_node = static_cast<fem::NodeId>(mesh.num_nodes() - change.new_nodes.size());
  fem_change.new_nodes.reserve(change.new_nodes.size());
  for (const CutNode& node : change.new_nodes) fem_change.new_nodes.push_back(placement_of(node));
  for (const CutNode& node : change.moved_nodes) fem_change.moved_nodes.push_back(placement_of(node));
  fem_change.removed_tets = change.removed_tets;
  fem_change.added_tets = change.added_tets;
  return fem_change;
}

}  // namespace softcut::cutting
