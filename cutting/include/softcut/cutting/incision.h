#pragma once
// Where the incision is open, for the lag of the incision behind the blade (Zhang et al. 2009,
// Fig. 12: non-progressive cutting shows "a visible lag-behind between the cut tool and the
// incision"; hybrid cutting only in the core).
//
// The open incision is the set of cut nodes at which the mesh is separated or its crack front
// ends: both copies of an edge point once the edge is opened (at once in progressive cutting,
// once no tet around it waits in non-progressive cutting), and the front nodes on faces (the crack
// tips: following the blade, frozen where the blade pierced the face in the hybrid's core, or left
// by a withdrawal). A joined edge point of a waiting cut is not open. Each point is tagged by where
// it lies: the hull (its edge or face has a node on the original surface, the paper's Fig. 4
// division; nodes a cut made count as surface) or the core.

#include "softcut/fem/mesh_keys.h"

namespace softcut::cutting {

struct IncisionPoint {
  fem::NodeId node = fem::kInvalidNode;
  bool hull = false;
};

}  // namespace softcut::cutting
