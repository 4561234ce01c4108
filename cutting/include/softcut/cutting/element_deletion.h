#pragma once
// The element-deletion baseline (issue "Hybrid cutter", variants): every tet the swept surface
// touches is removed, nothing is subdivided, no node is created. It is the simplest cutter and
// the reference the hybrid method is compared against (element loss, a ragged, volume-losing
// cut).
//
// "Touches" is decided exactly (orient3d) on the closed tet and the closed swept triangles: a tet
// edge meets a triangle, a triangle edge meets a tet face, or a triangle corner lies in the tet.
// Degenerate contacts (grazing a vertex, an edge or a face) count as touching: the baseline
// needs no resolution of them.
//
// Non-manifold boundary: removing a band of tets can leave two pieces joined at a single vertex
// or edge, which TetMesh::validate() reports as non_manifold_boundary_vertex / _edge. The
// baseline ACCEPTS those two kinds (the pieces are still valid tets with consistent faces; the
// FEM assembles them, and a vertex shared by two pieces simply ties them there, as
// element-deletion does in the literature). Every other invariant holds after every step
// (positive volumes at rest, consistent faces, no open edges): removing whole tets cannot break
// them. `is_acceptable_after_deletion` says which violations the tests tolerate.

#include <span>

#include "softcut/cutting/blade.h"
#include "softcut/cutting/progressive_cutter.h"
#include "softcut/cutting/tracking_grid.h"
#include "softcut/fem/tet_mesh.h"

namespace softcut::cutting {

// True for the violations element deletion may leave (the non-manifold boundary kinds).
bool is_acceptable_after_deletion(const fem::MeshViolation& violation);

// Whether the closed triangle meets the closed tet (a, b, c, d), exactly.
bool triangle_touches_tet(const std::array<Vec3, 3>& triangle, const std::array<Vec3, 4>& tet);

class ElementDeletionCutter {
 public:
  // The mesh must outlive the cutter and be edited only through it. `current_positions`: the
  // deformed shape to build the grid over (empty = rest positions).
  explicit ElementDeletionCutter(fem::TetMesh& mesh,
                                 std::span<const fem::Vec3> current_positions = {});

  // Removes every tet the sweep from `from` to `to` touches at `current_positions` (one per
  // node; empty = rest). The report lists the removed tets (no new nodes, no added tets);
  // counters: tets_removed and seconds. Throws std::invalid_argument for a wrong position count
  // or a non-finite position (nothing changed).
  CutStepReport step(const BladePose& from, const BladePose& to,
                     std::span<const fem::Vec3> current_positions = {});
  // Nothing to freeze: an empty report (kept for the common cutter interface).
  CutStepReport withdraw() { return {}; }

  const CutterCounters& totals() const { return totals_; }

 private:
  fem::TetMesh& mesh_;
  TrackingGrid grid_;
  bool grid_at_rest_ = false;  // the grid was last fitted to the rest positions
  CutterCounters totals_;
};

}  // namespace softcut::cutting
