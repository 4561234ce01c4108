#include "softcut/cutting/mes_through_cut.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <string>

#include "softcut/cutting/segment_triangle.h"
#include "softcut/fem/mesh_generators.h"

namespace softcut::cutting {
namespace {

// A straight blade in the plane x = 0.37 + 0.1 y + 0.05 z, longer than the box is deep, swept
// across the whole box in one step: the tilted plane meets no grid vertex, and the strip's
// diagonal (from the first pose's low end to the second pose's high end) is chosen to miss the
// edges' crossing points, so no contact is degenerate and every tet it touches is cut through.
// (A diagonal from (y, z) = (-0.5, -0.5) to (1.5, 1.5) would run through the crossings of the
// edges along x at y = z, which segment_triangle_contact rightly reports as degenerate.)
SweptSurface tilted_plane_sweep(double y_from, double y_to, double z_low, double z_high) {
  auto on_plane = [](double y, double z) { return Vec3(0.37 + 0.1 * y + 0.05 * z, y, z); };
  return sweep(BladePose{{on_plane(y_from, z_low), on_plane(y_from, z_high)}},
               BladePose{{on_plane(y_to, z_low), on_plane(y_to, z_high)}});
}

TEST(MesThroughCut, PlanarSweepSplitsABoxMeshIntoTwoValidPiecesKeepingVolume) {
  fem::BoxMeshSpec spec;
  spec.cells = {4, 4, 4};
  fem::TetMesh mesh = fem::make_box_mesh(spec);
  const double volume = mesh.total_volume();
  const std::size_t tets_before = mesh.num_tets(), nodes_before = mesh.num_nodes();
  SpatialGrid grid = SpatialGrid::over_mesh(mesh, mesh.rest_positions());

  const TopologyChange result = cut_through(mesh, grid, tilted_plane_sweep(-0.45, 1.5, -0.5, 1.6));

  const auto violations = mesh.validate();
  EXPECT_TRUE(violations.empty()) << violations.size() << " violations, first: "
                                  << (violations.empty() ? "" : violations.front().message);
  EXPECT_EQ(mesh.connected_components().count, 2);
  // The sub-tets tile the cut tets exactly up to rounding of a few hundred determinants of O(1)
  // coordinates (~1e-16 each): 1e-12 relative is the requirement and far above that.
  EXPECT_NEAR(mesh.total_volume(), volume, 1e-12 * volume);
  mesh.for_each_tet(
      [&](fem::TetId t, const fem::TetNodes&) { EXPECT_GT(mesh.signed_volume(t), 0.0) << t; });
  // Every cut tet is in a complete class: A gives 4 sub-tets, B 6; each edge point two nodes.
  EXPECT_FALSE(result.removed_tets.empty());
  EXPECT_GE(result.added_tets.size(), 4 * result.removed_tets.size());
  EXPECT_LE(result.added_tets.size(), 6 * result.removed_tets.size());
  EXPECT_EQ(mesh.num_tets(), tets_before - result.removed_tets.size() + result.added_tets.size());
  EXPECT_EQ(mesh.num_nodes(), nodes_before + result.new_nodes.size());
  for (const CutNode& n : result.new_nodes) EXPECT_EQ(n.kind, PatternNodeKind::edge_point);
  // The grid follows the mesh.
  EXPECT_EQ(grid.size(), mesh.num_tets());
  for (fem::TetId t : result.added_tets) EXPECT_TRUE(grid.contains(t));
  // The two copies of each edge point sit at the same place, on opposite components.
  const auto components = mesh.connected_components();
  std::map<std::pair<fem::NodeId, fem::NodeId>, std::vector<fem::NodeId>> copies;
  for (const CutNode& n : result.new_nodes) copies[{n.parents[0], n.parents[1]}].push_back(n.node);
  for (const auto& [edge, nodes] : copies) {
    ASSERT_EQ(nodes.size(), 2u);
    EXPECT_EQ(mesh.rest_position(nodes[0]), mesh.rest_position(nodes[1]));
    const int side0 =
        components.label_of_tet[static_cast<std::size_t>(mesh.tets_of_node(nodes[0]).front())];
    const int side1 =
        components.label_of_tet[static_cast<std::size_t>(mesh.tets_of_node(nodes[1]).front())];
    EXPECT_NE(side0, side1);
  }
}

// The blade stops at y = 0.5, inside the box: tets along the cutting edge end partial (their
// front points on the faces the cutting edge pierces), the rest complete. The crack does not
// separate the box.
TEST(MesThroughCut, ABladeStoppingInsideLeavesAPartialCutInOnePiece) {
  fem::BoxMeshSpec spec;
  spec.cells = {3, 3, 3};
  fem::TetMesh mesh = fem::make_box_mesh(spec);
  const double volume = mesh.total_volume();
  SpatialGrid grid = SpatialGrid::over_mesh(mesh, mesh.rest_positions());
  const TopologyChange result = cut_through(mesh, grid, tilted_plane_sweep(-0.45, 0.5, -0.5, 1.6));
  const auto violations = mesh.validate();
  EXPECT_TRUE(violations.empty()) << violations.size() << " violations, first: "
                                  << (violations.empty() ? "" : violations.front().message);
  EXPECT_EQ(mesh.connected_components().count, 1);
  EXPECT_NEAR(mesh.total_volume(), volume, 1e-12 * volume);  // as in the through-cut test
  int face_points = 0;
  for (const CutNode& n : result.new_nodes) {
    if (n.kind != PatternNodeKind::face_point) continue;
    ++face_points;
    // The weights reproduce the node's position (a rounded construction: 1e-12 on O(1) data).
    fem::Vec3 x = fem::Vec3::Zero();
    for (std::size_t k = 0; k < 3; ++k) x += n.weights[k] * mesh.rest_position(n.parents[k]);
    EXPECT_LT((x - mesh.rest_position(n.node)).norm(), 1e-12);
    for (double w : n.weights) EXPECT_GT(w, 0.0);
  }
  EXPECT_GT(face_points, 0);
}

// The plane x = 0.5 holds a layer of grid vertices and the faces between them: every contact is
// exact. The symbolic perturbation moves the layer to one side (+x), so the cut runs through the
// tets on the other side, its points kLeastCutParameter from the layer: two pieces, valid, the
// volume kept. (Before the perturbation this sweep was refused as degenerate.)
TEST(MesThroughCut, ASweepThroughALayerOfVerticesCutsNextToIt) {
  fem::BoxMeshSpec spec;
  spec.cells = {2, 2, 2};
  fem::TetMesh mesh = fem::make_box_mesh(spec);
  const double volume = mesh.total_volume();
  SpatialGrid grid = SpatialGrid::over_mesh(mesh, mesh.rest_positions());
  const SweptSurface through_vertices = sweep(BladePose{{Vec3(0.5, -1, -1), Vec3(0.5, -1, 2)}},
                                              BladePose{{Vec3(0.5, 2, -1), Vec3(0.5, 2, 2)}});
  const TopologyChange result = cut_through(mesh, grid, through_vertices);
  const auto violations = mesh.validate();
  ASSERT_TRUE(violations.empty()) << violations.front().message;
  EXPECT_EQ(mesh.connected_components().count, 2);
  EXPECT_NEAR(mesh.total_volume(), volume, 1e-12 * volume);  // as in the first test
  ASSERT_FALSE(result.new_nodes.empty());
  for (const CutNode& n : result.new_nodes) {
    // Every cut edge runs from the layer (x = 0.5) to x = 0: the point sits next to its layer end.
    const Vec3 a = mesh.rest_position(n.parents[0]), b = mesh.rest_position(n.parents[1]);
    const double layer_weight = a.x() == 0.5 ? n.weights[0] : n.weights[1];
    EXPECT_EQ(std::min(a.x(), b.x()), 0.0);
    EXPECT_NEAR(layer_weight, 1 - kLeastCutParameter, 1e-15);
  }
  mesh.for_each_tet(
      [&](fem::TetId t, const fem::TetNodes&) { EXPECT_GT(mesh.signed_volume(t), 0.0) << t; });
}

// Random planar sweeps across a few meshes, stopping at random depths: every accepted step
// leaves a valid mesh with the volume kept, in two pieces when the blade went all the way
// through and one when the front stopped inside. A step refused for a degenerate contact must leave
// the mesh as it was. A failure prints its seed for replay.
TEST(MesThroughCut, RandomPlanarSweepsKeepTheMeshValid) {
  std::vector<std::pair<std::string, fem::TetMesh>> meshes;
  {
    fem::BoxMeshSpec spec;
    spec.cells = {4, 3, 5};
    meshes.emplace_back("box 4x3x5", fem::make_box_mesh(spec));
  }
  meshes.emplace_back("beam 2", fem::make_beam_mesh(2));
  int accepted = 0, through = 0, partial = 0;
  for (unsigned seed = 1; seed <= 120; ++seed) {
    std::mt19937 random(seed);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    const auto& [name, original] = meshes[seed % meshes.size()];
    fem::TetMesh mesh = original;
    const Eigen::AlignedBox3d bounds = [&] {
      Eigen::AlignedBox3d box;
      box.setEmpty();
      for (const fem::Vec3& x : mesh.rest_positions()) box.extend(x);
      return box;
    }();
    // A random plane through the box; a blade along one in-plane direction, longer than the
    // box's diagonal, swept along the other from outside to a random stop.
    const fem::Vec3 centre =
        bounds.min() +
        fem::Vec3(uniform(random), uniform(random), uniform(random)).cwiseProduct(bounds.sizes());
    std::normal_distribution<double> gaussian;
    const fem::Vec3 normal =
        fem::Vec3(gaussian(random), gaussian(random), gaussian(random)).normalized();
    const fem::Vec3 along = normal.unitOrthogonal();
    const fem::Vec3 across = normal.cross(along);
    const double reach = bounds.sizes().norm();
    const double stop = (uniform(random) < 0.5 ? 1.5 : uniform(random) * 0.6 - 0.3) * reach;
    auto pose = [&](double s) {
      return BladePose{{centre + s * across - reach * along, centre + s * across + reach * along}};
    };
    const SweptSurface surface = sweep(pose(-1.5 * reach), pose(stop));
    SpatialGrid grid = SpatialGrid::over_mesh(mesh, mesh.rest_positions());
    const double volume = mesh.total_volume();
    const std::size_t tets = mesh.num_tets();
    try {
      const TopologyChange result = cut_through(mesh, grid, surface);
      ++accepted;
      const auto problems = fem::check_topology_change(mesh, to_fem_change(result, mesh));
      ASSERT_TRUE(problems.empty()) << "seed " << seed << " on " << name << ": " << problems.front();
      const auto violations = mesh.validate();
      ASSERT_TRUE(violations.empty())
          << "seed " << seed << " on " << name << ": " << violations.front().message;
      ASSERT_NEAR(mesh.total_volume(), volume, 1e-12 * volume) << "seed " << seed << " on " << name;
      // On a convex mesh a planar crack separates it exactly when its front lies outside: no
      // front point was made.
      const bool front_inside =
          std::any_of(result.new_nodes.begin(), result.new_nodes.end(),
                      [](const CutNode& n) { return n.kind == PatternNodeKind::face_point; });
      const int expected_pieces = result.removed_tets.empty() || front_inside ? 1 : 2;
      ASSERT_EQ(mesh.connected_components().count, expected_pieces)
          << "seed " << seed << " on " << name;
      if (stop > reach) {
        EXPECT_FALSE(front_inside) << "seed " << seed;
      }
      if (!result.removed_tets.empty()) (front_inside ? partial : through) += 1;
    } catch (const std::runtime_error& refused) {
      ADD_FAILURE() << "a step was refused (exact contacts are perturbed, never refused): "
          << "seed " << seed << ": " << refused.what();
      EXPECT_EQ(mesh.num_tets(), tets) << "seed " << seed;
    }
  }
  RecordProperty("accepted", accepted);
  RecordProperty("through", through);
  RecordProperty("partial", partial);
  EXPECT_GT(accepted, 100);
  EXPECT_GT(through, 20);
  EXPECT_GT(partial, 20);
}

}  // namespace
}  // namespace softcut::cutting
