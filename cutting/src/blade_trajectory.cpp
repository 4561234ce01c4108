#include "softcut/cutting/blade_trajectory.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace softcut::cutting {

BladeTrajectory::BladeTrajectory(std::vector<Eigen::Vector3d> edge, std::vector<BladeKeyframe> keyframes)
    : edge_(std::move(edge)), keyframes_(std::move(keyframes)) {
  if (edge_.size() < 2) throw std::invalid_argument("BladeTrajectory: the cutting edge needs at least two points");
  for (std::size_t i = 0; i < edge_.size(); ++i) {
    if (!edge_[i].allFinite()) throw std::invalid_argument("BladeTrajectory: edge point " + std::to_string(i) + " is not finite");
    if (i > 0 && (edge_[i] - edge_[i - 1]).norm() == 0.0)
      throw std::invalid_argument("BladeTrajectory: edge segment " + std::to_string(i - 1) + " has zero length");
  }
  if (keyframes_.size() < 2) throw std::invalid_argument("BladeTrajectory: at least two keyframes are needed");
  for (std::size_t i = 0; i < keyframes_.size(); ++i) {
    const BladeKeyframe& k = keyframes_[i];
    if (!std::isfinite(k.time) || !k.position.allFinite() || !k.rotation.coeffs().allFinite() ||
        k.rotation.norm() == 0.0)
      throw std::invalid_argument("BladeTrajectory: keyframe " + std::to_string(i) + " is not finite");
    if (i > 0 && !(k.time > keyframes_[i - 1].time))
      throw std::invalid_argument("BladeTrajectory: keyframe times must increase strictly (keyframe " +
                                  std::to_string(i) + ")");
    keyframes_[i].rotation.normalize();
  }
}

BladePose BladeTrajectory::pose(double time) const {
  const double t = std::clamp(time, start_time(), end_time());
  // The keyframe interval holding t: the first keyframe whose time is >= t ends it.
  const auto after = std::lower_bound(keyframes_.begin(), keyframes_.end(), t,
                                      [](const BladeKeyframe& k, double value) { return k.time < value; });
  const BladeKeyframe& b = after == keyframes_.begin() ? keyframes_.front() : *after;
  const BladeKeyframe& a = after == keyframes_.begin() ? keyframes_.front() : *(after - 1);
  const double s = b.time > a.time ? (t - a.time) / (b.time - a.time) : 0.0;
  const Eigen::Vector3d position = (1.0 - s) * a.position + s * b.position;
  const Eigen::Quaterniond rotation = a.rotation.slerp(s, b.rotation);
  BladePose pose;
  pose.points.reserve(edge_.size());
  for (const Eigen::Vector3d& p : edge_) pose.points.push_back(rotation * p + position);
  return pose;
}

std::optional<std::pair<double, double>> BladeTrajectory::active_interval(double t0, double t1) const {
  const double from = std::max(t0, start_time());
  const double to = std::min(t1, end_time());
  if (!(to > from)) return std::nullopt;
  return std::pair{from, to};
}

}  // namespace softcut::cutting
