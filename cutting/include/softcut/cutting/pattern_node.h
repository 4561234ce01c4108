#pragma once
// The nodes a subdivision pattern uses, named in the tet's local labels.
//
// A pattern replaces one tet by sub-tets whose corners are
//   - the tet's own vertices,
//   - edge points: where the cut crosses a cut edge. An edge point is always two nodes, one per
//     side of the cut (cutting/README.md, "Node duplication"): the copy on the side of end a of
//     edge {a, b} is edge_point(a, b), the other copy is edge_point(b, a);
//   - face points: where the crack front meets a face (front points of cut_state.h). A face
//     point is one node: the crack front stays joined;
//   - face midpoints (symmetric subdivision only, FaceRule::chord_midpoint in
//     subdivision_pattern.h): the middle of the chord two edge points draw across a face, one
//     node per side of the cut like the edge points; the copy on a side is named by the face and
//     the face vertex on that side with the lowest global id;
//   - centres (symmetric subdivision only): the apex from which the SS pattern cones the tet's
//     triangulated faces. One node (side -1) for a cut with a crack front, one per side for a
//     complete cut, named like a face midpoint's copies by the side's lowest-id vertex.
// Face midpoints and centres are derived nodes: each is the mean of other pattern nodes (its
// parents, SubdivisionPattern::derived), so it follows them when they move.
// Named this way, a pattern is pure data: the same nodes of a neighbour are found through the
// edge or face key (mesh_node() below), so tets sharing an edge or face share its nodes.

#include <array>
#include <compare>
#include <string>

#include "softcut/cutting/tet_symmetry.h"
#include "softcut/fem/mesh_keys.h"

namespace softcut::cutting {

enum class PatternNodeKind : std::uint8_t { vertex, edge_point, face_point, face_midpoint, centre };

struct PatternNode {
  PatternNodeKind kind = PatternNodeKind::vertex;
  int a = 0;   // vertex: the local vertex; edge point: the end whose side the copy is on; face
               // point and face midpoint: the local face; centre: the side's vertex, or -1 (joined)
  int b = -1;  // edge point: the other end of the edge; face midpoint: the side's vertex;
               // otherwise -1

  static PatternNode vertex(int local_vertex);
  // The copy, on the side of local vertex `side`, of the point on the edge {side, other}.
  static PatternNode edge_point(int side, int other);
  static PatternNode face_point(int local_face);
  // The copy, on the side of local vertex `side` (a vertex of the face), of the face's chord
  // midpoint.
  static PatternNode face_midpoint(int local_face, int side);
  // The centre: joined (side -1) or the copy on the side of local vertex `side`.
  static PatternNode centre(int side = -1);

  // The local edge of an edge point; throws std::logic_error for other kinds.
  int edge() const;

  friend bool operator==(const PatternNode&, const PatternNode&) = default;
  friend auto operator<=>(const PatternNode&, const PatternNode&) = default;
};

// The same node after relabelling the tet by `permutation` (vertex v -> permutation.vertex(v)).
PatternNode permuted(const PatternNode& node, const TetPermutation& permutation);

// "v2", "x0/1" (edge {0,1}, copy on vertex 0's side), "f3", "m3/0" (midpoint of face 3, copy on
// vertex 0's side), "c" (joined centre), "c1" (centre copy on vertex 1's side).
std::string to_string(const PatternNode& node);

// A pattern node named by global mesh data instead of local labels: what the cutter looks up in
// its per-edge and per-face cut storage. Unused fields keep their defaults.
struct MeshPatternNode {
  PatternNodeKind kind = PatternNodeKind::vertex;
  fem::NodeId vertex =
      fem::kInvalidNode;  // vertex: the node; edge point: the end whose side it is on
  fem::EdgeKey edge{{fem::kInvalidNode, fem::kInvalidNode}};                     // edge point only
  fem::FaceKey face{{fem::kInvalidNode, fem::kInvalidNode, fem::kInvalidNode}};  // face point, midpoint
  // Centre only: the tet's nodes, sorted (the centre belongs to one tet); `vertex` is the side's
  // node, or kInvalidNode for the joined centre. A face midpoint's `vertex` is its side's node.
  fem::TetNodes tet{fem::kInvalidNode, fem::kInvalidNode, fem::kInvalidNode, fem::kInvalidNode};

  friend bool operator==(const MeshPatternNode&, const MeshPatternNode&) = default;
  friend auto operator<=>(const MeshPatternNode&, const MeshPatternNode&) = default;
};

MeshPatternNode mesh_node(const PatternNode& node, const fem::TetNodes& tet);

}  // namespace softcut::cutting
