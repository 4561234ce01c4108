// A blade that steps back along its cut (blade.h, CuttingDirection): the back of a scalpel cuts
// nothing, so such a step sweeps nothing and the crack keeps its furthest extent; the next
// forward step sweeps from the retracted pose over the cut already made into new tissue.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "cut_checks.h"
#include "softcut/cutting/cutter_variant.h"

namespace softcut::cutting {
namespace {

using testing::box_mesh;
using testing::expect_valid;
using testing::tilted_blade;

// The tilted plane of cut_checks.h swept along y through the 6^3 box in 12 steps; with
// `reversals`, after steps 3, 6 and 9 the blade goes back by 0.4 of a step (one retracting step)
// before going on.
std::vector<BladePose> sweep_path(bool reversals) {
  std::vector<BladePose> poses;
  const int steps = 12;
  const auto y = [&](double k) { return -0.45 + 1.95 * k / steps; };
  for (int k = 0; k <= steps; ++k) {
    poses.push_back(tilted_blade(y(k)));
    if (reversals && k % 3 == 0 && k > 0 && k < steps) poses.push_back(tilted_blade(y(k - 0.4)));
  }
  return poses;
}

TEST(BladeReversal, AStepBackAlongTheCutSweepsNothingAndTheCutEndsAsWithout) {
  for (const CutterVariant variant : {CutterVariant::progressive_ss, CutterVariant::progressive_ss_shortcut,
                                      CutterVariant::hybrid, CutterVariant::mes})
    for (const double snap : {0.0, 0.15}) {
      const std::string context = std::string(to_string(variant)) + " snap " + std::to_string(snap);
      fem::TetMesh straight = box_mesh(6);
      const double volume = straight.total_volume();
      {
        Cutter cutter(variant, straight, {}, snap);
        const auto poses = sweep_path(false);
        for (std::size_t k = 0; k + 1 < poses.size(); ++k) cutter.step(poses[k], poses[k + 1]);
        cutter.withdraw();
      }
      fem::TetMesh mesh = box_mesh(6);
      Cutter cutter(variant, mesh, {}, snap);
      const auto poses = sweep_path(true);
      for (std::size_t k = 0; k + 1 < poses.size(); ++k) {
        ASSERT_NO_THROW(cutter.step(poses[k], poses[k + 1])) << context << " step " << k;
        ASSERT_TRUE(mesh.validate().empty()) << context << " step " << k;
      }
      cutter.withdraw();
      EXPECT_EQ(cutter.totals().retractions, 3) << context;
      EXPECT_EQ(mesh.connected_components().count, 2) << context;
      if (snap == 0.0) {
        // Without snapping the same edges are cut at the same parameters (each edge's crossing of
        // the one plane, up to the rounding of the strip it was found on): the same tets.
        expect_valid(mesh, volume, context);
        EXPECT_EQ(mesh.num_tets(), straight.num_tets()) << context;
      }
    }
}

// Which pose a step sweeps from: the first motion sets the direction; a step back (within 45
// degrees) and the steps that stay behind that pose sweep nothing; the step that passes it
// sweeps from it; a sideways step is forward; after a withdrawal any motion starts a new cut.
TEST(BladeReversal, AStepSweepsFromThePoseTheBladeRetractedFrom) {
  CuttingDirection direction;
  const auto at = [](double x, double y) { return BladePose{{Vec3(x, y, 0), Vec3(x, y, 1)}}; };
  EXPECT_EQ(direction.sweep_start(at(0, 0), at(1, 0))->points, at(0, 0).points);
  EXPECT_FALSE(direction.sweep_start(at(1, 0), at(0.5, 0.1)));   // back
  EXPECT_FALSE(direction.sweep_start(at(0.5, 0.1), at(0.8, 0)));  // forward, still behind x = 1
  EXPECT_EQ(direction.sweep_start(at(0.8, 0), at(1.5, 0))->points, at(1, 0).points);  // past it
  EXPECT_EQ(direction.sweep_start(at(1.5, 0), at(1.5, 0))->points, at(1.5, 0).points);  // a pause
  EXPECT_EQ(direction.sweep_start(at(1.5, 0), at(1.5, 1))->points, at(1.5, 0).points);  // sideways
  EXPECT_FALSE(direction.sweep_start(at(1.5, 1), at(1.5, 0.2)));  // back against the sideways motion
  direction.reset();
  EXPECT_EQ(direction.sweep_start(at(1.5, 0.2), at(0, 0))->points, at(1.5, 0.2).points);
}

// A step whose first pose is the last step's last one up to rounding sweeps from that pose exactly
// (so the strips share their edge and the paths of the blade's ends join); a real jump of the
// blade is swept from where the caller put it.
TEST(CuttingDirection, AStepFromTheLastPoseUpToRoundingSweepsFromItExactly) {
  CuttingDirection direction;
  const BladePose first = tilted_blade(0.1), second = tilted_blade(0.3), third = tilted_blade(0.5);
  ASSERT_EQ(direction.sweep_start(first, second)->points, first.points);
  BladePose rounded = second;
  for (Vec3& point : rounded.points) point.y() = std::nextafter(std::nextafter(point.y(), 2.0), 2.0);
  ASSERT_NE(rounded.points, second.points);
  EXPECT_EQ(direction.sweep_start(rounded, third)->points, second.points);
  BladePose jumped = third;
  for (Vec3& point : jumped.points) point.y() += 1e-3;
  EXPECT_EQ(direction.sweep_start(jumped, tilted_blade(0.7))->points, jumped.points);
}

}  // namespace
}  // namespace softcut::cutting
