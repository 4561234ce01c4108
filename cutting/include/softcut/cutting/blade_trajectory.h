#pragma once
// A keyframed blade: the cutting edge as a polyline in its own frame, and keyframes (time,
// position, rotation) that pose it in the world. Between keyframes the position is interpolated
// linearly and the rotation by spherical linear interpolation (slerp) of unit quaternions, so a
// blade turning at constant rate between two keyframes turns about one axis.

#include <Eigen/Geometry>

#include <optional>
#include <vector>

#include "softcut/cutting/blade.h"

namespace softcut::cutting {

struct BladeKeyframe {
  double time = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
};

class BladeTrajectory {
 public:
  // `edge`: the cutting edge in the blade frame (at least two points, no zero-length segment);
  // `keyframes`: at least two, at strictly increasing times. Throws std::invalid_argument.
  BladeTrajectory(std::vector<Eigen::Vector3d> edge, std::vector<BladeKeyframe> keyframes);

  double start_time() const { return keyframes_.front().time; }
  double end_time() const { return keyframes_.back().time; }

  // The blade's pose at `time`, clamped to [start_time, end_time].
  BladePose pose(double time) const;

  // The part of the step [t0, t1] in which the blade moves, clamped to the trajectory, or
  // nothing if the step lies wholly before its start or after its end.
  std::optional<std::pair<double, double>> active_interval(double t0, double t1) const;

 private:
  std::vector<Eigen::Vector3d> edge_;
  std::vector<BladeKeyframe> keyframes_;
};

}  // namespace softcut::cutting
