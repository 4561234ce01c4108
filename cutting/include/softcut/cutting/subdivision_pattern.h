#pragma once
// Subdivision patterns: how one cut tet is replaced by sub-tets, as pure data (pattern_node.h).
//
// Two families (Zhang et al. 2009 §2.1, after Bielser 2004 and Mor & Kanade 2000):
//   MES  minimal element subdivision, applied once when the blade has left the tet (end states
//        A..E, and the shortcut transitions start -> end);
//   SS   the temporary subdivision of a tet the blade is still in (cutting states), replaced at
//        every state change; the front points are the temporary nodes that follow the blade.
// Each pattern is written once on the canonical tet of its class (canonical_form.h) and carried
// back to the real tet through the kept permutation; a mirror permutation flips the emitted
// sub-tets (two nodes swapped) so they stay positively oriented.
//
// Conformity (cutting/README.md, "Conformity rules"): a face is split by its own cut data alone,
// never by the tet it belongs to, so the two tets sharing a face split it identically:
//   - a face with no cut point stays whole;
//   - a face with two edge points (an arc cutting off one corner) is a triangle and a quad; the
//     quad has two tet vertices a, b and is split by the diagonal through the one with the lower
//     global node id (quad_diagonal_vertex);
//   - a face with one edge point and one face point is a fan of 4 triangles from the face point
//     (the arc from the edge point to the face point is a slit: the edge point's two copies).
// Both families use the same face rule, so an SS tet (hull) and an MES tet (core) sharing a face
// still conform. The lower-id rule also keeps every prism of patterns A and B splittable into 3
// tets: a prism's lowest vertex lies on two of its quads and takes both their diagonals.

#include <array>
#include <string>
#include <vector>

#include "softcut/cutting/cut_state.h"
#include "softcut/cutting/pattern_node.h"
#include "softcut/fem/mesh_keys.h"

namespace softcut::cutting {

enum class PatternFamily { mes, ss };

struct SubdivisionPattern {
  // Sub-tets in the tet's local labels, each positively oriented when the tet is (and the cut
  // points lie where the state says: planar cut pieces; see the tests for the geometry checked).
  std::vector<std::array<PatternNode, 4>> tets;

  // The distinct nodes the sub-tets use, sorted.
  std::vector<PatternNode> nodes() const;
  // Nodes that are not tet vertices: edge-point copies and face points.
  int new_node_count() const;
};

// The tet vertex (a or b, global node ids) through which the diagonal of a face quad passes: the
// one with the lower id. Throws std::invalid_argument if a == b.
fem::NodeId quad_diagonal_vertex(fem::NodeId a, fem::NodeId b);

// The MES pattern of an end state (phase complete or partial), in the tet's local labels.
// `tet` gives the global node ids of the local vertices, which decide quad diagonals.
// Throws std::invalid_argument for a state that is not a valid end state, or repeated ids.
SubdivisionPattern mes_pattern(const CutState& end_state, const fem::TetNodes& tet);

// The SS pattern of a progressive state: for a cutting state the temporary sub-tets (the front
// points move with the blade); for an end state reached through transitions, its final
// sub-tets; the start state is the tet itself. A blade tip that entered through one face with
// no edge cut yet (class 0x01) does not subdivide the tet: its notch lies within one face and
// the tet on the other side of that face sees the same notch.
// Throws std::invalid_argument for an invalid state or repeated ids.
SubdivisionPattern ss_pattern(const CutState& state, const fem::TetNodes& tet);

SubdivisionPattern pattern(PatternFamily family, const CutState& state, const fem::TetNodes& tet);

// The pattern on the canonical tet of `canonical_state` (as returned by canonicalize) when the
// canonical vertices' global ids rank as `vertex_rank` (a permutation of 0..3; lower rank = lower
// id). This is the table the two functions above read; cutting/README.md prints it.
SubdivisionPattern canonical_pattern(PatternFamily family, const CutState& canonical_state,
                                     const std::array<int, 4>& vertex_rank);

std::string to_string(PatternFamily family);

}  // namespace softcut::cutting
