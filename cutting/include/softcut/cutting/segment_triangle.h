#pragma once
// Where a tet edge meets one triangle of the swept surface, decided with exact orientation
// predicates (exact_predicates.h): the answer "crosses" or "misses" is never a rounding
// accident. A contact that is not a transversal crossing of the triangle's interior (an end of
// the edge on the triangle's plane, the edge's line through an edge or corner of the triangle, the
// edge within the plane) is reported as `degenerate`: element deletion takes it as a touch.
// The cutters decide with symbolic_crossing instead, where no contact is degenerate.

#include <array>
#include <optional>

#include "softcut/cutting/blade.h"
#include "softcut/cutting/symbolic_perturbation.h"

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

// The least distance, as a fraction of the edge, between a cut point and the ends of its edge
// (and, for a point in a face, the least barycentric weight). A contact that the symbolic
// perturbation resolves at a vertex, an edge or in a plane has its rounded position on the
// boundary (parameter 0 or 1, or anywhere along a coplanar edge); it is placed this far inside,
// where the sub-tets it makes keep a volume that rounding cannot flip (about 1e-6 of their
// tet's, against rounding errors near 1e-16 relative). Snapping, when on, takes such points to
// the vertex instead.
inline constexpr double kLeastCutParameter = 1e-6;

// The crossing of the segment p q with the triangle after the symbolic perturbation
// (symbolic_perturbation.h): its parameter t (the point p + t (q - p)) if the open segment
// crosses the open triangle there, else nullopt. There is no degenerate answer: a segment that
// touches the triangle exactly is decided by the perturbed points, consistently with every other
// predicate on them (a segment through the shared edge or corner of a strip's triangles crosses
// exactly one of them). A triangle with two corners the same symbolic point has no area even
// perturbed, and is missed. The parameter is a rounded construction clamped to
// [kLeastCutParameter, 1 - kLeastCutParameter]; for a segment in the triangle's plane it is the
// middle of the part of the segment inside the triangle.
std::optional<double> symbolic_crossing(const SymbolicPoint& p, const SymbolicPoint& q,
                                        const std::array<SymbolicPoint, 3>& triangle);

// How the segment p q (mesh nodes) crosses a whole swept strip, by symbolic_crossing with each
// triangle whose box meets the segment's (the strip's corners are blade points).
struct StripCrossing {
  int crossings = 0;       // 0 (a miss, or two that cancel), 1, or more (not representable)
  double parameter = 0.0;  // of the single crossing
};
// Crossings of triangles that share an edge (two corners with equal coordinates) cancel, pair by
// pair (so three crossings of which two share an edge are one):
// across that edge the strip is folded, by the rounding of its corners or truly, and passes the
// segment twice, which leaves its ends on one side. A segment lying in a strip's plane up to
// rounding meets this wherever it crosses a shared edge; without the cancellation the step
// would be refused.
StripCrossing strip_crossing(const SymbolicPoint& p, const SymbolicPoint& q, const SweptSurface& strip);

}  // namespace softcut::cutting
