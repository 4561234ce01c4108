#include <gtest/gtest.h>

#include "softcut/fem/mesh_generators.h"

namespace softcut::fem {
namespace {

TEST(BoxMesh, CountsVolumeAndValidity) {
  const TetMesh mesh = make_box_mesh({Vec3(-1, 0, 2), Vec3(1, 3, 2.5), {2, 3, 4}});
  EXPECT_EQ(mesh.num_nodes(), 3u * 4u * 5u);
  EXPECT_EQ(mesh.num_tets(), 6u * 2u * 3u * 4u);
  // Tolerance: a sum of 144 positive volumes of order 1e-2, so rounding stays near 1e-15.
  EXPECT_NEAR(mesh.total_volume(), 2.0 * 3.0 * 0.5, 1e-13);
  EXPECT_TRUE(mesh.validate().empty());
  EXPECT_EQ(mesh.connected_components().count, 1);
  // Boundary: 2 triangles per cell face on the six sides.
  EXPECT_EQ(mesh.num_boundary_faces(), 2u * 2u * (2 * 3 + 3 * 4 + 2 * 4));
  for (TetId t : mesh.live_tets()) EXPECT_GT(mesh.signed_volume(t), 0.0);
}

TEST(BoxMesh, NodeNumberingIsDocumentedOrder) {
  const TetMesh mesh = make_box_mesh({Vec3(0, 0, 0), Vec3(2, 3, 4), {2, 3, 4}});
  // Node (i, j, k) has id i + 3 * (j + 4 * k) and sits at (i, j, k) on this unit grid.
  EXPECT_EQ(mesh.rest_position(1 + 3 * (2 + 4 * 3)), Vec3(1, 2, 3));
}

TEST(BoxMesh, RejectsBadSpecs) {
  EXPECT_THROW(make_box_mesh({Vec3(0, 0, 0), Vec3(1, 1, 1), {0, 1, 1}}), std::invalid_argument);
  EXPECT_THROW(make_box_mesh({Vec3(0, 0, 0), Vec3(1, -1, 1), {1, 1, 1}}), std::invalid_argument);
  EXPECT_THROW(make_beam_mesh(0), std::invalid_argument);
}

class BeamMesh : public ::testing::TestWithParam<int> {};

TEST_P(BeamMesh, IsTheTenByOneByOneBeam) {
  const int n = GetParam();
  const TetMesh mesh = make_beam_mesh(n);
  EXPECT_EQ(mesh.num_tets(), static_cast<std::size_t>(60 * n * n * n));
  EXPECT_NEAR(mesh.total_volume(), 10.0, 1e-12);
  EXPECT_TRUE(mesh.validate().empty());
  double max_x = 0.0;
  for (const Vec3& p : mesh.rest_positions()) max_x = std::max(max_x, p.x());
  EXPECT_DOUBLE_EQ(max_x, 10.0);
}

INSTANTIATE_TEST_SUITE_P(Resolutions, BeamMesh, ::testing::Values(1, 2, 4));

}  // namespace
}  // namespace softcut::fem
