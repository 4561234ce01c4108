#pragma once
// The sub-tets of one tet cut through by a surface that passes through some of its vertices
// (snapped vertices, Zhang et al. 2009 §2.1: "node snapping is used instead of tetrahedron
// subdivision when the cut is near a vertex"). The MES tables (subdivision_pattern.h) cover cuts
// through edges only; a snapped vertex lies *on* the cut, so the tet falls into a class the tables
// do not have (one snapped vertex: 1 + 2 tets or a whole tet; two: 1 + 1; three: a face on the cut).
//
// Built generically: each vertex is above, below or on the cut; every edge joining above and
// below holds an edge point. Each side's piece is the convex hull of its vertices, the vertices on
// the cut and the edge points, and is tetrahedralised by *pulling*: every face polygon is fanned
// from its lowest-ranked node and coned to the piece's lowest-ranked node, which is a valid
// tetrahedralisation of a convex polytope. Ranks: tet vertices by global id, below every edge point
// (edge points by their edge key). On a face with two edge points and no vertex on the cut the fan
// from the lowest vertex is the quad diagonal through the lower-id far vertex, the MES rule, so a
// snapped tet conforms with an MES neighbour; a face split only by a vertex on the cut and one edge
// point has a single triangulation. A side with no vertex of its own is flat and gives no tet.

#include <array>
#include <span>
#include <vector>

#include "softcut/fem/mesh_keys.h"
#include "softcut/fem/tet_mesh.h"

namespace softcut::cutting {

enum class SnappedNodeKind : std::uint8_t {
  vertex,         // local vertex `a` (off the cut)
  vertex_on_cut,  // local vertex `a` (on the cut), the copy for the side of local vertex `b`
  edge_point,     // the point on local edge {a, b}, the copy on a's side
};

struct SnappedNode {
  SnappedNodeKind kind = SnappedNodeKind::vertex;
  int a = 0;
  int b = -1;
  friend bool operator==(const SnappedNode&, const SnappedNode&) = default;
};

struct SnappedCutPattern {
  std::vector<std::array<SnappedNode, 4>> tets;  // positively oriented at the given positions
};

// `tet`: global ids (they rank the nodes); `side[i]`: +1 / -1 / 0 (on the cut) per local vertex;
// `positions`: indexed 0..3 for the vertices (snapped ones already on the cut) and 4 + e for the
// point on local edge e (numbering of fem/mesh_keys.h; read only for edges joining +1 and -1):
// they orient each sub-tet. One side with no vertex of its own gives the tet whole (its vertices
// on the cut then take the other side's copies). Throws std::invalid_argument for a side value
// outside {-1, 0, 1}, repeated ids, or every vertex on the cut.
SnappedCutPattern snapped_cut_pattern(const fem::TetNodes& tet, const std::array<int, 4>& side,
                                      std::span<const fem::Vec3, 10> positions);

}  // namespace softcut::cutting
