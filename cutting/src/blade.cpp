#include "softcut/cutting/blade.h"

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
    const Vec3& a = from.points[i];
    const Vec3& b = from.points[i + 1];
    const Vec3& c = to.points[i + 1];
    const Vec3& d = to.points[i];
    // Quad a b c d: triangles (a, b, c) and (a, c, d) share a-c in opposite directions; the next
    // segment's (b, ., c) shares b-c with (a, b, c) reversed as well.
    surface.triangles.push_back({a, b, c});
    surface.triangles.push_back({a, c, d});
    surface.front.push_back({d, c});
    for (const Vec3* p : {&a, &b, &c, &d}) surface.bounds.extend(*p);
  }
  return surface;
}

}  // namespace softcut::cutting
