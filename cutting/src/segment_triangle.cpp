#include "softcut/cutting/segment_triangle.h"

#include <algorithm>
#include <cmath>

#include "softcut/cutting/exact_predicates.h"

namespace softcut::cutting {
namespace {

// A segment in the triangle's plane: a miss if a separating axis exists among the triangle's
// edge normals and the segment's normal (the separating axis theorem for convex sets in the
// plane), else a degenerate contact. In-plane orientations are exact orient3d signs against a
// point off the plane; a degenerate triangle (no such point among the tries) is a miss.
SegmentTriangleContact coplanar_contact(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b,
                                        const Vec3& c) {
  const Vec3 normal = (b - a).cross(c - a);
  Vec3 off = a + normal;
  if (orient3d(a, b, c, off) == 0) {
    off = a + Vec3::UnitX();
    if (orient3d(a, b, c, off) == 0) off = a + Vec3::UnitY();
    if (orient3d(a, b, c, off) == 0) off = a + Vec3::UnitZ();
    if (orient3d(a, b, c, off) == 0) return {};  // a flat triangle has no interior to cross
  }
  auto in_plane = [&](const Vec3& x, const Vec3& y, const Vec3& z) {
    return orient3d(x, y, z, off);
  };
  // Triangle edge (u, v) with opposite corner w separates if p and q lie strictly beyond it.
  for (const auto& [u, v, w] :
       {std::array<const Vec3*, 3>{&a, &b, &c}, std::array<const Vec3*, 3>{&b, &c, &a},
        std::array<const Vec3*, 3>{&c, &a, &b}}) {
    const int inside = in_plane(*u, *v, *w);
    if (in_plane(*u, *v, p) == -inside && in_plane(*u, *v, q) == -inside) return {};
  }
  const int sa = in_plane(p, q, a), sb = in_plane(p, q, b), sc = in_plane(p, q, c);
  if (sa == sb && sb == sc && sa != 0) return {};
  return {ContactKind::degenerate, 0.0};
}

}  // namespace

SegmentTriangleContact segment_triangle_contact(const Vec3& p, const Vec3& q,
                                                const std::array<Vec3, 3>& triangle) {
  const Vec3& a = triangle[0];
  const Vec3& b = triangle[1];
  const Vec3& c = triangle[2];
  const int side_p = orient3d(a, b, c, p);
  const int side_q = orient3d(a, b, c, q);
  if (side_p == side_q && side_p != 0) return {};  // both ends strictly on one side
  // The line p q against the triangle's edges: the signs of the three tets (p, q, edge) agree
  // exactly when the line passes through the triangle's interior.
  const int ab = orient3d(p, q, a, b);
  const int bc = orient3d(p, q, b, c);
  const int ca = orient3d(p, q, c, a);
  const bool all_positive = ab > 0 && bc > 0 && ca > 0;
  const bool all_negative = ab < 0 && bc < 0 && ca < 0;
  const bool some_positive = ab > 0 || bc > 0 || ca > 0;
  const bool some_negative = ab < 0 || bc < 0 || ca < 0;
  if (side_p == 0 || side_q == 0) {
    // An end on the plane (or the whole edge in it): a contact only if the line meets the
    // closed triangle, i.e. the three signs do not disagree.
    if (side_p == 0 && side_q == 0) return coplanar_contact(p, q, a, b, c);
    if (some_positive && some_negative) return {};
    return {ContactKind::degenerate, 0.0};
  }
  if (some_positive && some_negative) return {};
  if (!all_positive && !all_negative)
    return {ContactKind::degenerate, 0.0};  // through an edge or corner

  // Transversal: the parameter from the signed distances to the plane (a rounded construction,
  // clamped into the open interval the predicates certified).
  const Vec3 normal = (b - a).cross(c - a);
  const double dp = normal.dot(p - a);
  const double dq = normal.dot(q - a);
  double t = dp / (dp - dq);
  t = std::clamp(t, std::nextafter(0.0, 1.0), std::nextafter(1.0, 0.0));
  return {ContactKind::crossing, t};
}

}  // namespace softcut::cutting
