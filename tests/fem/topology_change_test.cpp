// TopologyChange: the record a cutting step hands to the FEM. An edge split built by hand
// satisfies the contract, every kind of broken record is reported, node fields are carried
// across, and appended changes give the net effect per tet slot.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "softcut/fem/edge_bisection.h"
#include "softcut/fem/mesh_generators.h"
#include "softcut/fem/topology_change.h"

namespace softcut::fem {
namespace {

TetMesh single_tet() {
  TetMesh mesh;
  mesh.add_node(Vec3(0, 0, 0));
  mesh.add_node(Vec3(1, 0, 0));
  mesh.add_node(Vec3(0, 1, 0));
  mesh.add_node(Vec3(0, 0, 1));
  mesh.add_tet({0, 1, 2, 3});
  return mesh;
}

// Splits edge (0, 1) of the single tet at parameter t, as a cutter would, and records it.
TopologyChange split_edge(TetMesh& mesh, double t) {
  TopologyChange change;
  change.first_new_node = static_cast<NodeId>(mesh.num_nodes());
  const NodePlacement split = NodePlacement::on_edge(change.first_new_node, 0, 1, t);
  EXPECT_EQ(mesh.add_node(split.interpolate(mesh.rest_positions())), split.node);
  change.new_nodes.push_back(split);
  mesh.remove_tet(0);
  change.removed_tets.push_back(0);
  change.added_tets.push_back(mesh.add_tet({0, split.node, 2, 3}));
  change.added_tets.push_back(mesh.add_tet({split.node, 1, 2, 3}));
  return change;
}

TEST(TopologyChange, AHandMadeEdgeSplitMeetsTheContract) {
  TetMesh mesh = single_tet();
  const double volume = mesh.total_volume();
  const TopologyChange change = split_edge(mesh, 0.3);
  EXPECT_TRUE(check_topology_change(mesh, change).empty());
  EXPECT_TRUE(mesh.validate().empty());
  // Splitting conserves volume exactly up to rounding (1 ulp-level on a unit tet).
  EXPECT_NEAR(mesh.total_volume(), volume, 1e-15);
  EXPECT_EQ(mesh.rest_position(4), Vec3(0.3, 0, 0));
  // The slot freed by the removal was reused: it is in both lists (a replacement).
  EXPECT_NE(std::find(change.added_tets.begin(), change.added_tets.end(), 0), change.added_tets.end());
}

TEST(TopologyChange, CarriesPositionsAndVelocitiesFromTheParents) {
  TetMesh mesh = single_tet();
  TopologyChange change = split_edge(mesh, 0.25);
  // Snapping: node 2 moves halfway towards node 3.
  change.moved_nodes.push_back(NodePlacement{2, 2, {2, 3, kInvalidNode, kInvalidNode}, {0.5, 0.5, 0, 0}});
  Eigen::VectorXd x(12);
  x << 0, 0, 0, 2, 0, 0, 0, 2, 0, 0, 0, 2;  // a stretched current shape
  carry_node_vector(change, x);
  ASSERT_EQ(x.size(), 15);
  EXPECT_EQ(Vec3(x.segment<3>(12)), Vec3(0.5, 0, 0));  // 0.75 x0 + 0.25 x1
  EXPECT_EQ(Vec3(x.segment<3>(6)), Vec3(0, 1, 1));     // 0.5 x2 + 0.5 x3
  Eigen::VectorXd wrong_size(9);
  EXPECT_THROW(carry_node_vector(change, wrong_size), std::invalid_argument);
}

TEST(TopologyChange, EveryBrokenContractIsReported) {
  const auto problems_of = [](auto&& edit) {
    TetMesh mesh = single_tet();
    TopologyChange change = split_edge(mesh, 0.5);
    edit(mesh, change);
    return check_topology_change(mesh, change);
  };
  const auto reports = [&](auto&& edit, const std::string& part) {
    const auto problems = problems_of(edit);
    const bool found = std::any_of(problems.begin(), problems.end(),
                                   [&](const std::string& p) { return p.find(part) != std::string::npos; });
    EXPECT_TRUE(found) << "expected a problem containing \"" << part << "\"; got " << problems.size();
  };
  reports([](TetMesh&, TopologyChange& c) { c.first_new_node = 3; }, "but the mesh has 5 nodes");
  reports([](TetMesh&, TopologyChange& c) { c.new_nodes[0].node = 7; }, "has id 7, expected 4");
  reports([](TetMesh&, TopologyChange& c) { c.new_nodes[0].parents[1] = 4; }, "parent 4 is not a node with id < 4");
  reports([](TetMesh&, TopologyChange& c) { c.new_nodes[0].weights[0] = 0.4; }, "weights sum to 0.9");
  reports([](TetMesh&, TopologyChange& c) { c.new_nodes[0].weights[0] = std::nan(""); }, "not finite");
  reports([](TetMesh&, TopologyChange& c) { c.new_nodes[0].num_parents = 0; }, "0 parents");
  reports([](TetMesh&, TopologyChange& c) { c.added_tets.push_back(c.added_tets[1]); }, "listed twice");
  reports([](TetMesh& m, TopologyChange& c) { m.remove_tet(c.added_tets[1]); }, "is not live");
  reports([](TetMesh&, TopologyChange& c) { c.added_tets.erase(c.added_tets.begin()); },
          "removed tet 0 is still live and was not re-added");
  reports([](TetMesh&, TopologyChange& c) { c.removed_tets.push_back(99); }, "removed tet 99 is not a slot");
  reports([](TetMesh&, TopologyChange& c) { c.moved_nodes.push_back(NodePlacement::copy_of(42, 0)); },
          "moved node 42 is not a node");
}

TEST(TopologyChange, AppendGivesTheNetEffectPerSlot) {
  TopologyChange first;
  first.first_new_node = 10;
  first.new_nodes = {NodePlacement::copy_of(10, 1)};
  first.removed_tets = {3};      // slot 3 held an old tet
  first.added_tets = {3, 7};     // slot 3 reused, slot 7 new
  TopologyChange later;
  later.first_new_node = 11;
  later.new_nodes = {NodePlacement::on_edge(11, 10, 2, 0.5)};
  later.removed_tets = {7, 3, 5};  // 7: added then removed (temporary); 3: replaced again; 5: old
  later.added_tets = {3, 8};
  first.append(later);
  EXPECT_EQ(first.new_nodes.size(), 2u);
  EXPECT_EQ(first.removed_tets, (std::vector<TetId>{3, 5}));  // 7 never existed for the FEM
  EXPECT_EQ(first.added_tets, (std::vector<TetId>{3, 8}));
  TopologyChange gap;
  gap.first_new_node = 20;
  EXPECT_THROW(first.append(gap), std::invalid_argument);
  EXPECT_FALSE(first.empty());
  EXPECT_TRUE(TopologyChange{}.empty());
}

TEST(EdgeBisection, SplitsEveryTetAroundTheEdgeConformingly) {
  TetMesh mesh = make_box_mesh(BoxMeshSpec{.min_corner = Vec3(0, 0, 0), .max_corner = Vec3(1, 1, 1), .cells = {2, 2, 2}});
  const double volume = mesh.total_volume();
  const std::size_t tets = mesh.num_tets();
  // The edge from the centre node (1,1,1) = 13 to the corner (2,2,2) = 26: the cube diagonal
  // every Freudenthal tet of that cube shares.
  const EdgeKey edge = make_edge_key(13, 26);
  const std::size_t around = mesh.tets_of_edge(edge).size();
  ASSERT_EQ(around, 6u);
  const TopologyChange change = bisect_edge(mesh, edge, 0.25);
  EXPECT_TRUE(check_topology_change(mesh, change).empty());
  EXPECT_TRUE(mesh.validate().empty());
  EXPECT_EQ(mesh.num_tets(), tets + around);
  EXPECT_EQ(change.added_tets.size(), 2 * around);
  // Box [0, 1]^3 in 2^3 cells: node 13 is (0.5, 0.5, 0.5), node 26 is (1, 1, 1); at t = 0.25 the new node is at 0.625.
  EXPECT_EQ(mesh.rest_position(change.first_new_node), Vec3(0.625, 0.625, 0.625));
  // The children of a parent split it at t and 1 - t: volumes add up to rounding (1e-14 relative).
  EXPECT_NEAR(mesh.total_volume(), volume, 1e-14 * volume);
  EXPECT_THROW(bisect_edge(mesh, edge, 0.5), std::invalid_argument) << "the edge no longer exists";
  EXPECT_THROW(bisect_edge(mesh, make_edge_key(0, 1), 1.0), std::invalid_argument);
  EXPECT_THROW(bisect_edge(mesh, make_edge_key(0, 1), 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace softcut::fem
