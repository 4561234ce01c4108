#include "softcut/cutting/blade.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace softcut::cutting {
namespace {

void check_pose(const BladePose& pose, const char* name) {
  if (pose.points.size() < 2)
    throw std::invalid_argument(std::string("sweep: blade pose '") + name + "' has " +
                                std::to_string(pose.points.size()) +
                                " points; the cutting edge needs at least 2");
  for (std::size_t i = 0; i < pose.points.size(); ++i)
    if (!pose.points[i].allFinite())
      throw std::invalid_argument(std::string("sweep: blade pose '") + name + "' point " +
                                  std::to_string(i) + " has a non-finite coordinate");
}

int twist_subdivisions(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  // The quad a b c d of one segment is the bilinear patch
  //   P(u, s) = a + u (b - a) + s (d - a) + u s w,   w = a - b + c - d,
  // which the blade's points sweep when they move straight. Split along one diagonal, the piece
  // u in [u0, u0 + du] deviates from its two triangles by at most |w . n| du / 4 (at the middle
  // of each triangle; n the unit normal of the piece, spanned by b - a and the travel
  // d - a + u w at its middle): a blade turning about its direction of travel (w across the
  // strip) folds two long triangles by as much as the whole twist. Pieces are made narrow enough
  // that every fold stays below kFlatness of the step's mean travel.
  constexpr double kFlatness = 1.0 / 64.0;
  constexpr int kMostPieces = 64;
  const Vec3 w = a - b + c - d;
  const double travel = 0.5 * ((d - a).norm() + (c - b).norm());
  if (!(travel > 0.0) || !(w.norm() > 0.0)) return 1;  // a pause, or a planar parallelogram
  const auto largest_fold = [&](int pieces) {
    double largest = 0.0;
    for (int k = 0; k < pieces; ++k) {
      const double u = (k + 0.5) / pieces;
      const Vec3 normal = (b - a).cross(d - a + u * w);
      if (normal.norm() > 0.0)
        largest = std::max(largest, std::abs(w.dot(normal.normalized())) / (4.0 * pieces));
    }
    return largest;
  };
  int pieces = 1;  // a power of two, so that the split points of any two steps nest
  while (pieces < kMostPieces && largest_fold(pieces) > kFlatness * travel) pieces *= 2;
  return pieces;
}

}  // namespace

SweptSurface sweep(const BladePose& from, const BladePose& to) {
  check_pose(from, "from");
  check_pose(to, "to");
  if (from.points.size() != to.points.size())
    throw std::invalid_argument("sweep: the poses have " + std::to_string(from.points.size()) +
                                " and " + std::to_string(to.points.size()) +
                                " points; a blade keeps its point count");
  SweptSurface surface;
  surface.bounds.setEmpty();
  for (std::size_t i = 0; i + 1 < from.points.size(); ++i) {
    const int pieces = twist_subdivisions(from.points[i], from.points[i + 1], to.points[i + 1],
                                          to.points[i]);
    // Piece ends along the segment in both poses; the ends themselves are the pose's points.
    const auto along = [&](const BladePose& pose, int k) -> Vec3 {
      if (k == 0) return pose.points[i];
      if (k == pieces) return pose.points[i + 1];
      const double u = static_cast<double>(k) / pieces;
      return (1.0 - u) * pose.points[i] + u * pose.points[i + 1];
    };
    Vec3 a = along(from, 0), d = along(to, 0);
    for (int k = 0; k < pieces; ++k) {
      const Vec3 b = along(from, k + 1), c = along(to, k + 1);
      // Quad a b c d: triangles (a, b, c) and (a, c, d) share a-c in opposite directions; the
      // next piece's (b, ., c) shares b-c with (a, b, c) reversed as well.
      surface.triangles.push_back({a, b, c});
      surface.triangles.push_back({a, c, d});
      surface.front.push_back({d, c});
      surface.start.push_back({a, b});
      for (const Vec3& p : {a, b, c, d}) surface.bounds.extend(p);
      a = b;
      d = c;
    }
  }
  surface.end_paths = {{{from.points.front(), to.points.front()}, {from.points.back(), to.points.back()}}};
  surface.moved = from.points != to.points;
  return surface;
}

namespace {

// Whether two poses are the same up to rounding: every point within 1e-9 of the larger pose
// size (its largest coordinate magnitude plus its extent).
bool same_pose_but_rounding(const BladePose& a, const BladePose& b) {
  if (a.points.size() != b.points.size()) return false;
  Eigen::AlignedBox3d box;
  box.setEmpty();
  double magnitude = 0.0;
  for (const Vec3& p : a.points) {
    box.extend(p);
    magnitude = std::max(magnitude, p.cwiseAbs().maxCoeff());
  }
  const double tolerance = 1e-9 * (magnitude + box.sizes().norm());
  for (std::size_t i = 0; i < a.points.size(); ++i)
    if ((a.points[i] - b.points[i]).norm() > tolerance) return false;
  return true;
}

}  // namespace

std::optional<BladePose> CuttingDirection::sweep_start(const BladePose& given_from, const BladePose& to) {
  // Continue exactly from where the last step left the blade when `given_from` is that pose.
  const BladePose& from =
      last_to_ && last_to_->points != given_from.points && same_pose_but_rounding(*last_to_, given_from)
          ? *last_to_
          : given_from;
  const std::optional<BladePose> start = sweep_start_from(from, to);
  last_to_ = to;
  return start;
}

std::optional<BladePose> CuttingDirection::sweep_start_from(const BladePose& from, const BladePose& to) {
  if (from.points.size() != to.points.size()) return from;
  const std::size_t count = from.points.size();
  const bool directed = last_motion_.size() == count;
  if (resume_from_ && resume_from_->points.size() == count && directed) {
    // Behind the pose it retracted from: no point beyond it along the cutting direction.
    bool beyond = false;
    for (std::size_t i = 0; i < count; ++i)
      beyond = beyond || (to.points[i] - resume_from_->points[i]).dot(last_motion_[i]) > 0.0;
    if (!beyond) return std::nullopt;
    BladePose start = std::move(*resume_from_);
    resume_from_.reset();
    for (std::size_t i = 0; i < count; ++i) last_motion_[i] = to.points[i] - start.points[i];
    return start;
  }
  const double cos_45 = std::sqrt(0.5);
  bool moved = false, all_back = directed;
  std::vector<Vec3> motion(count);
  for (std::size_t i = 0; i < count; ++i) {
    motion[i] = to.points[i] - from.points[i];
    if (motion[i].squaredNorm() == 0.0) continue;
    moved = true;
    all_back = all_back && motion[i].dot(last_motion_[i]) <
                               -cos_45 * motion[i].norm() * last_motion_[i].norm();
  }
  if (!moved) return from;  // a pause sweeps nothing anyway
  if (all_back) {
    resume_from_ = from;
    return std::nullopt;
  }
  last_motion_ = std::move(motion);
  return from;
}

}  // namespace softcut::cutting
