#include "softcut/fem/edge_bisection.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace softcut::fem {

TopologyChange bisect_edge(TetMesh& mesh, const EdgeKey& edge, double t) {
  if (!(t > 0.0 && t < 1.0)) throw std::invalid_argument("bisect_edge: t must be in (0, 1), got " + std::to_string(t));
  const std::vector<TetId> around = mesh.tets_of_edge(edge);
  const NodeId a = edge.nodes[0], b = edge.nodes[1];
  if (around.empty())
    throw std::invalid_argument("bisect_edge: no live tet has edge (" + std::to_string(a) + ", " + std::to_string(b) + ")");
  TopologyChange change;
  change.first_new_node = static_cast<NodeId>(mesh.num_nodes());
  const NodeId middle = mesh.add_node((1.0 - t) * mesh.rest_position(a) + t * mesh.rest_position(b));
  change.new_nodes.push_back(NodePlacement::on_edge(middle, a, b, t));
  std::vector<TetNodes> parents;
  for (TetId tet : around) {
    parents.push_back(mesh.tet(tet));
    mesh.remove_tet(tet);
    change.removed_tets.push_back(tet);
  }
  for (const TetNodes& nodes : parents) {
    TetNodes toward_a = nodes, toward_b = nodes;
    std::replace(toward_a.begin(), toward_a.end(), b, middle);
    std::replace(toward_b.begin(), toward_b.end(), a, middle);
    change.added_tets.push_back(mesh.add_tet(toward_a));
    change.added_tets.push_back(mesh.add_tet(toward_b));
  }
  return change;
}

}  // namespace softcut::fem
