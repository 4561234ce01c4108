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

// Corner positions of every tet, in local order, sorted: the mesh independent of its numbering.
std::vector<std::array<double, 12>> sorted_tet_corners(const TetMesh& mesh) {
  std::vector<std::array<double, 12>> all;
  for (TetId t : mesh.live_tets()) {
    std::array<double, 12> c{};
    for (int v = 0; v < 4; ++v)
      for (int k = 0; k < 3; ++k)
        c[static_cast<std::size_t>(3 * v + k)] = mesh.rest_position(mesh.tet(t)[static_cast<std::size_t>(v)])(k);
    all.push_back(c);
  }
  std::sort(all.begin(), all.end());
  return all;
}

TEST(BoxMesh, LongestAxisSlowestNumbersTheSameMeshAlongItsLength) {
  const BoxMeshSpec x_fastest{.min_corner = Vec3(0, 0, 0), .max_corner = Vec3(4, 2, 3), .cells = {4, 2, 3}};
  BoxMeshSpec banded = x_fastest;
  banded.numbering = BoxNumbering::longest_axis_slowest;
  const TetMesh a = make_box_mesh(x_fastest);
  const TetMesh b = make_box_mesh(banded);
  // x is the longest: y varies fastest, then z, then x. Node (i, j, k) has id j + 3 (k + 4 i).
  EXPECT_EQ(b.rest_position(2 + 3 * (1 + 4 * 3)), Vec3(3, 2, 1));
  EXPECT_EQ(sorted_tet_corners(a), sorted_tet_corners(b));
  EXPECT_TRUE(b.validate().empty());
  // Banded: a tet spans at most one cross-section (3 x 4 nodes) plus one row and one node of ids,
  // where x fastest spans one x-y layer (5 x 3 nodes) plus one row and one node.
  EXPECT_EQ(largest_edge_id_span(b), 3 * 4 + 3 + 1);
  EXPECT_EQ(largest_edge_id_span(a), 5 * 3 + 5 + 1);
}

// Every longest axis, a tie (the first axis wins, as in the assembler's slab axis) and single
// cells: the same tets, positive, ids non-decreasing along the slow axis.
TEST(BoxMesh, LongestAxisSlowestOnEveryAxisTiesAndSingleCells) {
  struct Case {
    Vec3 extent;
    std::array<int, 3> cells;
    int slow_axis;
  };
  for (const Case& c : {Case{Vec3(1, 1, 5), {1, 2, 5}, 2}, Case{Vec3(2, 5, 2), {2, 5, 1}, 1},
                        Case{Vec3(3, 3, 1), {3, 2, 1}, 0}, Case{Vec3(1, 1, 1), {1, 1, 1}, 0},
                        Case{Vec3(0.5, 2, 2), {1, 3, 4}, 1}}) {
    const BoxMeshSpec x_fastest{.min_corner = Vec3(0, 0, 0), .max_corner = c.extent, .cells = c.cells};
    BoxMeshSpec banded = x_fastest;
    banded.numbering = BoxNumbering::longest_axis_slowest;
    const TetMesh mesh = make_box_mesh(banded);
    SCOPED_TRACE(::testing::Message() << "cells " << c.cells[0] << " x " << c.cells[1] << " x " << c.cells[2]);
    EXPECT_EQ(sorted_tet_corners(mesh), sorted_tet_corners(make_box_mesh(x_fastest)));
    EXPECT_TRUE(mesh.validate().empty());
    for (TetId t : mesh.live_tets()) EXPECT_GT(mesh.signed_volume(t), 0.0);
    for (NodeId node = 1; node < static_cast<NodeId>(mesh.num_nodes()); ++node)
      EXPECT_LE(mesh.rest_position(node - 1)(c.slow_axis), mesh.rest_position(node)(c.slow_axis)) << "node " << node;
  }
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
