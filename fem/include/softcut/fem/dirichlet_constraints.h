#pragma once
// Dirichlet constraints: nodes whose positions are prescribed (fixed at rest, or moving), chosen
// by node selections on the rest configuration.

#include <functional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "softcut/fem/tet_mesh.h"

namespace softcut::fem {

// ---- Node selections (on rest positions) ----
// Nodes with min <= X <= max componentwise (closed box).
std::vector<NodeId> nodes_in_box(const TetMesh& mesh, const Vec3& min_corner, const Vec3& max_corner);
// Nodes with (X - point) . normal <= 0, i.e. behind the plane (normal need not be unit).
std::vector<NodeId> nodes_in_half_space(const TetMesh& mesh, const Vec3& point, const Vec3& normal);

class DirichletConstraints {
 public:
  // Position of a constrained node at time t, given its rest position.
  using Motion = std::function<Vec3(const Vec3& rest_position, double time)>;

  // Holds `nodes` at their rest positions. Throws std::invalid_argument for an unknown node id.
  void fix(const TetMesh& mesh, std::span<const NodeId> nodes);
  // Prescribes `motion` for `nodes` (a later call for the same node replaces the earlier one).
  void prescribe(const TetMesh& mesh, std::span<const NodeId> nodes, Motion motion);

  // After a cut added nodes: makes room for `num_nodes` nodes (new ones free). Never shrinks.
  void grow_to(std::size_t num_nodes);
  // Gives `node` the constraint of `model` (fixed at rest, or the same prescribed motion, which
  // then follows from the node's own rest position), or frees it if `model` is free. Used for new
  // nodes of a cut inside a constrained region. Throws std::invalid_argument for unknown ids.
  void constrain_like(const TetMesh& mesh, NodeId node, NodeId model);

  bool empty() const { return constrained_nodes_.empty(); }
  bool is_constrained(NodeId node) const;
  // Constrained node ids in increasing order.
  const std::vector<NodeId>& constrained_nodes() const { return constrained_nodes_; }
  // Their dofs (3 per node) in increasing order.
  std::vector<int> constrained_dofs() const;

  // Prescribed position of a constrained node at time t.
  Vec3 target_position(const TetMesh& mesh, NodeId node, double time) const;
  // Writes the prescribed positions of all constrained nodes at time t into `positions`.
  void apply_positions(const TetMesh& mesh, double time, Eigen::VectorXd& positions) const;

 private:
  void set(const TetMesh& mesh, std::span<const NodeId> nodes, int motion_index);

  std::vector<Motion> motions_;          // index 0..: prescribed motions; -1 = fixed at rest
  std::vector<int> motion_of_node_;      // per node id: -2 free, -1 fixed at rest, k >= 0 motions_[k]
  std::vector<NodeId> constrained_nodes_;
};

}  // namespace softcut::fem
