#pragma once
// What one cutting step did to the mesh, for the FEM to update locally (DESIGN.md, "One time
// step"): removed and added tets, new nodes with the parents and weights that place them (in the
// rest configuration, and to interpolate current positions and velocities), and nodes whose rest
// position moved (temporary front nodes following the blade), with their new weights.
//
// The FEM reads the same record as fem::TopologyChange (fem/topology_change.h), which knows
// nothing of the cutter: to_fem_change() drops the cutter's own details (node kinds, sides).

#include <array>
#include <vector>

#include "softcut/cutting/pattern_node.h"
#include "softcut/fem/mesh_keys.h"
#include "softcut/fem/tet_mesh.h"
#include "softcut/fem/topology_change.h"

namespace softcut::cutting {

// A node created by a cut, at sum_k weights[k] * position(parents[k]):
//   edge point copy: parents = the edge's two nodes (third kInvalidNode, weight 0), `side` the
//                    end whose side of the cut the copy is on;
//   face point:      parents = the face's three nodes (barycentric weights), side kInvalidNode;
//   face midpoint,   (symmetric subdivision, derived_nodes.h) parents = the 2 or 3 nodes it is
//   centre:          the mean of (edge-point copies or front nodes), equal weights; side = the
//                    vertex naming its side of the cut, or kInvalidNode for a joined centre
//                    (informative only: a node two sides share over the same parents names
//                    the side that made it).
struct CutNode {
  fem::NodeId node = fem::kInvalidNode;
  PatternNodeKind kind = PatternNodeKind::edge_point;
  std::array<fem::NodeId, 3> parents{fem::kInvalidNode, fem::kInvalidNode, fem::kInvalidNode};
  std::array<double, 3> weights{0.0, 0.0, 0.0};
  fem::NodeId side = fem::kInvalidNode;
};

struct TopologyChange {
  std::vector<fem::TetId> removed_tets;  // ids freed this step (a later add may reuse an id)
  std::vector<fem::TetId> added_tets;
  std::vector<CutNode> new_nodes;
  // Nodes whose rest position changed (the tets around them need new rest data), each with its
  // new place over the same kind of parents (a front point: the face's three nodes).
  std::vector<CutNode> moved_nodes;
};

// The FEM's view of `change`, made on `mesh` after the change: new nodes are
// [mesh.num_nodes() - change.new_nodes.size(), mesh.num_nodes()).
fem::TopologyChange to_fem_change(const TopologyChange& change, const fem::TetMesh& mesh);

}  // namespace softcut::cutting
