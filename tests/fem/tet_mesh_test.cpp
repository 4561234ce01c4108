#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "softcut/fem/mesh_generators.h"
#include "softcut/fem/tet_mesh.h"

namespace softcut::fem {
namespace {

using Kind = MeshViolation::Kind;

// A unit right-corner tet: nodes 0..3 at the origin and the three unit points (positive).
TetMesh corner_tet() {
  TetMesh mesh;
  mesh.add_node({0, 0, 0});
  mesh.add_node({1, 0, 0});
  mesh.add_node({0, 1, 0});
  mesh.add_node({0, 0, 1});
  mesh.add_tet({0, 1, 2, 3});
  return mesh;
}

// Adds the tet, swapping its last two nodes if needed so its signed volume is positive.
TetId add_positive_tet(TetMesh& mesh, TetNodes nodes) {
  const auto& x = [&](int i) -> const Vec3& { return mesh.rest_position(nodes[static_cast<std::size_t>(i)]); };
  if (signed_tet_volume(x(0), x(1), x(2), x(3)) < 0.0) std::swap(nodes[2], nodes[3]);
  return mesh.add_tet(nodes);
}

bool has_violation(const std::vector<MeshViolation>& violations, Kind kind) {
  return std::any_of(violations.begin(), violations.end(),
                     [&](const MeshViolation& v) { return v.kind == kind; });
}

std::string describe(const std::vector<MeshViolation>& violations) {
  std::string text;
  for (const auto& v : violations) text += to_string(v.kind) + ": " + v.message + "\n";
  return text;
}

TEST(TetMesh, SingleTetIsValidWithFourBoundaryFaces) {
  const TetMesh mesh = corner_tet();
  EXPECT_TRUE(mesh.validate().empty()) << describe(mesh.validate());
  EXPECT_EQ(mesh.num_tets(), 1u);
  EXPECT_EQ(mesh.num_boundary_faces(), 4u);
  EXPECT_NEAR(mesh.total_volume(), 1.0 / 6.0, 1e-16);
  EXPECT_TRUE(mesh.is_hull_tet(0));
}

TEST(TetMesh, BoundaryFacesPointOutward) {
  const TetMesh mesh = make_box_mesh({Vec3(0, 0, 0), Vec3(2, 1, 1), {2, 1, 1}});
  const Vec3 center(1.0, 0.5, 0.5);
  for (const BoundaryFace& face : mesh.boundary_faces()) {
    const Vec3& a = mesh.rest_position(face.nodes[0]);
    const Vec3& b = mesh.rest_position(face.nodes[1]);
    const Vec3& c = mesh.rest_position(face.nodes[2]);
    const Vec3 normal = (b - a).cross(c - a);
    // The box is convex, so every outward normal points away from its centre.
    EXPECT_GT(normal.dot((a + b + c) / 3.0 - center), 0.0) << "tet " << face.tet;
  }
}

TEST(TetMesh, SlotsAreReusedAndIdsStayStable) {
  TetMesh mesh = make_box_mesh({Vec3(0, 0, 0), Vec3(1, 1, 1), {1, 1, 1}});
  ASSERT_EQ(mesh.num_tets(), 6u);
  const TetNodes kept = mesh.tet(5);
  const TetNodes removed = mesh.tet(2);
  std::vector<std::pair<TetId, int>> faces_facing_removed;
  for (int f = 0; f < 4; ++f) {
    const TetId n = mesh.neighbor_across_face(2, f);
    if (n == kInvalidTet) continue;
    for (int g = 0; g < 4; ++g)
      if (mesh.neighbor_across_face(n, g) == 2) faces_facing_removed.emplace_back(n, g);
  }
  ASSERT_FALSE(faces_facing_removed.empty());
  mesh.remove_tet(2);
  EXPECT_FALSE(mesh.is_live(2));
  EXPECT_EQ(mesh.num_tets(), 5u);
  EXPECT_EQ(mesh.tet_slot_count(), 6u);
  EXPECT_EQ(mesh.tet(5), kept);
  EXPECT_THROW(mesh.tet(2), std::invalid_argument);
  EXPECT_THROW(mesh.remove_tet(2), std::invalid_argument);
  // The neighbours' faces toward the removed tet are now boundary faces.
  for (const auto& [tet, face] : faces_facing_removed) EXPECT_TRUE(mesh.is_boundary_face(tet, face));
  EXPECT_EQ(mesh.add_tet(removed), 2);
  for (const auto& [tet, face] : faces_facing_removed) EXPECT_EQ(mesh.neighbor_across_face(tet, face), 2);
  EXPECT_TRUE(mesh.validate().empty()) << describe(mesh.validate());
  EXPECT_EQ(mesh.live_tets(), (std::vector<TetId>{0, 1, 2, 3, 4, 5}));
}

TEST(TetMesh, NodesAreAppendOnly) {
  TetMesh mesh = corner_tet();
  EXPECT_EQ(mesh.add_node({2, 2, 2}), 4);
  mesh.remove_tet(0);
  EXPECT_EQ(mesh.num_nodes(), 5u);
  EXPECT_EQ(mesh.rest_position(3), Vec3(0, 0, 1));
  EXPECT_TRUE(mesh.tets_of_node(0).empty());
}

TEST(TetMesh, AddTetRejectsBadNodeIds) {
  TetMesh mesh = corner_tet();
  EXPECT_THROW(mesh.add_tet({0, 1, 2, 7}), std::invalid_argument);
  EXPECT_THROW(mesh.add_tet({0, 1, 2, -1}), std::invalid_argument);
  EXPECT_THROW(mesh.add_tet({0, 1, 1, 3}), std::invalid_argument);
  EXPECT_EQ(mesh.num_tets(), 1u);
  EXPECT_TRUE(mesh.validate().empty());
}

TEST(TetMesh, FaceAdjacencyFindsTheNeighbour) {
  TetMesh mesh = corner_tet();
  mesh.add_node({1, 1, 1});
  // Tet 1 sits on the far side of face (1,2,3), which is face 0 of tet 0.
  const TetId neighbour = add_positive_tet(mesh, {1, 2, 3, 4});
  EXPECT_EQ(mesh.neighbor_across_face(0, 0), neighbour);
  EXPECT_EQ(mesh.neighbor_across_face(0, 1), kInvalidTet);
  EXPECT_EQ(mesh.tets_of_face(make_face_key(3, 2, 1)).size(), 2u);
  EXPECT_EQ(mesh.tets_of_edge(make_edge_key(2, 1)).size(), 2u);
  EXPECT_EQ(mesh.tets_of_edge(make_edge_key(0, 4)).size(), 0u);
  EXPECT_EQ(mesh.num_boundary_faces(), 6u);
  EXPECT_TRUE(mesh.validate().empty()) << describe(mesh.validate());
}

TEST(TetMesh, ValidateReportsInvertedTet) {
  TetMesh mesh;
  mesh.add_node({0, 0, 0});
  mesh.add_node({1, 0, 0});
  mesh.add_node({0, 1, 0});
  mesh.add_node({0, 0, 1});
  mesh.add_tet({0, 2, 1, 3});
  const auto violations = mesh.validate();
  ASSERT_TRUE(has_violation(violations, Kind::non_positive_volume)) << describe(violations);
  EXPECT_EQ(violations.front().tets, std::vector<TetId>{0});
  EXPECT_NE(violations.front().message.find("tet 0"), std::string::npos);
}

TEST(TetMesh, ValidateReportsFlatTet) {
  TetMesh mesh;
  mesh.add_node({0, 0, 0});
  mesh.add_node({1, 0, 0});
  mesh.add_node({0, 1, 0});
  mesh.add_node({1, 1, 0});
  mesh.add_tet({0, 1, 2, 3});
  EXPECT_TRUE(has_violation(mesh.validate(), Kind::non_positive_volume));
}

TEST(TetMesh, ValidateReportsNonFinitePosition) {
  TetMesh mesh = corner_tet();
  mesh.set_rest_position(2, Vec3(0, std::numeric_limits<double>::quiet_NaN(), 0));
  const auto violations = mesh.validate();
  ASSERT_TRUE(has_violation(violations, Kind::non_finite_position)) << describe(violations);
  EXPECT_EQ(violations.front().nodes, std::vector<NodeId>{2});
}

TEST(TetMesh, ValidateReportsFaceSharedByThreeTets) {
  TetMesh mesh = corner_tet();
  mesh.add_node({1, 1, 1});
  mesh.add_node({2, 2, 2});
  add_positive_tet(mesh, {1, 2, 3, 4});
  add_positive_tet(mesh, {1, 2, 3, 5});
  const auto violations = mesh.validate();
  ASSERT_TRUE(has_violation(violations, Kind::overfull_face)) << describe(violations);
  const auto overfull = std::find_if(violations.begin(), violations.end(),
                                     [](const auto& v) { return v.kind == Kind::overfull_face; });
  EXPECT_EQ(overfull->tets, (std::vector<TetId>{0, 1, 2}));
  // Removing the extra tet restores a valid mesh: the face bookkeeping stayed exact.
  mesh.remove_tet(1);
  EXPECT_TRUE(mesh.validate().empty()) << describe(mesh.validate());
  EXPECT_EQ(mesh.neighbor_across_face(0, 0), 2);
}

TEST(TetMesh, ValidateReportsInconsistentOrientationOfSharedFace) {
  // Two positive tets on the same side of face (0,1,2): they overlap and induce the same
  // orientation on the shared face.
  TetMesh mesh = corner_tet();
  mesh.add_node({0.2, 0.2, 2.0});
  mesh.add_tet({0, 1, 2, 4});
  const auto violations = mesh.validate();
  EXPECT_TRUE(has_violation(violations, Kind::inconsistent_face_orientation)) << describe(violations);
}

TEST(TetMesh, ValidateReportsTJunction) {
  // Face (1,2,3) of the corner tet is covered on the other side by two tets that split edge
  // (1,2) at its midpoint 5: a hanging node the boundary check must catch.
  TetMesh mesh = corner_tet();
  const NodeId apex = mesh.add_node({1, 1, 1});
  const NodeId midpoint = mesh.add_node({0.5, 0.5, 0});
  add_positive_tet(mesh, {1, 3, midpoint, apex});
  add_positive_tet(mesh, {midpoint, 3, 2, apex});
  for (TetId t : mesh.live_tets()) ASSERT_GT(mesh.signed_volume(t), 0.0) << "tet " << t;
  // The big face and the two half faces overlap on the common plane, so the boundary edges
  // (1,3) and (2,3) each carry four boundary faces.
  const auto violations = mesh.validate();
  EXPECT_TRUE(has_violation(violations, Kind::non_manifold_boundary_edge)) << describe(violations);
}

TEST(TetMesh, ValidateReportsHangingNodeOnAnOpenSurface) {
  // A T-junction where nothing else closes the edges: two tets glued on face (0,1,2) of the corner
  // tet, but one of them has split edge (0,1) at its midpoint: half-edges lose their twins.
  TetMesh mesh = corner_tet();
  const NodeId below = mesh.add_node({0.3, 0.3, -1});
  const NodeId midpoint = mesh.add_node({0.5, 0, 0});
  add_positive_tet(mesh, {0, midpoint, 2, below});
  add_positive_tet(mesh, {midpoint, 1, 2, below});
  const auto violations = mesh.validate();
  EXPECT_TRUE(has_violation(violations, Kind::open_boundary_edge) ||
              has_violation(violations, Kind::non_manifold_boundary_edge))
      << describe(violations);
  EXPECT_FALSE(violations.empty());
}

TEST(TetMesh, ValidateReportsTetsTouchingAtOneVertex) {
  TetMesh mesh = corner_tet();
  const NodeId a = mesh.add_node({-1, 0, 0});
  const NodeId b = mesh.add_node({0, -1, 0});
  const NodeId c = mesh.add_node({0, 0, -1});
  add_positive_tet(mesh, {0, a, c, b});
  const auto violations = mesh.validate();
  ASSERT_EQ(violations.size(), 1u) << describe(violations);
  EXPECT_EQ(violations[0].kind, Kind::non_manifold_boundary_vertex);
  EXPECT_EQ(violations[0].nodes, std::vector<NodeId>{0});
}

TEST(TetMesh, ValidateReportsTetsSharingOnlyAnEdge) {
  TetMesh mesh = corner_tet();
  const NodeId a = mesh.add_node({0, -1, 0});
  const NodeId b = mesh.add_node({0, 0, -1});
  add_positive_tet(mesh, {0, 1, a, b});
  EXPECT_TRUE(has_violation(mesh.validate(), Kind::non_manifold_boundary_edge))
      << describe(mesh.validate());
}

TEST(TetMesh, HullIsTetsWithASurfaceVertex) {
  const TetMesh mesh = make_box_mesh({Vec3(0, 0, 0), Vec3(3, 3, 3), {3, 3, 3}});
  const std::vector<bool> hull = mesh.hull_tet_flags();
  // Every cube but the centre one has a corner on the boundary, and each Kuhn tet holds both
  // its cube's lowest and highest corner, so exactly the centre cube's 6 tets are core.
  std::size_t core = 0;
  for (TetId t : mesh.live_tets()) {
    EXPECT_EQ(hull[static_cast<std::size_t>(t)], mesh.is_hull_tet(t)) << "tet " << t;
    if (!hull[static_cast<std::size_t>(t)]) ++core;
  }
  EXPECT_EQ(core, 6u);
  const std::vector<bool> surface = mesh.surface_node_flags();
  EXPECT_EQ(std::count(surface.begin(), surface.end(), false), 8);
  for (NodeId n = 0; n < static_cast<NodeId>(mesh.num_nodes()); ++n)
    EXPECT_EQ(surface[static_cast<std::size_t>(n)], mesh.is_surface_node(n)) << "node " << n;
}

TEST(TetMesh, ComponentsCountFaceConnectedPieces) {
  TetMesh mesh = make_box_mesh({Vec3(0, 0, 0), Vec3(2, 1, 1), {2, 1, 1}});
  EXPECT_EQ(mesh.connected_components().count, 1);
  // A second, disjoint box.
  const NodeId base = static_cast<NodeId>(mesh.num_nodes());
  const TetMesh other = make_box_mesh({Vec3(5, 0, 0), Vec3(6, 1, 1), {1, 1, 1}});
  for (const Vec3& p : other.rest_positions()) mesh.add_node(p);
  other.for_each_tet([&](TetId, const TetNodes& n) {
    mesh.add_tet({n[0] + base, n[1] + base, n[2] + base, n[3] + base});
  });
  const auto components = mesh.connected_components();
  EXPECT_EQ(components.count, 2);
  EXPECT_EQ(components.label_of_tet[0], 0);
  EXPECT_EQ(components.label_of_tet.back(), 1);
  EXPECT_TRUE(mesh.validate().empty()) << describe(mesh.validate());
}

TEST(TetMesh, RandomRemoveAndReinsertKeepsAdjacencyExact) {
  // Adjacency is maintained incrementally; after any sequence of removals and re-insertions it
  // must equal the adjacency of the mesh built from scratch.
  TetMesh mesh = make_box_mesh({Vec3(0, 0, 0), Vec3(1, 1, 1), {3, 3, 3}});
  const TetMesh reference = mesh;
  std::vector<TetNodes> removed;
  unsigned state = 12345u;
  auto next = [&] { return state = state * 1664525u + 1013904223u; };
  for (int round = 0; round < 200; ++round) {
    if (removed.empty() || next() % 3 != 0) {
      const auto live = mesh.live_tets();
      const TetId victim = live[next() % live.size()];
      removed.push_back(mesh.tet(victim));
      mesh.remove_tet(victim);
    } else {
      mesh.add_tet(removed.back());
      removed.pop_back();
    }
  }
  while (!removed.empty()) {
    mesh.add_tet(removed.back());
    removed.pop_back();
  }
  EXPECT_TRUE(mesh.validate().empty()) << describe(mesh.validate());
  EXPECT_EQ(mesh.num_boundary_faces(), reference.num_boundary_faces());
  for (TetId t : mesh.live_tets())
    for (int f = 0; f < 4; ++f) {
      const TetId n = mesh.neighbor_across_face(t, f);
      if (n == kInvalidTet) {
        EXPECT_TRUE(mesh.is_boundary_face(t, f));
      } else {
        EXPECT_EQ(mesh.tets_of_face(face_key_of(mesh.tet(t), f)).size(), 2u);
        EXPECT_EQ(face_key_of(mesh.tet(t), f).nodes.size(), 3u);
      }
    }
  EXPECT_NEAR(mesh.total_volume(), 1.0, 1e-14);
}

}  // namespace
}  // namespace softcut::fem
