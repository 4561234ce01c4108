#include "softcut/cutting/element_deletion.h"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "softcut/fem/mesh_generators.h"
#include "softcut/fem/topology_change.h"

namespace softcut::cutting {
namespace {

fem::TetMesh box_4() {
  fem::BoxMeshSpec spec;
  spec.cells = {4, 4, 4};
  return fem::make_box_mesh(spec);
}

BladePose tilted_blade(double y) {
  auto on_plane = [](double y_at, double z) { return Vec3(0.37 + 0.1 * y_at + 0.05 * z, y_at, z); };
  return BladePose{{on_plane(y, -0.5), on_plane(y, 1.6)}};
}

// Only the two non-manifold boundary kinds may remain (element_deletion.h explains why).
void expect_valid_but_for_non_manifold(const fem::TetMesh& mesh, const std::string& context) {
  for (const auto& violation : mesh.validate())
    EXPECT_TRUE(is_acceptable_after_deletion(violation)) << context << ": " << violation.message;
  mesh.for_each_tet([&](fem::TetId t, const fem::TetNodes&) {
    EXPECT_GT(mesh.signed_volume(t), 0.0) << context << " tet " << t;
  });
}

std::set<fem::TetId> touched_by_brute_force(const fem::TetMesh& mesh, const SweptSurface& surface) {
  std::set<fem::TetId> touched;
  mesh.for_each_tet([&](fem::TetId t, const fem::TetNodes& tet) {
    std::array<Vec3, 4> corners;
    for (std::size_t k = 0; k < 4; ++k) corners[k] = mesh.rest_position(tet[k]);
    for (const auto& triangle : surface.triangles)
      if (triangle_touches_tet(triangle, corners)) touched.insert(t);
  });
  return touched;
}

TEST(ElementDeletion, TriangleTetContactIsClosedAndExact) {
  const std::array<Vec3, 4> tet{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  // Wholly inside: no edge or face crossing, still touching.
  EXPECT_TRUE(triangle_touches_tet({Vec3(0.1, 0.1, 0.1), Vec3(0.2, 0.1, 0.1), Vec3(0.1, 0.2, 0.1)}, tet));
  // Through the middle.
  EXPECT_TRUE(triangle_touches_tet({Vec3(-1, -1, 0.2), Vec3(3, -1, 0.2), Vec3(-1, 3, 0.2)}, tet));
  // Grazing a vertex only (closed sets touch).
  EXPECT_TRUE(triangle_touches_tet({Vec3(1, -1, -1), Vec3(1, 1, -1), Vec3(1, 0, 2)}, tet));
  // Just past that vertex, and far away: no contact.
  EXPECT_FALSE(triangle_touches_tet({Vec3(1.001, -1, -1), Vec3(1.001, 1, -1), Vec3(1.001, 0, 2)}, tet));
  EXPECT_FALSE(triangle_touches_tet({Vec3(5, 5, 5), Vec3(6, 5, 5), Vec3(5, 6, 5)}, tet));
}

TEST(ElementDeletion, RemovesExactlyTheTouchedTetsAndSeparatesTheBox) {
  fem::TetMesh mesh = box_4();
  const double volume = mesh.total_volume();
  const SweptSurface surface = sweep(tilted_blade(-0.45), tilted_blade(1.5));
  const std::set<fem::TetId> expected = touched_by_brute_force(mesh, surface);
  ElementDeletionCutter cutter(mesh);
  const CutStepReport report = cutter.step(tilted_blade(-0.45), tilted_blade(1.5));
  EXPECT_EQ(std::set<fem::TetId>(report.change.removed_tets.begin(), report.change.removed_tets.end()),
            expected);
  EXPECT_EQ(report.counters.tets_removed, static_cast<int>(expected.size()));
  EXPECT_TRUE(report.change.new_nodes.empty());
  EXPECT_TRUE(report.change.added_tets.empty());
  EXPECT_TRUE(fem::check_topology_change(mesh, to_fem_change(report.change, mesh)).empty());
  expect_valid_but_for_non_manifold(mesh, "one step");
  EXPECT_EQ(mesh.connected_components().count, 2);
  EXPECT_LT(mesh.total_volume(), volume);  // the baseline loses the removed band
}

// Steps along the same plane remove the same tets as one long step (the strips' union is the
// same closed set), and the mesh stays acceptable after every step, in the rest and in a
// sheared configuration.
TEST(ElementDeletion, ProgressiveStepsRemoveWhatOneStepRemoves) {
  fem::TetMesh reference = box_4();
  ElementDeletionCutter(reference).step(tilted_blade(-0.45), tilted_blade(1.5));
  for (const bool deformed : {false, true}) {
    fem::TetMesh mesh = box_4();
    std::vector<Vec3> current;
    for (const Vec3& p : mesh.rest_positions()) current.push_back(p + Vec3(0.2 * p.z(), 0, 0));
    const std::span<const Vec3> positions =
        deformed ? std::span<const Vec3>(current) : std::span<const Vec3>();
    ElementDeletionCutter cutter(mesh, positions);
    const int steps = 6;
    for (int k = 0; k < steps; ++k) {
      auto pose = [&](double y) {
        BladePose blade = tilted_blade(y);
        if (deformed)
          for (Vec3& p : blade.points) p.x() += 0.2 * p.z();  // the same shear as the body
        return blade;
      };
      const auto report = cutter.step(pose(-0.45 + 1.95 * k / steps),
                                      pose(-0.45 + 1.95 * (k + 1) / steps), positions);
      EXPECT_TRUE(fem::check_topology_change(mesh, to_fem_change(report.change, mesh)).empty());
      expect_valid_but_for_non_manifold(mesh, "step " + std::to_string(k));
    }
    // The shear is affine, so the deformed cut touches the same tets as the rest cut.
    EXPECT_EQ(mesh.live_tets(), reference.live_tets()) << (deformed ? "sheared" : "rest");
  }
}

}  // namespace
}  // namespace softcut::cutting
