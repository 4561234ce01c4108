#pragma once
// A minimal non-progressive (MES-only) cut, the first end-to-end use of the pieces: one step of
// the blade is applied at once, as if the tool were withdrawn at its end. Every tet whose edges
// the swept surface crosses, or whose faces the final cutting edge crosses (front points), is
// subdivided with the MES pattern of its end state: complete (A, B) where the blade passed
// through, partial (C, D, E) where the cutting edge stands inside. Each edge point becomes two
// nodes, one per side, so the pieces separate; each front point is one node, so a partial cut
// keeps its crack front joined.
//
// Deformed configuration: given the current node positions, every intersection and decision is
// taken there (the blade cuts the shape the user sees); the edge parameters and barycentric
// weights found there place the new nodes in the rest shape, over their parents' rest positions.
//
// Contacts are decided with Simulation of Simplicity (symbolic_perturbation.h), so none is
// degenerate. The paths of the blade's ends and its first pose are crack front where they run
// inside the tissue (cut_trail.h): a short blade leaves a partial cut down to its tip's path.
// What it refuses, leaving the mesh untouched (std::runtime_error naming the tet, edge or face):
// an edge crossed more than once, a face pierced more than twice by the crack front, a tet left
// in a state the machine cannot represent (e.g. the blade and its tip's path as two front arcs
// meeting beyond an edge of it).

#include <span>
#include <vector>

#include "softcut/cutting/blade.h"
#include "softcut/cutting/topology_change.h"
#include "softcut/cutting/spatial_grid.h"
#include "softcut/fem/tet_mesh.h"

namespace softcut::cutting {

// Cuts `mesh` (and keeps `grid`, built over its rest positions, in step) along `surface`.
TopologyChange cut_through(fem::TetMesh& mesh, SpatialGrid& grid, const SweptSurface& surface);

// The same cut at `current_positions` (one per node; empty = the rest positions), with `grid`
// built over those positions: the sub-tets are inserted with boxes at the current positions of
// their nodes (new nodes interpolated). Throws std::invalid_argument for a position count other
// than mesh.num_nodes() or a non-finite position.
TopologyChange cut_through(fem::TetMesh& mesh, SpatialGrid& grid, const SweptSurface& surface,
                           std::span<const fem::Vec3> current_positions);

}  // namespace softcut::cutting
