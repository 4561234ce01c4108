#pragma once
// Per-edge and per-face cut geometry of one blade step, shared by the cutters (private to
// cutting/src). Decisions are exact and symbolically perturbed (segment_triangle.h,
// symbolic_perturbation.h); positions are rounded constructions.

#include <algorithm>
#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "softcut/cutting/blade.h"
#include "softcut/cutting/cut_state.h"
#include "softcut/fem/tet_mesh.h"

namespace softcut::cutting::detail {

std::string edge_text(const fem::EdgeKey& edge);
std::string face_text(const fem::FaceKey& face);

// Every decision below is taken at `positions` (one per node: the current, deformed shape, or
// the rest shape); the results are edge parameters and barycentric weights, which place the new
// nodes in the rest shape over the parents' rest positions (fem/topology_change.h).

// The parameter (from edge.nodes[0]) of the swept surface's single crossing of `edge`, or
// nullopt if it misses. Contacts through vertices, along edges or in planes are decided by the
// symbolic perturbation (symbolic_perturbation.h). Throws std::runtime_error for a second crossing
// (a strip folded across the edge).
std::optional<double> crossing_of(std::span<const fem::Vec3> positions, const fem::EdgeKey& edge,
                                  const SweptSurface& surface);

// Where the final cutting edge pierces a face: the point at `positions` and its barycentric
// weights over face.nodes (each at least kLeastCutParameter: the point is inside the face).
struct FrontPoint {
  fem::Vec3 position;
  std::array<double, 3> weights;
};
// How often the crack front's `segments` pierce `face` (each decided like crossing_of, with the
// segments' ends as blade points), and where the first piercing is.
struct FaceFront {
  int crossings = 0;
  FrontPoint point{};
};
FaceFront front_crossings(std::span<const fem::Vec3> positions, const fem::FaceKey& face,
                          std::span<const std::array<Vec3, 2>> segments);

// The strip's boundary besides its cutting edge that is crack front where it runs inside the
// tissue (cut_trail.h): the paths of the blade's ends that moved, and with `first_pose` the first
// pose's segments of a step that moved.
std::vector<std::array<Vec3, 2>> side_front(const SweptSurface& surface, bool first_pose);

// Drops the front points of notch faces (two on one face) from a cut that also holds other front
// points or cut edges. The only states with two front points on a face are the notches alone
// (0x01), whose pattern leaves the face whole, so a notch face's points are never a pattern's
// nodes and dropping them keeps the tets on both sides conforming: the tip's path and the blade
// as two arcs through a tet, both through the notch face into the tet beyond, become one arc.
void drop_notches_beside_other_cuts(CutState& cut);

// sum_k weights[k] * positions[nodes[k]] over the first `count` nodes.
fem::Vec3 interpolate(std::span<const fem::Vec3> positions, std::span<const fem::NodeId> nodes,
                      std::span<const double> weights);

// `positions` if it is non-empty (then it must hold one entry per node of `mesh`: otherwise
// std::invalid_argument naming `where`), else the rest positions; copied, so that the cutter can
// append the positions of the nodes it creates.
std::vector<fem::Vec3> current_positions_or_rest(const fem::TetMesh& mesh,
                                                 std::span<const fem::Vec3> positions,
                                                 const char* where);

// Barycentric weights of x (in the triangle's plane up to rounding) in the triangle abc.
std::array<double, 3> barycentric(const fem::Vec3& x, const fem::Vec3& a, const fem::Vec3& b,
                                  const fem::Vec3& c);

// Splits every tet of `tets` holding both a and b in two at `middle`, one half with a replaced by
// it and one with b: where `middle` lies on the segment a b, both keep the tet's orientation.
// Corners are node ids or positions.
template <class Corner>
void bisect_tets(std::vector<std::array<Corner, 4>>& tets, const Corner& a, const Corner& b, const Corner& middle) {
  std::vector<std::array<Corner, 4>> before;
  before.swap(tets);
  for (const auto& tet : before) {
    const auto at_a = std::find(tet.begin(), tet.end(), a);
    const auto at_b = std::find(tet.begin(), tet.end(), b);
    if (at_a == tet.end() || at_b == tet.end()) {
      tets.push_back(tet);
      continue;
    }
    for (const auto replaced : {at_a, at_b}) {
      std::array<Corner, 4> half = tet;
      half[static_cast<std::size_t>(std::distance(tet.begin(), replaced))] = middle;
      tets.push_back(half);
    }
  }
}

// Bisects `pieces` at each chord half (`ends`: its two edge-point copies, `midpoint`: the derived
// node's key; the snapped pattern's chords, non_progressive_cutter.h): the ends through `node_for`,
// the midpoint through `derive(key, parents)`, as resolve_sub_tets (derived_nodes.h) names them.
template <class Halves, class NodeFor, class Derive>
void bisect_chord_halves(std::vector<fem::TetNodes>& pieces, const Halves& halves, NodeFor&& node_for,
                         Derive&& derive) {
  for (const auto& half : halves) {
    const std::array<fem::NodeId, 2> ends{node_for(half.ends[0]), node_for(half.ends[1])};
    bisect_tets(pieces, ends[0], ends[1], derive(half.midpoint, std::span<const fem::NodeId>(ends)));
  }
}

}  // namespace softcut::cutting::detail
