#pragma once
// The nearest-node baseline (Zhang et al. 2009 Fig. 1b, after Nienhuys & van der Stappen): the
// mesh is separated along its existing faces near the blade's path; nothing is subdivided and no
// volume is lost, but the incision follows the faces, so it is ragged.
//
// Per step: the tets the swept strip touches (exactly, as element deletion decides it) and their
// face neighbours are given a side of the strip (the sign of their centroid's distance to the
// plane of the nearest strip triangle); every face between a touched tet and a tet on the other
// side is separated: each node of such a face is split into one copy per group of the tets around
// it that are joined through faces not separated (the first group keeps the node). Where the
// groups still join around a node (the end of the cut) the node stays one: the crack front
// stays joined. No tet changes shape, so the volume is kept exactly; like element deletion it may
// leave pieces joined at a single vertex or edge (non-manifold boundary, accepted the same way:
// is_acceptable_after_deletion).

#include <span>

#include "softcut/cutting/blade.h"
#include "softcut/cutting/progressive_cutter.h"
#include "softcut/cutting/tracking_grid.h"
#include "softcut/fem/tet_mesh.h"

namespace softcut::cutting {

class NearestNodeCutter {
 public:
  // The mesh must outlive the cutter and be edited only through it.
  explicit NearestNodeCutter(fem::TetMesh& mesh, std::span<const fem::Vec3> current_positions = {});

  // One step: separates the faces near the sweep from `from` to `to` (positions as the other
  // cutters take them). The report lists the node copies (one parent, weight 1) and the tets
  // re-made with them (removed and added). Throws std::invalid_argument for a wrong position
  // count or a non-finite position (nothing changed).
  CutStepReport step(const BladePose& from, const BladePose& to,
                     std::span<const fem::Vec3> current_positions = {});
  // Nothing to freeze.
  CutStepReport withdraw() { return {}; }

  const CutterCounters& totals() const { return totals_; }

 private:
  fem::TetMesh& mesh_;
  TrackingGrid grid_;
  bool grid_at_rest_ = false;
  CutterCounters totals_;
};

}  // namespace softcut::cutting
