#include "softcut/fem/dirichlet_constraints.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace softcut::fem {
namespace {
constexpr int kFree = -2;
constexpr int kFixedAtRest = -1;
}  // namespace

std::vector<NodeId> nodes_in_box(const TetMesh& mesh, const Vec3& min_corner, const Vec3& max_corner) {
  std::vector<NodeId> nodes;
  for (std::size_t node = 0; node < mesh.num_nodes(); ++node) {
    const Vec3& p = mesh.rest_position(static_cast<NodeId>(node));
    if ((p.array() >= min_corner.array()).all() && (p.array() <= max_corner.array()).all())
      nodes.push_back(static_cast<NodeId>(node));
  }
  return nodes;
}

std::vector<NodeId> nodes_in_half_space(const TetMesh& mesh, const Vec3& point, const Vec3& normal) {
  if (!(normal.norm() > 0.0))
    throw std::invalid_argument("nodes_in_half_space: the normal must be non-zero");
  std::vector<NodeId> nodes;
  for (std::size_t node = 0; node < mesh.num_nodes(); ++node)
    if ((mesh.rest_position(static_cast<NodeId>(node)) - point).dot(normal) <= 0.0)
      nodes.push_back(static_cast<NodeId>(node));
  return nodes;
}

void DirichletConstraints::fix(const TetMesh& mesh, std::span<const NodeId> nodes) {
  set(mesh, nodes, kFixedAtRest);
}

void DirichletConstraints::prescribe(const TetMesh& mesh, std::span<const NodeId> nodes, Motion motion) {
  if (!motion) throw std::invalid_argument("DirichletConstraints::prescribe: empty motion");
  motions_.push_back(std::move(motion));
  set(mesh, nodes, static_cast<int>(motions_.size()) - 1);
}

void DirichletConstraints::set(const TetMesh& mesh, std::span<const NodeId> nodes, int motion_index) {
  for (NodeId node : nodes)
    if (node < 0 || static_cast<std::size_t>(node) >= mesh.num_nodes())
      throw std::invalid_argument("DirichletConstraints: node " + std::to_string(node) +
                                  " does not exist");
  grow_to(mesh.num_nodes());
  // Only newly constrained nodes join the sorted list: O(k log k + n_constrained), not O(nodes).
  std::vector<NodeId> joined;
  for (NodeId node : nodes) {
    int& motion = motion_of_node_[static_cast<std::size_t>(node)];
    if (motion == kFree) joined.push_back(node);
    motion = motion_index;
  }
  std::sort(joined.begin(), joined.end());
  joined.erase(std::unique(joined.begin(), joined.end()), joined.end());
  const auto middle = static_cast<std::ptrdiff_t>(constrained_nodes_.size());
  constrained_nodes_.insert(constrained_nodes_.end(), joined.begin(), joined.end());
  std::inplace_merge(constrained_nodes_.begin(), constrained_nodes_.begin() + middle, constrained_nodes_.end());
}

void DirichletConstraints::grow_to(std::size_t num_nodes) {
  if (num_nodes > motion_of_node_.size()) motion_of_node_.resize(num_nodes, kFree);
}

void DirichletConstraints::constrain_like(const TetMesh& mesh, NodeId node, NodeId model) {
  for (NodeId id : {node, model})
    if (id < 0 || static_cast<std::size_t>(id) >= mesh.num_nodes())
      throw std::invalid_argument("DirichletConstraints::constrain_like: node " + std::to_string(id) +
                                  " does not exist");
  const int motion = is_constrained(model) ? motion_of_node_[static_cast<std::size_t>(model)] : kFree;
  if (motion != kFree) {
    set(mesh, std::span<const NodeId>(&node, 1), motion);
    return;
  }
  grow_to(mesh.num_nodes());
  if (motion_of_node_[static_cast<std::size_t>(node)] == kFree) return;
  motion_of_node_[static_cast<std::size_t>(node)] = kFree;
  constrained_nodes_.erase(std::lower_bound(constrained_nodes_.begin(), constrained_nodes_.end(), node));
}

bool DirichletConstraints::is_constrained(NodeId node) const {
  return node >= 0 && static_cast<std::size_t>(node) < motion_of_node_.size() &&
         motion_of_node_[static_cast<std::size_t>(node)] != kFree;
}

std::vector<int> DirichletConstraints::constrained_dofs() const {
  std::vector<int> dofs;
  dofs.reserve(3 * constrained_nodes_.size());
  for (NodeId node : constrained_nodes_)
    for (int k = 0; k < 3; ++k) dofs.push_back(3 * node + k);
  return dofs;
}

Vec3 DirichletConstraints::target_position(const TetMesh& mesh, NodeId node, double time) const {
  if (!is_constrained(node))
    throw std::invalid_argument("DirichletConstraints::target_position: node " +
                                std::to_string(node) + " is not constrained");
  const int motion = motion_of_node_[static_cast<std::size_t>(node)];
  const Vec3& rest = mesh.rest_position(node);
  return motion == kFixedAtRest ? rest : motions_[static_cast<std::size_t>(motion)](rest, time);
}

void DirichletConstraints::apply_positions(const TetMesh& mesh, double time,
                                           Eigen::VectorXd& positions) const {
  for (NodeId node : constrained_nodes_)
    positions.segment<3>(3 * static_cast<Eigen::Index>(node)) = target_position(mesh, node, time);
}

}  // namespace softcut::fem
