#pragma once
// Shape and size measures of one tetrahedron, as pure functions of its four corners.
//
// Every ratio measure is defined as VTK's vtkMeshQuality (Verdict library, Pebay & Knupp,
// "The Verdict Geometric Quality Library", SAND2007-1751) defines it, so the numbers written to
// a .vtu file agree with what ParaView's Mesh Quality filter shows for the same cells.
// Notation: h_i = the six edge lengths, V = signed volume, R = circumradius, r = inradius,
// A_f = the four face areas.
//
// Degenerate tets. Verdict flags a tet as degenerate with absolute thresholds: volume (or a
// squared edge length) below kVerdictTiny = 1e-30, and it clamps every ratio to
// kDegenerateRatio = 1e30 (VERDICT_DBL_MIN / VERDICT_DBL_MAX). These functions use the same
// thresholds and the same sentinel, so a degenerate tet gives finite values (never NaN or Inf)
// and the same values as VTK. Each field says what it returns for a degenerate tet. Non-finite
// input coordinates give unspecified output.

#include <Eigen/Core>

#include <array>

namespace softcut::fem {

using Vec3 = Eigen::Vector3d;

// Verdict's VERDICT_DBL_MIN: a volume or squared edge length below this counts as zero.
inline constexpr double kVerdictTiny = 1e-30;
// Verdict's VERDICT_DBL_MAX: the value of an unbounded ratio (edge ratio, radius ratio, aspect
// ratio) on a degenerate tet, and the upper clamp of every ratio.
inline constexpr double kDegenerateRatio = 1e30;

struct TetQuality {
  // det(p1 - p0, p2 - p0, p3 - p0) / 6: positive for the mesh's (and VTK's) orientation.
  double signed_volume = 0.0;
  // Shortest and longest of the six edge lengths.
  double min_edge = 0.0;
  double max_edge = 0.0;
  // VTK TetEdgeRatio: h_max / h_min. Ideal 1, range [1, kDegenerateRatio].
  // kDegenerateRatio if h_min^2 < kVerdictTiny (two corners coincide).
  double edge_ratio = 0.0;
  // Zhang et al. 2009 eq. 2, "Max_AR": h_min / h_max = 1 / edge_ratio. Ideal 1, range [0, 1].
  // Exact (no sentinel): 0 when two corners coincide, and 0 when all four do.
  double max_aspect_ratio_quotient = 0.0;
  // Smallest and largest interior dihedral angle over the six edges, in degrees. At the edge
  // shared by faces i and j, cos(theta) = -n_i . n_j with outward unit normals; independent of
  // orientation. Regular tet: arccos(1/3) = 70.53 deg for all six. A flat tet with four
  // non-degenerate faces gives 0 and 180; if some face has zero area (three collinear corners),
  // min is 0 and max is 180 by definition.
  // Not VTK TetMinAngle: Verdict (as bundled with VTK 9.1) takes the angle between face
  // normals of the same orientation at local edges (0,2) and (1,3), so it returns
  // min(theta_01, 180 - theta_02, theta_03, theta_12, 180 - theta_13, theta_23), which depends
  // on the vertex order and can miss the smallest angle. tests/fem/quality_vs_vtk_test.cpp
  // checks both this relation and the true minimum against VTK.
  double min_dihedral_deg = 0.0;
  double max_dihedral_deg = 0.0;
  // VTK TetRadiusRatio: R / (3 r) = |a^2 (b x c) + b^2 (c x a) + c^2 (a x b)| * sum(A_f) /
  // (108 V^2), with a, b, c the edges from p0. Ideal 1, range [1, kDegenerateRatio],
  // independent of orientation. kDegenerateRatio if |V| < kVerdictTiny.
  double radius_ratio = 0.0;
  // Mean ratio (Liu & Joe 1994; Knupp): sign(V) * 12 (3 |V|)^(2/3) / sum(h_i^2). Ideal 1,
  // range [-1, 1]; negative for inverted tets. 0 if |V| < kVerdictTiny.
  // VTK 9.1 has no TetMeanRatio; this value equals its TetShape for V > 0, and its
  // 1 / TetAspectFrobenius in magnitude for any V != 0. It is also the signed formula Verdict's
  // tet_mean_ratio used before it switched to the volume ratio 6 sqrt(2) V / h_rms^3, which is
  // sign(V) |this value|^(3/2) (the old formula is still in Verdict's source as a comment).
  double mean_ratio = 0.0;
  // VTK TetAspectRatio: h_max / (2 sqrt(6) r) = sqrt(6)/12 * h_max * sum(2 A_f) / |6 V|. Ideal 1,
  // range [1, kDegenerateRatio], independent of orientation (|V|, as Verdict since 2015 and
  // VTK 9.1). kDegenerateRatio if |6 V| < kVerdictTiny.
  double aspect_ratio = 0.0;
};

// All measures of the tet (p0, p1, p2, p3). Pure; never throws.
TetQuality tet_quality(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3);

// Interior dihedral angle in degrees at each local edge (indexed as kLocalEdgeVertices in
// mesh_keys.h), as in TetQuality::min_dihedral_deg. If a face has zero area every entry is 0
// except entry 0, which is 180 (so min is 0 and max is 180).
std::array<double, 6> tet_dihedral_angles_deg(const Vec3& p0, const Vec3& p1, const Vec3& p2,
                                              const Vec3& p3);

}  // namespace softcut::fem
