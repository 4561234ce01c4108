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
//     global node id (quad_diagonal_vertex); with FaceRule::chord_midpoint the chord between the
//     two edge points is then bisected at its midpoint (a node per side), which splits the
//     corner triangle and the quad's triangle on the chord in two;
//   - a face with one edge point and one face point is a fan of 4 triangles from the face point
//     (the arc from the edge point to the face point is a slit: the edge point's two copies).
// Under FaceRule::chord_midpoint a tet may bisect the chords of some faces only (`bisected_faces`,
// bit f for local face f): a cutter that decides it by the face's own nodes (the hybrid bisects
// the faces with a vertex on the original surface, which only hull tets hold) keeps the two tets
// of a face agreeing, so an SS tet (hull) and an MES tet (core, or a shortcut) sharing a face
// still conform. A face whose chord is not bisected is split as under quad_diagonal. The lower-id rule also keeps every prism of
// patterns A and B splittable into 3 tets: a prism's lowest vertex lies on two of its quads and
// takes both their diagonals.
//
// The face rule also chooses the SS topology:
//   quad_diagonal   SS states take the MES topology of the class they freeze into (softcut's
//                   minimal SS: no node beyond the cut points, the hybrid's hull);
//   chord_midpoint  symmetric subdivision (Zhang et al. 2009 Fig. 2, after Bielser et al. 2004,
//                   whose "face subdivision schemes introduce two additional face midpoints per
//                   incised face"): the tet's faces, split as above, are coned from a centre
//                   node. A cut with a crack front has one centre, the middle of the front
//                   segment; a complete cut one per side, the mean of the side's edge points
//                   (of two opposite ones for class B). The centre lies inside the tet, so every
//                   cone tet is positive whatever the shape of the cut. MES patterns keep their
//                   minimal interior and only bisect their chords (a shortcut beside SS tets).
//                   With `bisected_faces` short of all four, the cone takes the other faces'
//                   quad-diagonal triangles as they are.
// The exact figures of the paper's SS patterns were not available; this is the reconstruction of
// cutting/README.md ("Symmetric subdivision").

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "softcut/cutting/cut_state.h"
#include "softcut/cutting/pattern_node.h"
#include "softcut/fem/mesh_keys.h"

namespace softcut::cutting {

enum class PatternFamily { mes, ss };

// How a face crossed by a chord between two edge points is split, and with it the SS topology
// (see above).
enum class FaceRule : std::uint8_t { quad_diagonal, chord_midpoint };

// Bit f: local face f bisects its chord (FaceRule::chord_midpoint only).
inline constexpr std::uint8_t kAllFaces = 0b1111;

// A node placed at the mean of other nodes of the same pattern (face midpoints, centres).
struct DerivedNode {
  PatternNode node;
  std::vector<PatternNode> parents;  // 2 or 3, never derived themselves

  friend bool operator==(const DerivedNode&, const DerivedNode&) = default;
};

struct SubdivisionPattern {
  // Sub-tets in the tet's local labels, each positively oriented when the tet is (and the cut
  // points lie where the state says: planar cut pieces; see the tests for the geometry checked).
  std::vector<std::array<PatternNode, 4>> tets;
  // Where its face midpoints and centres lie, midpoints first (chord_midpoint only).
  std::vector<DerivedNode> derived;

  // The distinct nodes the sub-tets use, sorted.
  std::vector<PatternNode> nodes() const;
  // Nodes that are not tet vertices: edge-point copies, face points, midpoints and centres.
  int new_node_count() const;
};

// The tet vertex (a or b, global node ids) through which the diagonal of a face quad passes: the
// one with the lower id. Throws std::invalid_argument if a == b.
fem::NodeId quad_diagonal_vertex(fem::NodeId a, fem::NodeId b);

// The MES pattern of an end state (phase complete or partial), in the tet's local labels.
// `tet` gives the global node ids of the local vertices, which decide quad diagonals.
// Throws std::invalid_argument for a state that is not a valid end state, or repeated ids.
//
// The three functions below return a reference into the process-wide table of patterns made so
// far (filled on demand, never emptied): it stays valid for the life of the process.
const SubdivisionPattern& mes_pattern(const CutState& end_state, const fem::TetNodes& tet,
                                      FaceRule faces = FaceRule::quad_diagonal,
                                      std::uint8_t bisected_faces = kAllFaces);

// The SS pattern of a progressive state: for a cutting state the temporary sub-tets (the front
// points move with the blade); for an end state reached through transitions, its final
// sub-tets; the start state is the tet itself. A blade tip that entered through one face with
// no edge cut yet (class 0x01) does not subdivide the tet: its notch lies within one face and
// the tet on the other side of that face sees the same notch.
// Throws std::invalid_argument for an invalid state or repeated ids.
const SubdivisionPattern& ss_pattern(const CutState& state, const fem::TetNodes& tet,
                                     FaceRule faces = FaceRule::quad_diagonal,
                                     std::uint8_t bisected_faces = kAllFaces);

// `bisected_faces` is read under FaceRule::chord_midpoint only (bits above the fourth: invalid
// argument).
const SubdivisionPattern& pattern(PatternFamily family, const CutState& state, const fem::TetNodes& tet,
                                  FaceRule faces = FaceRule::quad_diagonal,
                                  std::uint8_t bisected_faces = kAllFaces);

// The pattern on the canonical tet of `canonical_state` (as returned by canonicalize) when the
// canonical vertices' global ids rank as `vertex_rank` (a permutation of 0..3; lower rank = lower
// id), and the canonical faces in `bisected_faces` bisect their chords. This is the table the
// functions above read; cutting/README.md prints it (all faces bisected).
SubdivisionPattern canonical_pattern(PatternFamily family, const CutState& canonical_state,
                                     const std::array<int, 4>& vertex_rank,
                                     FaceRule faces = FaceRule::quad_diagonal,
                                     std::uint8_t bisected_faces = kAllFaces);

std::string to_string(PatternFamily family);
std::string to_string(FaceRule faces);  // "quad-diagonal", "chord-midpoint"
// Throws std::invalid_argument naming the two rules for another name.
FaceRule parse_face_rule(std::string_view name);

}  // namespace softcut::cutting
