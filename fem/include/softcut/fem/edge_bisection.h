#pragma once
// Conforming edge bisection: the smallest mesh edit that adds a node, used to exercise and
// benchmark everything that reacts to a TopologyChange (the FEM's local update, the
// co-simulation) without a cutter.

#include "softcut/fem/tet_mesh.h"
#include "softcut/fem/topology_change.h"

namespace softcut::fem {

// Splits `edge` at (1 - t) a + t b (a, b = edge.nodes) in every tet around it: one new node, each
// tet around the edge replaced by its two halves. Replacing one end of the edge by a point
// strictly between the ends keeps every child positively oriented, and the mesh stays
// conforming. Returns the TopologyChange (it satisfies check_topology_change). Throws
// std::invalid_argument if t is not in (0, 1) or no live tet has the edge.
TopologyChange bisect_edge(TetMesh& mesh, const EdgeKey& edge, double t);

}  // namespace softcut::fem
