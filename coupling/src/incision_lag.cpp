#include "softcut/coupling/incision_lag.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace softcut::coupling {

IncisionLag incision_lag(std::span<const cutting::IncisionPoint> open,
                         std::span<const cutting::EdgeCrossing> crossings, std::span<const int> depth,
                         const Eigen::VectorXd& positions, const Eigen::Vector3d& motion) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const double length = motion.norm();
  if (!(length > 0.0)) return {kNaN, kNaN};
  const Eigen::Vector3d direction = motion / length;
  const auto along = [&](fem::NodeId n) -> double {
    return positions.segment<3>(3 * static_cast<Eigen::Index>(n)).dot(direction);
  };
  const auto in_range = [&](fem::NodeId n) {
    return n >= 0 && 3 * static_cast<Eigen::Index>(n) + 2 < positions.size();
  };
  constexpr double kNone = -std::numeric_limits<double>::infinity();
  // Per part (surface, core): the farthest and the nearest crossing, the farthest open point.
  double reached[2] = {kNone, kNone}, started[2] = {-kNone, -kNone}, opened[2] = {kNone, kNone};
  const auto part_of = [&](int d) { return d == 0 ? 0 : d >= kCoreDepth ? 1 : -1; };
  for (const cutting::EdgeCrossing& crossing : crossings) {
    const auto [a, b] = crossing.edge;
    if (!in_range(a) || !in_range(b)) continue;
    const int part = part_of(cutting::depth_of({fem::kInvalidNode, {a, b, fem::kInvalidNode}}, depth));
    if (part < 0) continue;
    const double at = (1 - crossing.t) * along(a) + crossing.t * along(b);
    reached[part] = std::max(reached[part], at);
    started[part] = std::min(started[part], at);
  }
  for (const cutting::IncisionPoint& point : open) {
    if (!in_range(point.node)) continue;
    const int part = part_of(cutting::depth_of(point, depth));
    if (part >= 0) opened[part] = std::max(opened[part], along(point.node));
  }
  // Nothing open yet: the incision lags by all the cut has crossed.
  const auto lag = [&](int part) {
    if (!std::isfinite(reached[part])) return kNaN;
    return std::max(0.0, reached[part] - (std::isfinite(opened[part]) ? opened[part] : started[part]));
  };
  return {lag(0), lag(1)};
}

}  // namespace softcut::coupling
