#include "softcut/cutting/segment_triangle.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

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

namespace {

// The middle of the part of p + t (q - p), t in [0, 1], inside the triangle abc, for a segment in
// the triangle's plane (rounded half-plane clipping against each edge, with the triangle's normal
// giving the inner side); 0.5 if rounding leaves nothing.
double middle_of_coplanar_overlap(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b,
                                  const Vec3& c) {
  const Vec3 normal = (b - a).cross(c - a);
  double low = 0.0, high = 1.0;
  for (const auto& [u, v] : {std::pair{&a, &b}, std::pair{&b, &c}, std::pair{&c, &a}}) {
    // inside(t) = normal . ((v - u) x (p + t (q - p) - u)) >= 0, linear in t.
    const Vec3 edge_normal = normal.cross(*v - *u);  // points into the triangle
    const double at_p = edge_normal.dot(p - *u);
    const double slope = edge_normal.dot(q - p);
    if (slope > 0) low = std::max(low, -at_p / slope);
    else if (slope < 0) high = std::min(high, -at_p / slope);
    else if (at_p < 0) return 0.5;
  }
  return low <= high && std::isfinite(low) && std::isfinite(high) ? 0.5 * (low + high) : 0.5;
}

}  // namespace

std::optional<double> symbolic_crossing(const SymbolicPoint& p, const SymbolicPoint& q,
                                        const std::array<SymbolicPoint, 3>& triangle) {
  const SymbolicPoint& a = triangle[0];
  const SymbolicPoint& b = triangle[1];
  const SymbolicPoint& c = triangle[2];
  if (a == b || b == c || c == a || p == q) return std::nullopt;  // no area, or no segment
  // In general position (which the perturbation guarantees) the open segment crosses the open
  // triangle exactly when its ends are on opposite sides of the plane and the signs of the three
  // tets (p, q, edge) agree (the line passes through the interior).
  const int side_p = orient3d_symbolic(a, b, c, p);
  const int side_q = orient3d_symbolic(a, b, c, q);
  if (side_p == 0 || side_p == side_q) return std::nullopt;
  const int ab = orient3d_symbolic(p, q, a, b);
  if (ab == 0 || orient3d_symbolic(p, q, b, c) != ab || orient3d_symbolic(p, q, c, a) != ab)
    return std::nullopt;

  // Where: from the exact (unperturbed) sides of the ends; an end on the plane is the point
  // itself, an edge in the plane meets the triangle along a stretch whose middle is taken.
  const Vec3& x0 = p.position();
  const Vec3& x1 = q.position();
  const int exact_p = orient3d(a.position(), b.position(), c.position(), x0);
  const int exact_q = orient3d(a.position(), b.position(), c.position(), x1);
  double t = 0.5;
  if (exact_p == 0 && exact_q == 0) {
    t = middle_of_coplanar_overlap(x0, x1, a.position(), b.position(), c.position());
  } else if (exact_p == 0) {
    t = 0.0;
  } else if (exact_q == 0) {
    t = 1.0;
  } else {
    const Vec3 normal = (b.position() - a.position()).cross(c.position() - a.position());
    const double dp = normal.dot(x0 - a.position());
    const double dq = normal.dot(x1 - a.position());
    if (dp != dq) t = dp / (dp - dq);
    if (!std::isfinite(t)) t = 0.5;
  }
  return std::clamp(t, kLeastCutParameter, 1.0 - kLeastCutParameter);
}

StripCrossing strip_crossing(const SymbolicPoint& p, const SymbolicPoint& q, const SweptSurface& strip) {
  const Vec3& x0 = p.position();
  const Vec3& x1 = q.position();
  const Eigen::AlignedBox3d segment_box(x0.cwiseMin(x1), x0.cwiseMax(x1));
  struct Crossing {
    std::size_t triangle;
    double parameter;
  };
  std::vector<Crossing> crossings;
  for (std::size_t i = 0; i < strip.triangles.size(); ++i) {
    const auto& triangle = strip.triangles[i];
    Eigen::AlignedBox3d box;
    box.setEmpty();
    for (const Vec3& corner : triangle) box.extend(corner);
    if (!box.intersects(segment_box)) continue;
    const std::optional<double> t = symbolic_crossing(
        p, q,
        {SymbolicPoint::blade_point(triangle[0]), SymbolicPoint::blade_point(triangle[1]),
         SymbolicPoint::blade_point(triangle[2])});
    if (t) crossings.push_back({i, *t});
  }
  // Crossings of two triangles that share an edge cancel, pair by pair (a fold between them);
  // what is left is the strip's real crossings.
  const auto share_an_edge = [&](std::size_t i, std::size_t j) {
    int shared = 0;
    for (const Vec3& a : strip.triangles[i])
      for (const Vec3& b : strip.triangles[j]) shared += a == b;
    return shared >= 2;
  };
  for (bool cancelled = true; cancelled && crossings.size() >= 2;) {
    cancelled = false;
    for (std::size_t i = 0; i < crossings.size() && !cancelled; ++i)
      for (std::size_t j = i + 1; j < crossings.size() && !cancelled; ++j)
        if (share_an_edge(crossings[i].triangle, crossings[j].triangle)) {
          crossings.erase(crossings.begin() + static_cast<std::ptrdiff_t>(j));
          crossings.erase(crossings.begin() + static_cast<std::ptrdiff_t>(i));
          cancelled = true;
        }
  }
  StripCrossing result;
  result.crossings = static_cast<int>(crossings.size());
  if (!crossings.empty()) result.parameter = crossings.front().parameter;
  return result;
}

}  // namespace softcut::cutting
