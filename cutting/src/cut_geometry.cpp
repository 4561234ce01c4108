#include "cut_geometry.h"

#include <stdexcept>

#include "softcut/cutting/segment_triangle.h"

namespace softcut::cutting::detail {

std::string edge_text(const fem::EdgeKey& edge) {
  return "edge (" + std::to_string(edge.nodes[0]) + ", " + std::to_string(edge.nodes[1]) + ")";
}

// The parameter of the swept surface's single crossing of `edge`, or nullopt if it misses.
std::optional<double> crossing_of(const fem::TetMesh& mesh, const fem::EdgeKey& edge,
                                  const SweptSurface& surface) {
  const fem::Vec3& p = mesh.rest_position(edge.nodes[0]);
  const fem::Vec3& q = mesh.rest_position(edge.nodes[1]);
  Eigen::AlignedBox3d edge_box(p.cwiseMin(q), p.cwiseMax(q));
  std::optional<double> parameter;
  for (const auto& triangle : surface.triangles) {
    Eigen::AlignedBox3d box;
    box.setEmpty();
    for (const Vec3& corner : triangle) box.extend(corner);
    if (!box.intersects(edge_box)) continue;
    const SegmentTriangleContact contact = segment_triangle_contact(p, q, triangle);
    if (contact.kind == ContactKind::miss) continue;
    if (contact.kind == ContactKind::degenerate)
      throw std::runtime_error("cutting: degenerate contact of the swept surface with " +
                               edge_text(edge) + " (snapping is not built)");
    if (parameter)
      throw std::runtime_error("cutting: the swept surface crosses " + edge_text(edge) + " twice");
    parameter = contact.parameter;
  }
  return parameter;
}

std::string face_text(const fem::FaceKey& face) {
  return "face (" + std::to_string(face.nodes[0]) + ", " + std::to_string(face.nodes[1]) + ", " +
         std::to_string(face.nodes[2]) + ")";
}

// Where the final cutting edge pierces `face` (at most once), or nullopt.
std::optional<fem::Vec3> front_point_of(const fem::TetMesh& mesh, const fem::FaceKey& face,
                                        const SweptSurface& surface) {
  const std::array<Vec3, 3> triangle{mesh.rest_position(face.nodes[0]),
                                     mesh.rest_position(face.nodes[1]),
                                     mesh.rest_position(face.nodes[2])};
  Eigen::AlignedBox3d face_box;
  face_box.setEmpty();
  for (const Vec3& corner : triangle) face_box.extend(corner);
  std::optional<fem::Vec3> point;
  for (const auto& [p, q] : surface.front) {
    if (!Eigen::AlignedBox3d(p.cwiseMin(q), p.cwiseMax(q)).intersects(face_box)) continue;
    const SegmentTriangleContact contact = segment_triangle_contact(p, q, triangle);
    if (contact.kind == ContactKind::miss) continue;
    if (contact.kind == ContactKind::degenerate)
      throw std::runtime_error("cutting: degenerate contact of the cutting edge with " +
                               face_text(face) + " (snapping is not built)");
    if (point)
      throw std::runtime_error("cutting: the cutting edge pierces " + face_text(face) + " twice");
    point = p + contact.parameter * (q - p);
  }
  return point;
}

// Barycentric weights of x (in the triangle's plane up to rounding) in the triangle abc.
std::array<double, 3> barycentric(const fem::Vec3& x, const fem::Vec3& a, const fem::Vec3& b,
                                  const fem::Vec3& c) {
  const fem::Vec3 n = (b - a).cross(c - a);
  const double area2 = n.squaredNorm();
  const double wa = n.dot((c - b).cross(x - b)) / area2;
  const double wb = n.dot((a - c).cross(x - c)) / area2;
  return {wa, wb, 1.0 - wa - wb};
}

}  // namespace softcut::cutting::detail
