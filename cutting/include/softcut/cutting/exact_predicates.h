#pragma once
// Exact geometric predicates on double coordinates, so that the cutter's topological decisions
// (does this edge cross the swept surface? on which side is this vertex?) never depend on
// rounding luck.
//
// orient3d follows Shewchuk (1997, "Adaptive precision floating-point arithmetic and fast robust
// geometric predicates"): a floating-point evaluation with a forward error bound, and only when
// the bound cannot certify the sign, an exact evaluation in expansion arithmetic (sums of
// non-overlapping doubles; products split exactly with fma). Exact for all finite inputs whose
// products neither overflow nor underflow.

#include <Eigen/Core>

namespace softcut::cutting {

// Sign (+1, 0, -1) of det(b - a, c - a, d - a): +1 when the tet (a, b, c, d) is positively
// oriented in the sense of fem::signed_tet_volume, i.e. d lies on the side of the plane (a, b, c)
// that its right-hand normal (b - a) x (c - a) points to.
int orient3d(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
             const Eigen::Vector3d& d);

// The same sign evaluated exactly, without the floating-point filter (for tests and for callers
// that already know the filter fails).
int orient3d_exact(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                   const Eigen::Vector3d& d);

}  // namespace softcut::cutting
