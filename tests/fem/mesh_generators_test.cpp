#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <vector>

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

// The largest id difference over the mesh's tet edges (the matrix's half bandwidth in nodes).
NodeId largest_edge_id_span(const TetMesh& mesh) {
  NodeId span = 0;
  for (TetId t : mesh.live_tets()) {
    const TetNodes& nodes = mesh.tet(t);
    span = std::max(span, *std::max_element(nodes.begin(), nodes.end()) - *std::min_element(nodes.begin(), nodes.end()));
  }
  return span;
}

TEST(BoxMesh, LongestAxisSlowestNumbersTheSameMeshAlongItsLength) {
  const BoxMeshSpec x_fastest{.min_corner = Vec3(0, 0, 0), .max_corner = Vec3(4, 2, 3), .cells = {4, 2, 3}};
  BoxMeshSpec banded = x_fastest;
  banded.numbering = BoxNumbering::longest_axis_slowest;
  const TetMesh a = make_box_mesh(x_fastest);
  const TetMesh b = make_box_mesh(banded);
  // x has the most cells: y varies fastest, then z, then x. Node (i, j, k) has id j + 3 (k + 4 i).
  EXPECT_EQ(b.rest_position(2 + 3 * (1 + 4 * 3)), Vec3(3, 2, 1));
  // The same tets (as corner positions, in the same local order) and the same geometry.
  ASSERT_EQ(a.num_tets(), b.num_tets());
  std::vector<std::array<double, 12>> corners_a, corners_b;
  const auto corners = [](const TetMesh& mesh, TetId t) {
    std::array<double, 12> c{};
    for (int v = 0; v < 4; ++v)
      for (int k = 0; k < 3; ++k) c[static_cast<std::size_t>(3 * v + k)] = mesh.rest_position(mesh.tet(t)[static_cast<std::size_t>(v)])(k);
    return c;
  };
  for (TetId t : a.live_tets()) corners_a.push_back(corners(a, t));
  for (TetId t : b.live_tets()) corners_b.push_back(corners(b, t));
  std::sort(corners_a.begin(), corners_a.end());
  std::sort(corners_b.begin(), corners_b.end());
  EXPECT_EQ(corners_a, corners_b);
  EXPECT_TRUE(b.validate().empty());
  // Banded: a tet spans at most one cross-section (3 x 4 nodes) plus one row and one node of ids,
  // where x fastest spans one x-y layer (5 x 3 nodes) plus one row and one node.
  EXPECT_EQ(largest_edge_id_span(b), 3 * 4 + 3 + 1);
  EXPECT_EQ(largest_edge_id_span(a), 5 * 3 + 5 + 1);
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
  // Numbered along its length: ids grow with x, one (n + 1) x (n + 1) cross-section at a time.
  for (NodeId node = 1; node < static_cast<NodeId>(mesh.num_nodes()); ++node)
    EXPECT_LE(mesh.rest_position(node - 1).x(), mesh.rest_position(node).x()) << "node " << node;
}

INSTANTIATE_TEST_SUITE_P(Resolutions, BeamMesh, ::testing::Values(1, 2, 4));

}  // namespace
}  // namespace softcut::fem
