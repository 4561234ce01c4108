#pragma once
// Where a cut point (a temporary front node, cutting/README.md "Progressive cutting", or an edge
// point) may sit so that the sub-tets around it are positive (private to cutting/src).
//
// A front node is placed at the blade's rounded piercing of its face. Where the symbolic
// perturbation decided the piercing (the cutting edge exactly through a corner or along an edge
// of the face, or the blade in the face's plane up to rounding: README "Contacts"), the faces
// around that corner get their points within about 1e-6 of each other, and a temporary sub-tet
// between two of them can come out flat or inverted by rounding. The node is then moved inside
// its face toward the face's centroid, by the least of a few growing fractions of the way that
// makes every tet around it positive in the rest and the current shape. A front node is
// temporary (the next step places it again), so it only needs to be near the blade; an edge
// point is permanent, and is moved only where a tet made this step is not positive.
//
// With symmetric subdivision a centre or a face midpoint (derived_nodes.h) sits at the mean of
// front nodes or edge points, and a tet flat by rounding may hold it and none of them (a centre
// that fell into the plane of a face, the blade lying in that plane). `derived` (if given) makes
// each trial move the nodes derived from the point with it, counts their tets among those around
// the point, and lets a flat tet's derived node offer its parents for moving.

#include <map>
#include <utility>
#include <vector>

#include "softcut/cutting/derived_nodes.h"
#include "softcut/cutting/progressive_cutter.h"
#include "softcut/cutting/tracking_grid.h"
#include "softcut/fem/tet_mesh.h"

namespace softcut::cutting::detail {

// For every front node in `front_nodes` with a non-positive tet around it: moves it (rest shape
// in `mesh`, current shape in `grid`) and records it in report.change (its entry in new_nodes
// or moved_nodes gets the new weights; a node neither made nor moved this step is added to
// moved_nodes). Returns the number of nodes moved; a node no fraction repairs is left in place
// (validate() then reports the tet).
int keep_front_tets_positive(fem::TetMesh& mesh, TrackingGrid& grid,
                             const std::map<fem::FaceKey, fem::NodeId>& front_nodes,
                             CutStepReport& report, const DerivedNodes* derived = nullptr);

// The same for edge points, after the front nodes: for every tet added this step that is not
// positive in the rest or current shape, each cut edge whose point is one of its nodes is tried
// in turn, its parameter moved toward the middle of the edge (by the same growing fractions, all
// copies of the point together: they must stay at one place) until every tet around those
// copies is positive. `edge_copies` maps (cut edge, side vertex) to the node made for it,
// `joined` (if given) an edge not opened yet to its one node; `edge_parameter` is updated.
// Returns the number of edges moved.
using EdgeCopies = std::map<std::pair<fem::EdgeKey, fem::NodeId>, fem::NodeId>;
int keep_edge_point_tets_positive(fem::TetMesh& mesh, TrackingGrid& grid,
                                  std::map<fem::EdgeKey, double>& edge_parameter,
                                  const EdgeCopies& edge_copies,
                                  const std::map<fem::EdgeKey, fem::NodeId>* joined,
                                  CutStepReport& report, const DerivedNodes* derived = nullptr);

// What both stateful cutters do after a step's edit: the derived nodes placed over their parents
// made or moved this step, then the two repairs above (front nodes, then edge points; each moves
// the derived nodes with the points it moves), then every derived node's move recorded in
// report.change after its parents'. Returns the points the repairs moved.
int settle_cut_points(fem::TetMesh& mesh, TrackingGrid& grid,
                      const std::map<fem::FaceKey, fem::NodeId>& front_nodes,
                      std::map<fem::EdgeKey, double>& edge_parameter, const EdgeCopies& edge_copies,
                      const std::map<fem::EdgeKey, fem::NodeId>* joined, const DerivedNodes& derived,
                      CutStepReport& report);

}  // namespace softcut::cutting::detail
