#pragma once
// Conforming refinement of one tet at points on some of its edges, with no opening: the tet is
// bisected at each point in turn (every current piece holding the edge is split in two at it).
//
// The non-progressive cutter (non_progressive_cutter.h) uses it for a tet the blade is still in
// whose cut edges a neighbour has already subdivided: that neighbour splits the shared faces, so
// the waiting tet must split them the same way to stay conforming, but the incision must not
// open yet (the tet is cut only after the blade has left it).
//
// Face rule. A face with one split edge is halved through the opposite vertex. A face with two
// split edges {v, a}, {v, b} becomes the corner triangle (v, p_a, p_b) and a quad split by the
// diagonal through the one of a, b with the lower global id: exactly the quad rule of the
// subdivision patterns (quad_diagonal_vertex, subdivision_pattern.h), so a refined tet conforms
// with an MES-subdivided neighbour whose edge points are not yet duplicated. Bisecting the edge
// whose (higher id, lower id) pair is largest first gives that diagonal: on the face, bisecting
// {v, x} first leaves the quad's diagonal at the other far vertex, and the ordering puts first
// the edge whose far end has the higher id.
//
// Every piece keeps the orientation of the tet (a vertex replaced by a point strictly inside one
// of its edges scales the volume by the edge parameter), so pieces are positive when the tet is.

#include <array>
#include <span>
#include <vector>

#include "softcut/fem/mesh_keys.h"

namespace softcut::cutting {

struct EdgeSplit {
  fem::EdgeKey edge;    // an edge of the tet (global ids)
  fem::NodeId point;    // the node inside it
};

// A point inside a face of the tet (a crack-front node a progressively cut neighbour made, in the
// hybrid): the face is split into three from it before any edge is bisected, so that a face
// holding it and one edge point becomes the fan of four triangles from the face point, the SS
// patterns' rule for such a face (subdivision_pattern.h).
struct FaceSplit {
  fem::FaceKey face;
  fem::NodeId point;
};

// The pieces (global ids) of `tet` split at `splits` (edges of the tet, each at most once; empty
// gives the tet itself). Throws std::invalid_argument for an edge not of the tet or repeated.
std::vector<fem::TetNodes> refine_at_edge_points(const fem::TetNodes& tet,
                                                 std::span<const EdgeSplit> splits);

// Face points first (each piece holding the face split in three), then the edge points as above.
// Throws std::invalid_argument for a face not of the tet.
std::vector<fem::TetNodes> refine_at_points(const fem::TetNodes& tet,
                                            std::span<const FaceSplit> face_splits,
                                            std::span<const EdgeSplit> edge_splits);

}  // namespace softcut::cutting
