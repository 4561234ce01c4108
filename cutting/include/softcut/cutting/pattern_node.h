#pragma once
// The nodes a subdivision pattern uses, named in the tet's local labels.
//
// A pattern replaces one tet by sub-tets whose corners are
//   - the tet's own vertices,
//   - edge points: where the cut crosses a cut edge. An edge point is always two nodes, one per
//     side of the cut (cutting/README.md, "Node duplication"): the copy on the side of end a of
//     edge {a, b} is edge_point(a, b), the other copy is edge_point(b, a);
//   - face points: where the crack front meets a face (front points of cut_state.h). A face
//     point is one node: the crack front stays joined.
// Named this way, a pattern is pure data: the same nodes of a neighbour are found through the
// edge or face key (mesh_node() below), so tets sharing an edge or face share its nodes.

#include <array>
#include <compare>
#include <string>

#include "softcut/cutting/tet_symmetry.h"
#include "softcut/fem/mesh_keys.h"

namespace softcut::cutting {

enum class PatternNodeKind : std::uint8_t { vertex, edge_point, face_point };

struct PatternNode {
  PatternNodeKind kind = PatternNodeKind::vertex;
  int a = 0;   // vertex: the local vertex; edge point: the end whose side the copy is on; face: the
               // local face
  int b = -1;  // edge point: the other end of the edge; otherwise -1

  static PatternNode vertex(int local_vertex);
  // The copy, on the side of local vertex `side`, of the point on the edge {side, other}.
  static PatternNode edge_point(int side, int other);
  static PatternNode face_point(int local_face);

  // The local edge of an edge point; throws std::logic_error for other kinds.
  int edge() const;

  friend bool operator==(const PatternNode&, const PatternNode&) = default;
  friend auto operator<=>(const PatternNode&, const PatternNode&) = default;
};

// The same node after relabelling the tet by `permutation` (vertex v -> permutation.vertex(v)).
PatternNode permuted(const PatternNode& node, const TetPermutation& permutation);

// "v2", "x0/1" (edge {0,1}, copy on vertex 0's side), "f3".
std::string to_string(const PatternNode& node);

// A pattern node named by global mesh data instead of local labels: what the cutter looks up in
// its per-edge and per-face cut storage. Unused fields keep their defaults.
struct MeshPatternNode {
  PatternNodeKind kind = PatternNodeKind::vertex;
  fem::NodeId vertex =
      fem::kInvalidNode;  // vertex: the node; edge point: the end whose side it is on
  fem::EdgeKey edge{{fem::kInvalidNode, fem::kInvalidNode}};                     // edge point only
  fem::FaceKey face{{fem::kInvalidNode, fem::kInvalidNode, fem::kInvalidNode}};  // face point only

  friend bool operator==(const MeshPatternNode&, const MeshPatternNode&) = default;
  friend auto operator<=>(const MeshPatternNode&, const MeshPatternNode&) = default;
};

MeshPatternNode mesh_node(const PatternNode& node, const fem::TetNodes& tet);

}  // namespace softcut::cutting
