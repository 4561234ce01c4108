#include "softcut/fem/topology_change.h"

#include <cmath>
#include <stdexcept>
#include <unordered_set>

namespace softcut::fem {

NodePlacement NodePlacement::copy_of(NodeId node, NodeId parent) {
  NodePlacement p;
  p.node = node;
  p.num_parents = 1;
  p.parents[0] = parent;
  p.weights[0] = 1.0;
  return p;
}

NodePlacement NodePlacement::on_edge(NodeId node, NodeId a, NodeId b, double t) {
  NodePlacement p;
  p.node = node;
  p.num_parents = 2;
  p.parents[0] = a;
  p.parents[1] = b;
  p.weights[0] = 1.0 - t;
  p.weights[1] = t;
  return p;
}

NodePlacement NodePlacement::in_face(NodeId node, NodeId a, NodeId b, NodeId c, const Vec3& weights) {
  NodePlacement p;
  p.node = node;
  p.num_parents = 3;
  p.parents = {a, b, c, kInvalidNode};
  p.weights = {weights.x(), weights.y(), weights.z(), 0.0};
  return p;
}

void TopologyChange::append(const TopologyChange& later) {
  if (later.first_new_node != first_new_node + static_cast<NodeId>(new_nodes.size()))
    throw std::invalid_argument("TopologyChange::append: the later change starts at node " +
                                std::to_string(later.first_new_node) + ", expected " +
                                std::to_string(first_new_node + static_cast<NodeId>(new_nodes.size())));
  new_nodes.insert(new_nodes.end(), later.new_nodes.begin(), later.new_nodes.end());
  moved_nodes.insert(moved_nodes.end(), later.moved_nodes.begin(), later.moved_nodes.end());
  // Net effect per slot. Removed: live before the first change and changed since, i.e. removed
  // by this change, or removed by the later one without having been added by this one. Added:
  // live after both and new, i.e. added by the later change, or added by this one and not
  // removed by the later one.
  const std::unordered_set<TetId> added_first(added_tets.begin(), added_tets.end());
  const std::unordered_set<TetId> removed_later(later.removed_tets.begin(), later.removed_tets.end());
  std::unordered_set<TetId> in_removed(removed_tets.begin(), removed_tets.end());
  for (TetId tet : later.removed_tets)
    if (!added_first.contains(tet) && in_removed.insert(tet).second) removed_tets.push_back(tet);
  std::vector<TetId> net_added;
  std::unordered_set<TetId> in_added;
  for (TetId tet : added_tets)
    if (!removed_later.contains(tet) && in_added.insert(tet).second) net_added.push_back(tet);
  for (TetId tet : later.added_tets)
    if (in_added.insert(tet).second) net_added.push_back(tet);
  added_tets = std::move(net_added);
}

void carry_node_vector(const TopologyChange& change, Eigen::VectorXd& values) {
  const Eigen::Index old_size = values.size();
  if (old_size != 3 * static_cast<Eigen::Index>(change.first_new_node))
    throw std::invalid_argument("carry_node_vector: " + std::to_string(old_size) + " values for " +
                                std::to_string(change.first_new_node) + " nodes before the change");
  values.conservativeResize(old_size + 3 * static_cast<Eigen::Index>(change.new_nodes.size()));
  const auto place = [&values](const NodePlacement& p) {
    Vec3 point = Vec3::Zero();
    for (int i = 0; i < p.num_parents; ++i) {
      const auto parent = static_cast<Eigen::Index>(p.parents[static_cast<std::size_t>(i)]);
      point += p.weights[static_cast<std::size_t>(i)] * values.segment<3>(3 * parent);
    }
    values.segment<3>(3 * static_cast<Eigen::Index>(p.node)) = point;
  };
  for (const NodePlacement& p : change.new_nodes) place(p);
  for (const NodePlacement& p : change.moved_nodes) place(p);
}

namespace {

// `parent_limit`: parents must have ids below it (the node's own id for a new node, the node
// count for a moved node).
void check_placement(const TetMesh& mesh, const NodePlacement& p, NodeId parent_limit, const char* what,
                     std::vector<std::string>& problems) {
  const std::string name = std::string(what) + " " + std::to_string(p.node);
  if (p.num_parents < 1 || p.num_parents > 4) {
    problems.push_back(name + " has " + std::to_string(p.num_parents) + " parents (1 to 4 allowed)");
    return;
  }
  double sum = 0.0;
  for (int i = 0; i < p.num_parents; ++i) {
    const NodeId parent = p.parents[static_cast<std::size_t>(i)];
    const double w = p.weights[static_cast<std::size_t>(i)];
    if (parent < 0 || parent >= parent_limit || static_cast<std::size_t>(parent) >= mesh.num_nodes())
      problems.push_back(name + ": parent " + std::to_string(parent) + " is not a node with id < " +
                         std::to_string(parent_limit));
    if (!std::isfinite(w)) problems.push_back(name + ": weight " + std::to_string(i) + " is not finite");
    sum += w;
  }
  // Weights are barycentric: they sum to one up to the rounding of a few additions.
  if (!(std::abs(sum - 1.0) <= 1e-12))
    problems.push_back(name + ": weights sum to " + std::to_string(sum) + ", not 1");
}

}  // namespace

std::vector<std::string> check_topology_change(const TetMesh& mesh, const TopologyChange& change) {
  std::vector<std::string> problems;
  const auto expected_nodes = static_cast<std::size_t>(change.first_new_node) + change.new_nodes.size();
  if (change.first_new_node < 0 || expected_nodes != mesh.num_nodes())
    problems.push_back("the change adds " + std::to_string(change.new_nodes.size()) + " nodes from id " +
                       std::to_string(change.first_new_node) + " but the mesh has " +
                       std::to_string(mesh.num_nodes()) + " nodes");
  for (std::size_t i = 0; i < change.new_nodes.size(); ++i) {
    const NodePlacement& p = change.new_nodes[i];
    if (p.node != change.first_new_node + static_cast<NodeId>(i))
      problems.push_back("new node " + std::to_string(i) + " has id " + std::to_string(p.node) + ", expected " +
                         std::to_string(change.first_new_node + static_cast<NodeId>(i)));
    check_placement(mesh, p, p.node, "new node", problems);
  }
  for (const NodePlacement& p : change.moved_nodes) {
    if (p.node < 0 || static_cast<std::size_t>(p.node) >= mesh.num_nodes())
      problems.push_back("moved node " + std::to_string(p.node) + " is not a node of the mesh");
    check_placement(mesh, p, static_cast<NodeId>(mesh.num_nodes()), "moved node", problems);
  }
  std::unordered_set<TetId> added;
  for (TetId tet : change.added_tets) {
    if (!added.insert(tet).second) problems.push_back("added tet " + std::to_string(tet) + " is listed twice");
    if (tet < 0 || static_cast<std::size_t>(tet) >= mesh.tet_slot_count() || !mesh.is_live(tet))
      problems.push_back("added tet " + std::to_string(tet) + " is not live in the mesh");
  }
  std::unordered_set<TetId> removed;
  for (TetId tet : change.removed_tets) {
    if (!removed.insert(tet).second) problems.push_back("removed tet " + std::to_string(tet) + " is listed twice");
    if (tet < 0 || static_cast<std::size_t>(tet) >= mesh.tet_slot_count())
      problems.push_back("removed tet " + std::to_string(tet) + " is not a slot of the mesh");
    else if (mesh.is_live(tet) && !added.contains(tet))
      problems.push_back("removed tet " + std::to_string(tet) + " is still live and was not re-added");
  }
  return problems;
}

}  // namespace softcut::fem
