#pragma once
// Where a tet edge meets one triangle of the swept surface, decided with exact orientation
// predicates (exact_predicates.h): the answer "crosses" or "misses" is never a rounding
// accident. A contact that is not a transversal crossing of the triangle's interior (an end of
// the edge on the triangle's plane, the edge's line through an edge or corner of the triangle, the
// edge within the plane) is reported as `degenerate`, for the cutter to resolve deliberately
// (snapping or a symbolic perturbation), not silently.

#include <array>

#include "softcut/cutting/blade.h"

namespace softcut::cutting {

enum class ContactKind {
  miss,        // no common point (exactly)
  crossing,    // the open segment crosses the open triangle transversally at one point
  degenerate,  // any other contact (see above)
};

struct SegmentTriangleContact {
  ContactKind kind = ContactKind::miss;
  // For a crossing: the point is p + parameter (q - p), parameter in (0, 1). The parameter itself
  // is a rounded construction; only the kind is exact.
  double parameter = 0.0;
};

SegmentTriangleContact segment_triangle_contact(const Vec3& p, const Vec3& q,
                                                const std::array<Vec3, 3>& triangle);

}  // namespace softcut::cutting
