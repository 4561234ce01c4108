// The keyframed blade (blade_trajectory.h): poses between keyframes, clamping outside them, the
// interval of a step during which the blade moves, and bad input.

#include "softcut/cutting/blade_trajectory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace softcut::cutting {
namespace {

TEST(BladeTrajectory, InterpolatesPositionAndRotation) {
  const BladeTrajectory trajectory(
      {Vec3(0, 0, 0), Vec3(1, 0, 0)},
      {BladeKeyframe{1.0, Vec3(0, 0, 0), Eigen::Quaterniond::Identity()},
       BladeKeyframe{3.0, Vec3(2, 0, 0), Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()))}});
  const BladePose middle = trajectory.pose(2.0);
  // Halfway: translated by 1, turned 45 degrees about z.
  EXPECT_TRUE(middle.points[0].isApprox(Vec3(1, 0, 0), 1e-14));
  EXPECT_TRUE(middle.points[1].isApprox(Vec3(1 + std::sqrt(0.5), std::sqrt(0.5), 0), 1e-14));
  EXPECT_TRUE(trajectory.pose(-5.0).points[1].isApprox(Vec3(1, 0, 0), 1e-14)) << "clamped before the start";
  EXPECT_FALSE(trajectory.active_interval(0.0, 0.5).has_value());
  EXPECT_FALSE(trajectory.active_interval(3.0, 4.0).has_value());
  const auto active = trajectory.active_interval(0.5, 1.5);
  ASSERT_TRUE(active.has_value());
  EXPECT_EQ(active->first, 1.0);
  EXPECT_EQ(active->second, 1.5);
  EXPECT_THROW(BladeTrajectory({Vec3(0, 0, 0), Vec3(0, 0, 0)}, {BladeKeyframe{0}, BladeKeyframe{1}}),
               std::invalid_argument);
  EXPECT_THROW(BladeTrajectory({Vec3(0, 0, 0), Vec3(1, 0, 0)}, {BladeKeyframe{1}, BladeKeyframe{1}}),
               std::invalid_argument);
}

}  // namespace
}  // namespace softcut::cutting
