#pragma once
// Where the incision is open, for the lag of the incision behind the blade (Zhang et al. 2009,
// Fig. 12: non-progressive cutting shows "a visible lag-behind between the cut tool and the
// incision"; hybrid cutting only in the inner core).
//
// The open incision is the set of cut nodes at which the mesh is separated or its crack front
// ends: both copies of an edge point once the edge is opened (at once in progressive cutting,
// once no tet around it waits in non-progressive cutting), and the front nodes on faces (the crack
// tips: following the blade, frozen where the blade pierced the face in ProgressiveCutter's
// frozen core, or left by a withdrawal). A joined edge point of a waiting cut is not open.
//
// Each point names the edge's or face's nodes it lies on, so that a caller can say how deep it
// is: surface_depth() gives each node's distance from the original surface in mesh edges.

#include <array>
#include <span>
#include <vector>

#include "softcut/fem/mesh_keys.h"
#include "softcut/fem/tet_mesh.h"

namespace softcut::cutting {

struct IncisionPoint {
  fem::NodeId node = fem::kInvalidNode;
  // The nodes of the edge (two, the third kInvalidNode) or face it lies on.
  std::array<fem::NodeId, 3> on{fem::kInvalidNode, fem::kInvalidNode, fem::kInvalidNode};
};

// Where the blade has crossed a mesh edge (open or not): at (1 - t) x[edge[0]] + t x[edge[1]].
// The farthest crossing is how far the cut has reached; the farthest open point how far the
// incision has opened (the lag is the difference, coupling/incision_lag.h).
struct EdgeCrossing {
  std::array<fem::NodeId, 2> edge{fem::kInvalidNode, fem::kInvalidNode};
  double t = 0.0;
};

// Per node of `mesh`: 0 on the boundary, else the number of edges to the nearest boundary node,
// capped at `cap` (breadth-first over the mesh's edges).
std::vector<int> surface_depth(const fem::TetMesh& mesh, int cap);

// The depth of a point: the smallest depth of the nodes it lies on; nodes beyond `depth` (made
// after it was computed, i.e. by a cut) count as 0.
int depth_of(const IncisionPoint& point, std::span<const int> depth);

}  // namespace softcut::cutting
