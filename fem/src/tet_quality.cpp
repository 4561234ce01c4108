#include "softcut/fem/tet_quality.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>

#include "softcut/fem/mesh_keys.h"

namespace softcut::fem {
namespace {

constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;

// Interior dihedral angle (radians) between two faces given by their outward (or both inward)
// area normals: theta = angle(-n_a, n_b). atan2 of |n_a x n_b| and -n_a . n_b keeps full
// precision near 0 and pi, where acos of the normalised dot product does not.
double dihedral_angle(const Vec3& normal_a, const Vec3& normal_b) {
  return std::atan2(normal_a.cross(normal_b).norm(), -normal_a.dot(normal_b));
}

double clamp_ratio(double ratio) { return std::min(ratio, kDegenerateRatio); }

// Area normals (length 2 A_f) of the faces opposite each corner, outward for V > 0.
std::array<Vec3, 4> face_area_normals(const std::array<const Vec3*, 4>& corner) {
  std::array<Vec3, 4> normal;
  for (std::size_t f = 0; f < 4; ++f) {
    const auto& [i, j, k] = kLocalFaceVertices[f];
    const Vec3& q0 = *corner[static_cast<std::size_t>(i)];
    normal[f] = (*corner[static_cast<std::size_t>(j)] - q0).cross(*corner[static_cast<std::size_t>(k)] - q0);
  }
  return normal;
}

// Dihedral angle in degrees at each local edge. The edge (i, j) is shared by the two faces
// opposite the other two corners. A zero-area face makes the angles undefined: then every
// angle is reported as 0, except local edge 0, which gets 180, so min is 0 and max is 180.
std::array<double, 6> dihedral_angles_from_normals(const std::array<Vec3, 4>& face_normal,
                                                   bool has_zero_area_face) {
  std::array<double, 6> angle_deg{};
  if (has_zero_area_face) {
    angle_deg[0] = 180.0;
    return angle_deg;
  }
  for (std::size_t e = 0; e < 6; ++e) {
    const auto& [i, j] = kLocalEdgeVertices[e];
    std::array<std::size_t, 2> opposite{};
    std::size_t count = 0;
    for (int v = 0; v < 4; ++v)
      if (v != i && v != j) opposite[count++] = static_cast<std::size_t>(v);
    angle_deg[e] =
        dihedral_angle(face_normal[opposite[0]], face_normal[opposite[1]]) * kDegreesPerRadian;
  }
  return angle_deg;
}

bool any_zero(const std::array<Vec3, 4>& face_normal) {
  return std::any_of(face_normal.begin(), face_normal.end(),
                     [](const Vec3& n) { return n.squaredNorm() == 0.0; });
}

}  // namespace

TetQuality tet_quality(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3) {
  const std::array<const Vec3*, 4> corner{&p0, &p1, &p2, &p3};
  TetQuality quality;

  // Edges from p0, in Verdict's notation a, b, c.
  const Vec3 a = p1 - p0;
  const Vec3 b = p2 - p0;
  const Vec3 c = p3 - p0;
  const double six_volume = a.dot(b.cross(c));
  quality.signed_volume = six_volume / 6.0;
  const double abs_volume = std::abs(quality.signed_volume);

  std::array<double, 6> squared_edge{};
  for (std::size_t e = 0; e < 6; ++e) {
    const auto& [i, j] = kLocalEdgeVertices[e];
    squared_edge[e] = (*corner[static_cast<std::size_t>(j)] - *corner[static_cast<std::size_t>(i)])
                          .squaredNorm();
  }
  const auto [min_squared_edge, max_squared_edge] =
      std::minmax_element(squared_edge.begin(), squared_edge.end());
  double sum_squared_edges = 0.0;
  for (double s : squared_edge) sum_squared_edges += s;
  quality.min_edge = std::sqrt(*min_squared_edge);
  quality.max_edge = std::sqrt(*max_squared_edge);

  quality.edge_ratio = *min_squared_edge < kVerdictTiny
                           ? kDegenerateRatio
                           : clamp_ratio(std::sqrt(*max_squared_edge / *min_squared_edge));
  quality.max_aspect_ratio_quotient =
      quality.max_edge > 0.0 ? quality.min_edge / quality.max_edge : 0.0;

  const std::array<Vec3, 4> face_normal = face_area_normals(corner);
  const bool has_zero_area_face = any_zero(face_normal);
  double sum_face_areas = 0.0;
  for (const Vec3& n : face_normal) sum_face_areas += 0.5 * n.norm();

  const auto dihedral = dihedral_angles_from_normals(face_normal, has_zero_area_face);
  const auto [min_dihedral, max_dihedral] = std::minmax_element(dihedral.begin(), dihedral.end());
  quality.min_dihedral_deg = *min_dihedral;
  quality.max_dihedral_deg = *max_dihedral;

  // R / (3 r) with R = |N| / (12 |V|) (circumcentre p0 + N / (12 V)) and r = 3 |V| / sum(A_f).
  if (abs_volume < kVerdictTiny) {
    quality.radius_ratio = kDegenerateRatio;
  } else {
    const Vec3 circumcentre_numerator =
        a.squaredNorm() * b.cross(c) + b.squaredNorm() * c.cross(a) + c.squaredNorm() * a.cross(b);
    quality.radius_ratio = clamp_ratio(circumcentre_numerator.norm() * sum_face_areas /
                                       (108.0 * abs_volume * abs_volume));
  }

  // h_max / (2 sqrt(6) r) = sqrt(6) h_max sum(A_f) / (36 |V|).
  if (std::abs(six_volume) < kVerdictTiny) {
    quality.aspect_ratio = kDegenerateRatio;
  } else {
    quality.aspect_ratio =
        clamp_ratio(std::sqrt(6.0) * quality.max_edge * sum_face_areas / (36.0 * abs_volume));
  }

  if (abs_volume < kVerdictTiny || sum_squared_edges <= 0.0) {
    quality.mean_ratio = 0.0;
  } else {
    const double magnitude = 12.0 * std::cbrt(9.0 * abs_volume * abs_volume) / sum_squared_edges;
    quality.mean_ratio = six_volume < 0.0 ? -magnitude : magnitude;
  }
  return quality;
}

std::array<double, 6> tet_dihedral_angles_deg(const Vec3& p0, const Vec3& p1, const Vec3& p2,
                                              const Vec3& p3) {
  const std::array<Vec3, 4> face_normal = face_area_normals({&p0, &p1, &p2, &p3});
  return dihedral_angles_from_normals(face_normal, any_zero(face_normal));
}

}  // namespace softcut::fem
