// A blade shorter than the tissue: its tip moves inside, and the path it draws is the bottom of
// the cut, a crack front that stays where the tip passed while the blade moves on (blade.h,
// CutTrail). The cut goes down to the tip's depth, opens above it and leaves the tissue in one
// piece.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "cut_checks.h"
#include "softcut/cutting/cutter_variant.h"
#include "softcut/cutting/mes_through_cut.h"
#include "softcut/cutting/spatial_grid.h"

namespace softcut::cutting {
namespace {

using testing::box_mesh;
using testing::expect_valid;

// The tilted plane of cut_checks.h (x = 0.37 + 0.1 y + 0.05 z), the blade from its tip at
// height `tip_z` up to z = 1.6, above the unit box.
BladePose short_blade(double y, double tip_z) {
  auto on_plane = [](double y_at, double z) { return Vec3(0.37 + 0.1 * y_at + 0.05 * z, y_at, z); };
  return BladePose{{on_plane(y, tip_z), on_plane(y, 1.6)}};
}

double boundary_area(const fem::TetMesh& mesh) {
  double area = 0.0;
  const auto x = mesh.rest_positions();
  for (const auto& face : mesh.boundary_faces()) {
    const auto& [a, b, c] = face.nodes;
    area += 0.5 * (x[static_cast<std::size_t>(b)] - x[static_cast<std::size_t>(a)])
                      .cross(x[static_cast<std::size_t>(c)] - x[static_cast<std::size_t>(a)])
                      .norm();
  }
  return area;
}

// Where an edge crossing lies (rest positions: the box is not deformed).
Vec3 crossing_point(const fem::TetMesh& mesh, const EdgeCrossing& crossing) {
  const auto x = mesh.rest_positions();
  return (1.0 - crossing.t) * x[static_cast<std::size_t>(crossing.edge[0])] +
         crossing.t * x[static_cast<std::size_t>(crossing.edge[1])];
}

// Steps the cutter through `poses` (step k from pose k to pose k + 1): validate() clean after
// every step and, without snapping, the sub-tets fill the box exactly (1e-12 as the issue asks).
void step_checked(Cutter& cutter, const fem::TetMesh& mesh, const std::vector<BladePose>& poses, double volume,
                  bool exact_volume, const std::string& context) {
  for (std::size_t k = 0; k + 1 < poses.size(); ++k) {
    cutter.step(poses[k], poses[k + 1]);
    const auto violations = mesh.validate();
    ASSERT_TRUE(violations.empty()) << context << " step " << k << ": " << violations.front().message;
    if (exact_volume) {
      ASSERT_NO_FATAL_FAILURE(expect_valid(mesh, volume, context + " step " + std::to_string(k)));
    }
  }
}

// The short blade at y = -0.45 + 0.15 k for k = 0 .. steps: a step of about a cell.
std::vector<BladePose> along_y(int steps, double tip_z) {
  std::vector<BladePose> poses;
  for (int k = 0; k <= steps; ++k) poses.push_back(short_blade(-0.45 + 0.15 * k, tip_z));
  return poses;
}

const CutterVariant kStateVariants[] = {CutterVariant::progressive_ss, CutterVariant::progressive_ss_shortcut,
                                        CutterVariant::hybrid, CutterVariant::mes};

// The blade, its tip at z = 0.43 (inside the 6^3 box, between two layers of nodes), crosses the
// whole box along y in 13 steps of 0.15 (about a cell each) and is withdrawn.
TEST(BladeTip, AShortBladeCutsDownToItsTipAndLeavesOnePiece) {
  const double tip_z = 0.43, cell = 1.0 / 6.0;
  for (const CutterVariant variant : kStateVariants)
    for (const double snap : {0.0, 0.15}) {
      const std::string context = std::string(to_string(variant)) + " snap " + std::to_string(snap);
      fem::TetMesh mesh = box_mesh(6);
      const double volume = mesh.total_volume(), area = boundary_area(mesh);
      Cutter cutter(variant, mesh, {}, snap);
      ASSERT_NO_FATAL_FAILURE(step_checked(cutter, mesh, along_y(13, tip_z), volume, snap == 0.0, context));
      const std::vector<EdgeCrossing> crossings = cutter.crossings();
      cutter.withdraw();
      ASSERT_TRUE(mesh.validate().empty()) << context << " after withdraw";
      EXPECT_EQ(mesh.connected_components().count, 1) << context << ": the tip stayed inside";

      // Every crossing lies on the strip, above the tip's path; some lie within a cell of it
      // (the cut reaches the tip's depth, not only the layers above it).
      ASSERT_FALSE(crossings.empty()) << context;
      double deepest = 2.0;
      for (const EdgeCrossing& crossing : crossings) {
        const double z = crossing_point(mesh, crossing).z();
        EXPECT_GT(z, tip_z - 1e-9) << context << ": a crossing below the tip";
        deepest = std::min(deepest, z);
      }
      EXPECT_LT(deepest, tip_z + cell) << context;
      // The crack is open down to the tip's path: its two faces add twice the cut's area,
      // 1 (along y) x 0.57 (from the tip up to the top) times the plane's tilt sqrt(1.0125). The
      // front is straight, so the piecewise-flat crack through the front points loses nothing;
      // 1e-4 relative covers points kept 1e-6 inside their faces. Snapping moves faces, so only
      // without it.
      if (snap == 0.0) {
        const double cut_area = 0.57 * std::sqrt(1.0125);
        EXPECT_NEAR(boundary_area(mesh) - area, 2.0 * cut_area, 1e-4 * cut_area) << context;
      }
    }
}

// The blade stops with its tip and its cutting edge inside the box: the crack front is the tip's
// path and the blade's last pose; the withdrawn blade leaves a pocket, still one piece.
TEST(BladeTip, AShortBladeStoppedInsideTheTissueLeavesAPocket) {
  for (const CutterVariant variant : kStateVariants)
    for (const double snap : {0.0, 0.15}) {
      const std::string context = std::string(to_string(variant)) + " snap " + std::to_string(snap);
      fem::TetMesh mesh = box_mesh(6);
      const double volume = mesh.total_volume(), area = boundary_area(mesh);
      Cutter cutter(variant, mesh, {}, snap);
      ASSERT_NO_FATAL_FAILURE(step_checked(cutter, mesh, along_y(7, 0.43), volume, snap == 0.0, context));
      cutter.withdraw();
      ASSERT_TRUE(mesh.validate().empty()) << context << " after withdraw";
      if (snap == 0.0) {
        ASSERT_NO_FATAL_FAILURE(expect_valid(mesh, volume, context));
      }
      EXPECT_EQ(mesh.connected_components().count, 1) << context;
      EXPECT_GT(boundary_area(mesh), area + 0.1) << context << ": the pocket is open";
    }
}

// A stab: the blade comes down from above the box and forward at once, its tip entering through
// the top face, then runs along at the tip's depth; the tip's path is a front from the entry on.
TEST(BladeTip, AStabIncisionEntersFromAboveAndRunsAtDepth) {
  std::vector<BladePose> poses;
  for (int k = 0; k <= 9; ++k)  // the tip down to z = 0.4 over the first five steps
    poses.push_back(short_blade(0.05 + 0.12 * k, std::max(0.4, 1.2 - 0.16 * k)));
  for (const CutterVariant variant : kStateVariants)
    for (const double snap : {0.0, 0.15}) {
      const std::string context = std::string(to_string(variant)) + " snap " + std::to_string(snap);
      fem::TetMesh mesh = box_mesh(6);
      const double volume = mesh.total_volume();
      Cutter cutter(variant, mesh, {}, snap);
      ASSERT_NO_FATAL_FAILURE(step_checked(cutter, mesh, poses, volume, snap == 0.0, context));
      const std::vector<EdgeCrossing> crossings = cutter.crossings();
      cutter.withdraw();
      ASSERT_TRUE(mesh.validate().empty()) << context << " after withdraw";
      if (snap == 0.0) {
        ASSERT_NO_FATAL_FAILURE(expect_valid(mesh, volume, context));
      }
      EXPECT_EQ(mesh.connected_components().count, 1) << context;
      ASSERT_FALSE(crossings.empty()) << context;
      for (const EdgeCrossing& crossing : crossings)
        EXPECT_GT(crossing_point(mesh, crossing).z(), 0.4 - 1e-9) << context << ": below the tip";
    }
}

// Poses computed the way a caller often does, the end of step k as y0 + h and the start of step
// k + 1 as -0.45 + (k + 1) h, differ by an ulp; here the tip then ends step 5 an ulp beyond the
// node layer y = 0.75 and starts step 6 another ulp beyond it, so neither path of the tip crossed
// the face there and a tet held one front point (refused). The cutters continue from the pose
// the last step ended at when the new one is the same up to rounding (CuttingDirection).
TEST(BladeTip, PosesThatDifferByRoundingBetweenStepsJoinTheTipsPath) {
  const auto blade = [](double y) {
    auto on_plane = [](double y_at, double z) { return Vec3(0.52 - 0.2 * y_at + 0.05 * z, y_at, z); };
    return BladePose{{on_plane(y, 0.43), on_plane(y, 1.6)}};
  };
  for (const CutterVariant variant : kStateVariants) {
    fem::TetMesh mesh = box_mesh(4);
    const double volume = mesh.total_volume();
    Cutter cutter(variant, mesh);
    for (int k = 0; k < 9; ++k) {
      const double y0 = -0.45 + 0.2 * k, y1 = y0 + 0.2;
      ASSERT_NO_THROW(cutter.step(blade(y0), blade(y1))) << to_string(variant) << " step " << k;
      ASSERT_NO_FATAL_FAILURE(expect_valid(mesh, volume, std::string(to_string(variant)) + " step " + std::to_string(k)));
    }
    cutter.withdraw();
    EXPECT_TRUE(mesh.validate().empty());
    EXPECT_EQ(mesh.connected_components().count, 1);
  }
}

// The same short blade's whole sweep cut in one step (cut_through, non-progressive MES): the
// tip's path is the front of a partial cut, so every tet along it is left in a partial class.
TEST(BladeTip, OneStepCutOfAShortBladeLeavesAPartialCutDownToItsTip) {
  fem::TetMesh mesh = box_mesh(6);
  const double volume = mesh.total_volume(), area = boundary_area(mesh);
  SpatialGrid grid = SpatialGrid::over_mesh(mesh, mesh.rest_positions());
  const TopologyChange change = cut_through(mesh, grid, sweep(short_blade(-0.45, 0.43), short_blade(1.5, 0.43)));
  EXPECT_FALSE(change.added_tets.empty());
  ASSERT_NO_FATAL_FAILURE(expect_valid(mesh, volume, "cut_through"));
  EXPECT_EQ(mesh.connected_components().count, 1);
  const double cut_area = 0.57 * std::sqrt(1.0125);  // as in the stepped cut above
  EXPECT_NEAR(boundary_area(mesh) - area, 2.0 * cut_area, 1e-4 * cut_area);
}

}  // namespace
}  // namespace softcut::cutting
