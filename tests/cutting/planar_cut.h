#pragma once
// Test support: a planar half-plane cut applied to some tets of a mesh, and the mesh those tets
// become under a subdivision pattern family. Geometry is exact enough for the tests because the
// random cuts keep every cut point well away from vertices and section ends (closer ones are the
// snapping regime, not the subdivision patterns').

#include <Eigen/Core>

#include <map>
#include <optional>
#include <random>
#include <vector>

#include "softcut/cutting/cut_state.h"
#include "softcut/cutting/subdivision_pattern.h"
#include "softcut/fem/tet_mesh.h"

namespace softcut::cutting::testing {

using fem::Vec3;

// The plane through `point` with `normal`; the cut is the half-plane behind the front line, the
// line in the plane through `front_point` orthogonal to `front_normal` (itself in the plane).
struct HalfPlaneCut {
  Vec3 point;
  Vec3 normal;
  Vec3 front_point;
  Vec3 front_normal;

  bool behind_front(const Vec3& x) const { return front_normal.dot(x - front_point) < 0; }
};

// A random half-plane through a random interior point of `tet`, its front line passing within
// `spread` of that point (about half the tet's size gives a mix of complete and partial cuts).
HalfPlaneCut random_half_plane(std::mt19937& random, const fem::TetMesh& mesh, fem::TetId tet,
                               double spread);

// Cut data stored per global edge and face, as the cutter stores it.
struct PlanarCutData {
  std::map<fem::EdgeKey, double> edge_parameter;  // from edge.nodes[0] towards edge.nodes[1]
  std::map<fem::FaceKey, Vec3> face_point;
  // True when every cut point keeps `margin` (a fraction of its edge or section segment) from
  // the ends: the cut is far from the snapping regime.
  bool well_separated = true;
};

PlanarCutData planar_cut_data(const fem::TetMesh& mesh, const std::vector<fem::TetId>& tets,
                              const HalfPlaneCut& cut, double margin);

// The labelled state of `tet` (end state, or the matching cutting state if `tool_inside` and the
// cut is partial).
CutState labelled_state(const fem::TetNodes& tet, const PlanarCutData& data, bool tool_inside);

// True if the plane (ignoring the front) crosses the tet's interior.
bool plane_crosses(const fem::TetMesh& mesh, fem::TetId tet, const HalfPlaneCut& cut);

struct SubdividedMesh {
  fem::TetMesh mesh;                // all nodes of the input, then the new pattern nodes
  std::vector<CutState> states;     // per input tet in `tets` order
  std::vector<int> sub_tet_counts;  // per input tet in `tets` order
};

// A copy of `mesh` in which each tet of `tets` is replaced by its pattern of `family` for its
// labelled state (SS uses cutting states for partial cuts when `tool_inside`). Edge-point copies
// and face points are created once per edge key / face key, face midpoints once per face and
// side, centres once per tet, each at the mean of its parents, as the cutter will.
SubdividedMesh subdivide(const fem::TetMesh& mesh, const std::vector<fem::TetId>& tets,
                         const PlanarCutData& data, PatternFamily family, bool tool_inside,
                         FaceRule faces = FaceRule::quad_diagonal);

// The same with a family and tool flag per tet of `tets` (an MES core tet beside an SS hull tet).
struct TetTreatment {
  PatternFamily family = PatternFamily::mes;
  bool tool_inside = false;
  FaceRule faces = FaceRule::quad_diagonal;
  std::uint8_t bisected_faces = kAllFaces;  // local faces bisecting their chords (chord_midpoint)
};
SubdividedMesh subdivide(const fem::TetMesh& mesh, const std::vector<fem::TetId>& tets,
                         const PlanarCutData& data, const std::vector<TetTreatment>& treatments);

}  // namespace softcut::cutting::testing
