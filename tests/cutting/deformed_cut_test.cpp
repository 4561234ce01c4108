// Cutting in the deformed configuration: decisions at the current node positions, new nodes
// placed in the rest shape by the same edge parameters and barycentric weights.
#include <gtest/gtest.h>

#include "cut_checks.h"

#include <Eigen/Core>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "softcut/cutting/mes_through_cut.h"
#include "softcut/cutting/progressive_cutter.h"
#include "softcut/cutting/tracking_grid.h"
#include "softcut/fem/mesh_generators.h"
#include "softcut/fem/topology_change.h"

namespace softcut::cutting {
namespace {

using testing::expect_valid;
using testing::tilted_blade;

fem::TetMesh box_4() {
  fem::BoxMeshSpec spec;
  spec.cells = {4, 4, 4};
  return fem::make_box_mesh(spec);
}

// Affine shear of the rest box: x' = x + 0.3 y.
Vec3 sheared(const Vec3& p) { return {p.x() + 0.3 * p.y(), p.y(), p.z()}; }
Vec3 unsheared(const Vec3& p) { return {p.x() - 0.3 * p.y(), p.y(), p.z()}; }

std::vector<Vec3> map_nodes(const fem::TetMesh& mesh, Vec3 (*map)(const Vec3&)) {
  std::vector<Vec3> out;
  for (const Vec3& p : mesh.rest_positions()) out.push_back(map(p));
  return out;
}

// A blade in the deformed plane x' = 0.52 + 0.1 y + 0.05 z (it meets no vertex of the sheared
// 4x4x4 grid), spanning z in [-0.5, 1.6] at depth y.
BladePose deformed_blade(double y) {
  auto on_plane = [](double y_at, double z) { return Vec3(0.52 + 0.1 * y_at + 0.05 * z, y_at, z); };
  return BladePose{{on_plane(y, -0.5), on_plane(y, 1.6)}};
}
double deformed_plane_offset(const Vec3& x) { return x.x() - (0.52 + 0.1 * x.y() + 0.05 * x.z()); }

BladePose mapped(const BladePose& pose, Vec3 (*map)(const Vec3&)) {
  BladePose out;
  for (const Vec3& p : pose.points) out.points.push_back(map(p));
  return out;
}

Eigen::VectorXd flatten(const std::vector<Vec3>& points) {
  Eigen::VectorXd v(3 * static_cast<Eigen::Index>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) v.segment<3>(3 * static_cast<Eigen::Index>(i)) = points[i];
  return v;
}
std::vector<Vec3> unflatten(const Eigen::VectorXd& v) {
  std::vector<Vec3> points(static_cast<std::size_t>(v.size() / 3));
  for (std::size_t i = 0; i < points.size(); ++i) points[i] = v.segment<3>(3 * static_cast<Eigen::Index>(i));
  return points;
}

// Under an affine deformation, cutting the deformed shape with a blade equals cutting the rest
// shape with the blade pulled back (affine maps keep the strip's triangles triangles): the same
// tets, and new nodes at the same rest positions.
TEST(DeformedCut, ThroughCutOfAShearedBoxEqualsTheRestCutOfThePulledBackBlade) {
  fem::TetMesh mesh = box_4();
  const double volume = mesh.total_volume();
  const std::vector<Vec3> current = map_nodes(mesh, sheared);
  SpatialGrid grid = SpatialGrid::over_mesh(mesh, current);
  const TopologyChange change =
      cut_through(mesh, grid, sweep(deformed_blade(-0.45), deformed_blade(1.5)), current);
  expect_valid(mesh, volume, "deformed cut");
  EXPECT_EQ(mesh.connected_components().count, 2);
  EXPECT_TRUE(fem::check_topology_change(mesh, to_fem_change(change, mesh)).empty());

  fem::TetMesh reference = box_4();
  SpatialGrid rest_grid = SpatialGrid::over_mesh(reference, reference.rest_positions());
  cut_through(reference, rest_grid,
              sweep(mapped(deformed_blade(-0.45), unsheared), mapped(deformed_blade(1.5), unsheared)));
  ASSERT_EQ(mesh.num_tets(), reference.num_tets());
  ASSERT_EQ(mesh.num_nodes(), reference.num_nodes());
  double largest_rest_offset = 0;
  for (const CutNode& n : change.new_nodes) {
    const Vec3& rest = mesh.rest_position(n.node);
    // Same crossing found in two frames: the parameters differ by rounding of O(1) coordinates.
    EXPECT_LT((rest - reference.rest_position(n.node)).norm(), 1e-12) << "node " << n.node;
    // The new node's deformed place is on the blade's plane (the shear is exact on it).
    EXPECT_NEAR(deformed_plane_offset(sheared(rest)), 0.0, 1e-12) << "node " << n.node;
    largest_rest_offset = std::max(largest_rest_offset, std::abs(deformed_plane_offset(rest)));
  }
  // ... and the cut is not where the same blade would cut the undeformed box (0.3 y off).
  EXPECT_GT(largest_rest_offset, 0.1);
}

// The same with the blade stopping inside: the front points' barycentric weights, found in the
// sheared shape, place them in the rest shape where the rest cut of the pulled-back blade does.
TEST(DeformedCut, PartialCutOfAShearedBoxPlacesFrontPointsByTheirWeights) {
  fem::TetMesh mesh = box_4();
  const double volume = mesh.total_volume();
  const std::vector<Vec3> current = map_nodes(mesh, sheared);
  SpatialGrid grid = SpatialGrid::over_mesh(mesh, current);
  const TopologyChange change =
      cut_through(mesh, grid, sweep(deformed_blade(-0.45), deformed_blade(0.55)), current);
  expect_valid(mesh, volume, "partial deformed cut");
  EXPECT_EQ(mesh.connected_components().count, 1);
  EXPECT_TRUE(fem::check_topology_change(mesh, to_fem_change(change, mesh)).empty());

  fem::TetMesh reference = box_4();
  SpatialGrid rest_grid = SpatialGrid::over_mesh(reference, reference.rest_positions());
  cut_through(reference, rest_grid,
              sweep(mapped(deformed_blade(-0.45), unsheared), mapped(deformed_blade(0.55), unsheared)));
  ASSERT_EQ(mesh.num_tets(), reference.num_tets());
  ASSERT_EQ(mesh.num_nodes(), reference.num_nodes());
  int face_points = 0;
  for (const CutNode& n : change.new_nodes) {
    if (n.kind != PatternNodeKind::face_point) continue;
    ++face_points;
    // Barycentric weights are affine invariant; two frames differ by rounding only.
    EXPECT_LT((mesh.rest_position(n.node) - reference.rest_position(n.node)).norm(), 1e-12)
        << "node " << n.node;
    EXPECT_NEAR(n.weights[0] + n.weights[1] + n.weights[2], 1.0, 1e-12);
  }
  EXPECT_GT(face_points, 0);
}

TEST(DeformedCut, WrongPositionCountsAreRefusedNamingTheCounts) {
  fem::TetMesh mesh = box_4();
  std::vector<Vec3> current = map_nodes(mesh, sheared);
  current.pop_back();
  SpatialGrid grid = SpatialGrid::over_mesh(mesh, mesh.rest_positions());
  const auto tets = mesh.num_tets();
  EXPECT_THROW(cut_through(mesh, grid, sweep(deformed_blade(-0.45), deformed_blade(1.5)), current),
               std::invalid_argument);
  ProgressiveCutter cutter(mesh, ShortcutMode::off);
  EXPECT_THROW(cutter.step(deformed_blade(-0.45), deformed_blade(0.0), current),
               std::invalid_argument);
  current.push_back(Vec3(std::nan(""), 0, 0));
  EXPECT_THROW(cutter.step(deformed_blade(-0.45), deformed_blade(0.0), current),
               std::invalid_argument);
  EXPECT_EQ(mesh.num_tets(), tets);
}

// A bend that grows slowly while the body travels along z and the blade travels with it:
//   x' = x + a_k sin(pi y),  z' = z + 0.12 k,  a_k = 0.15 + 0.003 k at step k.
// The travel (0.12 per step, more than the grid's margin) makes the grid refit; the slow growth
// changes the shape under the blade. (A shape that changes much between steps moves the crack
// front away from where the last pose left it, and the next strip may then not join the crack:
// such a step is refused, see README "Deformed configuration".)
// The positions the cutter gets are the FEM's: original nodes follow the motion, nodes created by
// the cut are carried with the change's weights (fem::carry_node_vector) and then move with
// the motion's increment like their neighbours.
double bend_amplitude(int step, double growth) { return 0.15 + growth * step; }
double travel(int step) { return 0.12 * step; }
Vec3 motion_increment(const Vec3& rest, int step, double growth) {
  return {growth * std::sin(std::numbers::pi * rest.y()), 0, travel(step) - travel(step - 1)};
}
BladePose travelled(const BladePose& pose, int step) {
  BladePose out = pose;
  for (Vec3& p : out.points) p.z() += travel(step);
  return out;
}

// growth 0.003 per step keeps the crack under the blade (0.04 does not: README "Deformed
// configuration", limit).
TEST(DeformedCut, ProgressiveCutOfAGrowingBendFollowsTheBladeInTheDeformedShape) {
  const double growth = 0.003;
  for (const ShortcutMode mode : {ShortcutMode::off, ShortcutMode::on}) {
    const std::string name = std::string(mode == ShortcutMode::on ? "shortcuts" : "no shortcuts") +
                             ", growth " + std::to_string(growth);
    // Interpolation error of a straight edge under the bend (below): a pi^2 h^2 / 8 with
    // h = 0.25 the edges' extent in y and a <= 0.18: 0.014.
    const double bend_tolerance = 0.02;
    fem::TetMesh mesh = box_4();
    const double volume = mesh.total_volume();
    std::vector<Vec3> current;
    for (const Vec3& p : mesh.rest_positions())
      current.push_back(p + Vec3(bend_amplitude(0, growth) * std::sin(std::numbers::pi * p.y()), 0, 0));
    ProgressiveCutter cutter(mesh, mode, current);
    const int steps = 10;
    int edge_points = 0;
    double largest_flat_offset = 0;
    for (int k = 0; k < steps; ++k) {
      const std::string context = name + ", step " + std::to_string(k);
      if (k > 0)
        for (std::size_t n = 0; n < current.size(); ++n)
          current[n] += motion_increment(mesh.rest_position(static_cast<fem::NodeId>(n)), k, growth);
      const double y0 = -0.45 + 1.95 * k / steps, y1 = -0.45 + 1.95 * (k + 1) / steps;
      const CutStepReport report = cutter.step(travelled(deformed_blade(y0), k),
                                               travelled(deformed_blade(y1), k), current);
      expect_valid(mesh, volume, context);
      const fem::TopologyChange fem_change = to_fem_change(report.change, mesh);
      const auto problems = fem::check_topology_change(mesh, fem_change);
      ASSERT_TRUE(problems.empty()) << context << ": " << problems.front();
      Eigen::VectorXd carried = flatten(current);
      fem::carry_node_vector(fem_change, carried);
      current = unflatten(carried);
      for (const CutNode& n : report.change.new_nodes) {
        if (n.kind != PatternNodeKind::edge_point) continue;
        ++edge_points;
        const Vec3 x = current[static_cast<std::size_t>(n.node)] - Vec3(0, 0, travel(k));
        // Carried with the cutter's weights, an edge point lands on the blade's plane in the
        // deformed shape: the crossing was computed there (rounding of O(1) values).
        EXPECT_NEAR(deformed_plane_offset(x), 0.0, 1e-12) << context << " node " << n.node;
        // In the rest shape it lies on the bent blade x + a_k sin(pi y) = plane, up to the
        // interpolation error of a straight edge under the bend, and away from the flat plane.
        const Vec3& rest = mesh.rest_position(n.node);
        const Vec3 bent =
            rest + Vec3(bend_amplitude(k, growth) * std::sin(std::numbers::pi * rest.y()), 0, 0);
        EXPECT_LT(std::abs(deformed_plane_offset(bent)), bend_tolerance) << context << " node " << n.node;
        largest_flat_offset = std::max(largest_flat_offset, std::abs(deformed_plane_offset(rest)));
      }
      if (k > 1 && k < steps - 3) {
        EXPECT_EQ(mesh.connected_components().count, 1) << context;
      }
    }
    EXPECT_GT(edge_points, 50) << name;
    EXPECT_GT(largest_flat_offset, 0.1) << name;
    EXPECT_EQ(cutter.grid().grid().size(), mesh.num_tets()) << name;  // the grid follows the cut
    EXPECT_TRUE(cutter.penetrated().empty()) << name;
    EXPECT_EQ(mesh.connected_components().count, 2) << name;
  }
}

// The blade is inside the box when the body moves away from it (a large rigid motion between
// steps): the tets it was cutting no longer meet it and no new edge was crossed, so they freeze
// into their partial classes, as on withdraw, instead of the step being refused.
// A blade shorter than the box (its tip at z = 0.43) stepped across the sheared box: the path of
// its tip is front kept as weights on faces (cut_trail.h), which an affine deformation keeps, so
// after every step the cut equals the rest cut of the pulled-back blade: the same tet and node
// counts, the same rest positions of the new nodes up to rounding (1e-12, O(1) coordinates).
TEST(DeformedCut, AShortBladeInTheShearedBoxCutsLikeThePulledBackBladeInTheRestBox) {
  const auto short_blade = [](double y) {
    auto on_plane = [](double y_at, double z) { return Vec3(0.52 + 0.1 * y_at + 0.05 * z, y_at, z); };
    return BladePose{{on_plane(y, 0.43), on_plane(y, 1.6)}};
  };
  fem::TetMesh mesh = box_4(), reference = box_4();
  ProgressiveCutter deformed_cutter(mesh, ShortcutMode::off, map_nodes(mesh, sheared));
  ProgressiveCutter rest_cutter(reference, ShortcutMode::off);
  int face_points = 0;
  for (int k = 0; k < 9; ++k) {
    const double y0 = -0.43 + 0.2 * k, y1 = y0 + 0.2;  // off the node layers y = 0.25 i
    const CutStepReport report = deformed_cutter.step(short_blade(y0), short_blade(y1), map_nodes(mesh, sheared));
    rest_cutter.step(mapped(short_blade(y0), unsheared), mapped(short_blade(y1), unsheared));
    ASSERT_TRUE(mesh.validate().empty()) << "step " << k;
    ASSERT_EQ(mesh.num_tets(), reference.num_tets()) << "step " << k;
    ASSERT_EQ(mesh.num_nodes(), reference.num_nodes()) << "step " << k;
    for (std::size_t n = 0; n < mesh.num_nodes(); ++n) {
      const auto node = static_cast<fem::NodeId>(n);
      ASSERT_LT((mesh.rest_position(node) - reference.rest_position(node)).norm(), 1e-12) << "node " << n;
    }
    for (const CutNode& n : report.change.new_nodes) face_points += n.kind == PatternNodeKind::face_point;
  }
  deformed_cutter.withdraw();
  rest_cutter.withdraw();
  EXPECT_TRUE(mesh.validate().empty());
  EXPECT_EQ(mesh.num_tets(), reference.num_tets());
  EXPECT_EQ(mesh.connected_components().count, 1);
  EXPECT_GT(face_points, 0);  // the tip's path and the blade left crack tips
}

TEST(DeformedCut, TetsTheTissueMovesOffTheBladeFreezeIntoPartialCuts) {
  fem::TetMesh mesh = box_4();
  const double volume = mesh.total_volume();
  ProgressiveCutter cutter(mesh, ShortcutMode::on);
  cutter.step(deformed_blade(-0.45), deformed_blade(0.55));
  ASSERT_FALSE(cutter.penetrated().empty());
  const std::size_t tets = mesh.num_tets();
  std::vector<Vec3> moved;
  for (const Vec3& p : mesh.rest_positions()) moved.push_back(p + Vec3(3.0, 0, 0));
  const CutStepReport report = cutter.step(deformed_blade(0.55), deformed_blade(0.6), moved);
  expect_valid(mesh, volume, "moved off");
  EXPECT_TRUE(fem::check_topology_change(mesh, to_fem_change(report.change, mesh)).empty());
  EXPECT_TRUE(cutter.penetrated().empty());
  EXPECT_EQ(mesh.num_tets(), tets);  // frozen with the same sub-tets
  EXPECT_EQ(mesh.connected_components().count, 1);  // a partial cut
  EXPECT_GT(report.counters.transitions, 0);  // the withdraw events
}

// The tracking grid never misses a tet at its current positions, refits only around nodes that
// moved beyond its margin, and refits nothing for small motions.
TEST(TrackingGrid, QueriesCoverEveryTetAtItsCurrentPositionAndRefitOnlyFarNodes) {
  fem::BoxMeshSpec spec;
  spec.cells = {6, 5, 4};
  const fem::TetMesh mesh = fem::make_box_mesh(spec);
  std::vector<Vec3> positions(mesh.rest_positions().begin(), mesh.rest_positions().end());
  TrackingGrid grid(mesh, positions);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  // Small motions (a tenth of the margin): nothing to refit.
  for (Vec3& p : positions) p += 0.1 * grid.margin() * Vec3(unit(rng), unit(rng), unit(rng));
  EXPECT_EQ(grid.follow(mesh, positions), 0u);
  // One corner region moves far: only its tets are refitted.
  for (Vec3& p : positions)
    if (p.x() < 0.1) p += Vec3(0.4, 0.2, -0.1);
  const std::size_t refitted = grid.follow(mesh, positions);
  EXPECT_GT(refitted, 0u);
  EXPECT_LT(refitted, mesh.num_tets());
  // Every node far: the grid is rebuilt (every tet counted).
  for (Vec3& p : positions) p += Vec3(0, 0, 1.0);
  EXPECT_EQ(grid.follow(mesh, positions), mesh.num_tets());
  // Random deformations: every tet is found by a query of its own current box.
  for (int round = 0; round < 5; ++round) {
    for (Vec3& p : positions) p += 0.2 * Vec3(unit(rng), unit(rng), unit(rng));
    grid.follow(mesh, positions);
    mesh.for_each_tet([&](fem::TetId t, const fem::TetNodes& tet) {
      const auto found = grid.query(SpatialGrid::tet_box(tet, positions));
      ASSERT_TRUE(std::binary_search(found.begin(), found.end(), t)) << "round " << round << " tet " << t;
    });
  }
  positions.pop_back();
  EXPECT_THROW(grid.follow(mesh, positions), std::invalid_argument);
}

}  // namespace
}  // namespace softcut::cutting
