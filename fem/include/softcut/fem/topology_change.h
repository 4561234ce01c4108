#pragma once
// TopologyChange: what one cutting step did to a TetMesh, in the terms the FEM needs to update
// only the altered region (DESIGN.md, "One time step" and "Local update after a cut").
//
// It lives beside the mesh, not in cutting/, because both sides speak it: the cutter fills it
// while it edits the mesh, and the FEM consumes it without knowing anything of the cutter
// (fem knows nothing of cutting; coupling passes one to the other).
//
// Contract, when the FEM receives a change:
//  - The mesh already holds the edit: removed tets are dead slots, added tets are live, new nodes
//    exist with their rest positions set, moved nodes have their new rest positions.
//  - New nodes are exactly the ids [first_new_node, mesh.num_nodes()) in increasing order, each
//    placed by a NodePlacement whose parents have smaller ids than the node itself. The FEM
//    gives them current positions and velocities in id order, x = sum_i w_i x(parent_i) and
//    v = sum_i w_i v(parent_i), so a parent is always known before its child. The cutter computes
//    cuts in the deformed shape and uses the same weights on the rest positions, so rest and
//    current shapes agree.
//  - Then moved nodes (snapping), in list order: each keeps its id and takes the place given by
//    its NodePlacement (usually over itself and the other end of an edge), from the values at
//    that moment. Every live tet that uses a moved node needs its rest data recomputed.
//  - A tet whose nodes change (re-pointed to a duplicated node) is a removal plus an addition.
//    A slot may be removed and reused within one change: it is then in both lists.

#include <array>
#include <string>
#include <vector>

#include "softcut/fem/tet_mesh.h"

namespace softcut::fem {

// A point given by barycentric weights over up to four parent nodes: 1 parent for a duplicate of
// a node, 2 for a point on an edge, 3 for a point in a face, 4 inside a tet.
struct NodePlacement {
  NodeId node = kInvalidNode;
  int num_parents = 0;
  std::array<NodeId, 4> parents{kInvalidNode, kInvalidNode, kInvalidNode, kInvalidNode};
  std::array<double, 4> weights{0.0, 0.0, 0.0, 0.0};

  static NodePlacement copy_of(NodeId node, NodeId parent);
  static NodePlacement on_edge(NodeId node, NodeId a, NodeId b, double t);  // (1 - t) a + t b
  static NodePlacement in_face(NodeId node, NodeId a, NodeId b, NodeId c, const Vec3& weights);

  // sum_i w_i values[parent_i], for any per-node array of Vec3 (rest, current, velocity).
  template <class PerNode>
  Vec3 interpolate(const PerNode& values) const {
    Vec3 point = Vec3::Zero();
    for (int i = 0; i < num_parents; ++i) point += weights[static_cast<std::size_t>(i)] * values[parents[static_cast<std::size_t>(i)]];
    return point;
  }
};

struct TopologyChange {
  NodeId first_new_node = 0;            // mesh.num_nodes() before the change
  std::vector<NodePlacement> new_nodes;  // ids first_new_node, first_new_node + 1, ...
  std::vector<NodePlacement> moved_nodes;
  std::vector<TetId> removed_tets;
  std::vector<TetId> added_tets;

  bool empty() const {
    return new_nodes.empty() && moved_nodes.empty() && removed_tets.empty() && added_tets.empty();
  }
  // Appends `later` (a change applied after this one) so that the two read as one change: its
  // lists then give the net effect on each tet slot (a tet added and removed again within the
  // pair is in neither list, unless its slot held an older tet). Moved nodes are listed in order;
  // they apply in order. Throws std::invalid_argument if later.first_new_node
  // does not follow this change's new nodes.
  void append(const TopologyChange& later);
};

// Carries a per-node field of 3-vectors across the change, as the contract says: `values` is
// node-major (entry 3 i + k is coordinate k of node i) over the nodes before the change; it is
// resized to the nodes after it, new nodes get their parents' weighted values in id order, then
// moved nodes take theirs. Used on positions and velocities alike.
void carry_node_vector(const TopologyChange& change, Eigen::VectorXd& values);

// Every way `change` breaks the contract above against `mesh` (the mesh after the change): new
// node ids not consecutive from first_new_node to num_nodes(), a parent whose id is not smaller
// than its node's (for a moved node: not an existing node), weights that do not sum to 1 (to 1e-12) or are not finite, a removed tet that
// is still live without being re-added, an added tet that is not live, a duplicate in a list.
// Empty when the change is consistent. Each message names the ids.
std::vector<std::string> check_topology_change(const TetMesh& mesh, const TopologyChange& change);

}  // namespace softcut::fem
