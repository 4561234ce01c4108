// Symmetric subdivision (FaceRule::chord_midpoint) in the progressive cutter and in the hybrid's
// hull: the paper's SS patterns, whose face midpoints and centres are nodes placed at the mean of
// other nodes and carried along when those move.

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "cut_checks.h"
#include "softcut/cutting/cutter_variant.h"
#include "softcut/cutting/derived_nodes.h"
#include "softcut/cutting/non_progressive_cutter.h"
#include "softcut/cutting/progressive_cutter.h"
#include "softcut/fem/topology_change.h"

namespace softcut::cutting {
namespace {

using testing::box_mesh;
using testing::expect_valid;
using testing::tilted_blade;

Vec3 sheared(const Vec3& p) { return {p.x() + 0.3 * p.y(), p.y(), p.z() + 0.1 * p.x()}; }

Eigen::VectorXd flatten(std::span<const Vec3> points) {
  Eigen::VectorXd v(3 * static_cast<Eigen::Index>(points.size()));
  for (std::size_t n = 0; n < points.size(); ++n) v.segment<3>(3 * static_cast<Eigen::Index>(n)) = points[n];
  return v;
}

Vec3 at(const Eigen::VectorXd& v, fem::NodeId node) { return v.segment<3>(3 * static_cast<Eigen::Index>(node)); }

struct SweepResult {
  std::size_t tets = 0;
  int midpoints = 0;
  int centres = 0;
  int centre_moves = 0;  // centres listed as moved nodes (following the front)
  int shortcuts = 0;
  long unused_nodes = 0;  // nodes no tet uses after the cut (temporary nodes left behind)
  int snapped = 0;
};

// The 4^3 box cut by the tilted blade in `steps` steps and withdrawn, in the sheared shape
// current = S rest. After every step: the mesh valid with its volume; the change consistent;
// and the FEM's reading of the change (fem::carry_node_vector over the rest positions and over
// the current ones) places every node, new or moved, where the cutter put it: the rest positions
// equal the mesh's and the current ones S of them. Tolerance 1e-12: O(1) coordinates through a
// few means and interpolations.
SweepResult cut_sheared_box(CutterVariant variant, FaceRule faces, int steps, int cells = 4, double snap = 0.0) {
  SweepResult result;
  fem::TetMesh mesh = box_mesh(cells);
  const double volume = mesh.total_volume();
  std::vector<Vec3> current;
  for (const Vec3& p : mesh.rest_positions()) current.push_back(sheared(p));
  Cutter cutter(variant, mesh, current, snap, faces);
  for (int k = 0; k <= steps; ++k) {
    const std::string context =
        std::string(to_string(variant)) + " " + to_string(faces) + " step " + std::to_string(k);
    Eigen::VectorXd rest = flatten(mesh.rest_positions());
    Eigen::VectorXd moving = flatten(current);
    const auto sheared_blade = [](double y) {
      BladePose pose = tilted_blade(y);
      for (Vec3& p : pose.points) p = sheared(p);
      return pose;
    };
    const double y0 = -0.45 + 1.95 * k / steps, y1 = -0.45 + 1.95 * (k + 1) / steps;
    const CutStepReport report = k < steps ? cutter.step(sheared_blade(y0), sheared_blade(y1), current)
                                           : cutter.withdraw();
    expect_valid(mesh, volume, context);
    const fem::TopologyChange change = to_fem_change(report.change, mesh);
    const auto problems = fem::check_topology_change(mesh, change);
    EXPECT_TRUE(problems.empty()) << context << ": " << (problems.empty() ? "" : problems.front());
    fem::carry_node_vector(change, rest);
    fem::carry_node_vector(change, moving);
    current.clear();
    for (std::size_t n = 0; n < mesh.num_nodes(); ++n) {
      const auto node = static_cast<fem::NodeId>(n);
      EXPECT_LT((at(rest, node) - mesh.rest_position(node)).norm(), 1e-12) << context << " node " << n;
      EXPECT_LT((at(moving, node) - sheared(mesh.rest_position(node))).norm(), 1e-12) << context << " node " << n;
      current.push_back(at(moving, node));
    }
    for (const CutNode& n : report.change.new_nodes) {
      result.midpoints += n.kind == PatternNodeKind::face_midpoint;
      result.centres += n.kind == PatternNodeKind::centre;
    }
    for (const CutNode& n : report.change.moved_nodes) result.centre_moves += n.kind == PatternNodeKind::centre;
  }
  EXPECT_EQ(mesh.connected_components().count, 2) << to_string(faces);
  result.tets = mesh.num_tets();
  result.shortcuts = cutter.totals().shortcuts;
  result.snapped = cutter.totals().snapped_vertices;
  std::vector<bool> used(mesh.num_nodes(), false);
  mesh.for_each_tet([&](fem::TetId, const fem::TetNodes& nodes) {
    for (fem::NodeId n : nodes) used[static_cast<std::size_t>(n)] = true;
  });
  result.unused_nodes = std::count(used.begin(), used.end(), false);
  return result;
}

// The paper's SS grows the mesh more than the minimal patterns, and its shortcuts (MES with
// bisected chords) less than SS itself; both cut the box in two, keep it valid and keep the FEM's
// reading of every change equal to the cutter's own placement, centres following the front.
TEST(SymmetricSubdivision, ProgressiveCutsGrowMoreTetsAndTheFemPlacesEveryNodeAsTheCutterDid) {
  const SweepResult minimal = cut_sheared_box(CutterVariant::progressive_ss, FaceRule::quad_diagonal, 40);
  const SweepResult symmetric = cut_sheared_box(CutterVariant::progressive_ss, FaceRule::chord_midpoint, 40);
  RecordProperty("minimal_tets", static_cast<int>(minimal.tets));
  RecordProperty("symmetric_tets", static_cast<int>(symmetric.tets));
  EXPECT_EQ(minimal.midpoints + minimal.centres, 0);
  EXPECT_GT(symmetric.midpoints, 0);
  EXPECT_GT(symmetric.centres, 0);
  EXPECT_GT(symmetric.centre_moves, 0);  // tiny steps: centres follow the blade between events
  EXPECT_GT(symmetric.tets, 2 * minimal.tets);
  // A tet subdivided again moves its centre instead of leaving it unused: the temporary nodes left
  // behind are the front nodes', as with the minimal patterns.
  EXPECT_LE(symmetric.unused_nodes, minimal.unused_nodes);
  RecordProperty("unused_nodes", static_cast<int>(symmetric.unused_nodes));

  // Long steps: tets crossed within one step take the shortcut.
  const SweepResult fast = cut_sheared_box(CutterVariant::progressive_ss, FaceRule::chord_midpoint, 3);
  const SweepResult fast_shortcut =
      cut_sheared_box(CutterVariant::progressive_ss_shortcut, FaceRule::chord_midpoint, 3);
  const SweepResult fast_minimal = cut_sheared_box(CutterVariant::progressive_ss_shortcut, FaceRule::quad_diagonal, 3);
  EXPECT_GT(fast_shortcut.shortcuts, 0);
  EXPECT_LT(fast_shortcut.tets, fast.tets);
  EXPECT_GT(fast_shortcut.tets, fast_minimal.tets);
}

// The hybrid: SS in the hull (tets with a vertex on the original surface), MES in the core. Its
// hull grows like symmetric SS with shortcuts and its core like mes, so it ends between the two;
// its centres follow the front, and the FEM places every node as the cutter did (also the
// midpoints and centres over joined edge points, shared by both sides until the points open).
// The 6^3 box: 1296 tets, 384 of them in the core (no vertex on the surface).
TEST(SymmetricSubdivision, TheHybridsHullGrowsLikeSymmetricSsAndItsCoreLikeMes) {
  const SweepResult hybrid = cut_sheared_box(CutterVariant::hybrid, FaceRule::chord_midpoint, 40, 6);
  const SweepResult hybrid_minimal = cut_sheared_box(CutterVariant::hybrid, FaceRule::quad_diagonal, 40, 6);
  const SweepResult shortcut_ss =
      cut_sheared_box(CutterVariant::progressive_ss_shortcut, FaceRule::chord_midpoint, 40, 6);
  const SweepResult mes = cut_sheared_box(CutterVariant::mes, FaceRule::quad_diagonal, 40, 6);
  RecordProperty("hybrid_tets", static_cast<int>(hybrid.tets));
  RecordProperty("hybrid_minimal_tets", static_cast<int>(hybrid_minimal.tets));
  RecordProperty("shortcut_ss_tets", static_cast<int>(shortcut_ss.tets));
  RecordProperty("mes_tets", static_cast<int>(mes.tets));
  EXPECT_EQ(hybrid_minimal.tets, mes.tets);  // minimal SS takes the MES topology
  EXPECT_GT(hybrid.midpoints, 0);
  EXPECT_GT(hybrid.centres, 0);
  EXPECT_GT(hybrid.centre_moves, 0);
  EXPECT_GT(hybrid.tets, mes.tets);
  EXPECT_LT(hybrid.tets, shortcut_ss.tets);
  RecordProperty("hybrid_unused_nodes", static_cast<int>(hybrid.unused_nodes));
  RecordProperty("hybrid_minimal_unused_nodes", static_cast<int>(hybrid_minimal.unused_nodes));

  // Snapping in the core: a hull tet around a snapped vertex takes the snapped pattern with its
  // bisected faces' chords bisected, so the same checks hold (valid after every step, every node
  // where the FEM puts it) and the snaps save tets.
  const SweepResult snapping = cut_sheared_box(CutterVariant::hybrid, FaceRule::chord_midpoint, 40, 6, 0.3);
  RecordProperty("hybrid_snap30_tets", static_cast<int>(snapping.tets));
  RecordProperty("hybrid_snap30_snapped", snapping.snapped);
  EXPECT_GT(snapping.snapped, 0);
  EXPECT_LT(snapping.tets, hybrid.tets);
}

// A derived node is named by where it lies and by its parents' node ids, not by its side: two
// sides over the same parents (edge points the hybrid keeps joined) share one node, and a side
// whose parent was duplicated (the point opened) gets its own, at the same place.
TEST(DerivedNodes, SidesOverTheSameParentsShareANodeThatPartsWhenAParentIsDuplicated) {
  fem::TetMesh mesh = box_mesh(1);
  TrackingGrid grid(mesh, mesh.rest_positions());
  DerivedNodes derived;
  TopologyChange change;
  const fem::TetNodes tet = mesh.tet(0);
  const fem::FaceKey face = fem::make_face_key(tet[0], tet[1], tet[2]);
  MeshPatternNode near_side{PatternNodeKind::face_midpoint, tet[0], {}, face, {}};
  MeshPatternNode far_side = near_side;
  far_side.vertex = tet[1];
  const std::vector<fem::NodeId> joined{tet[1], tet[2]};
  const fem::NodeId shared = derived.make(near_side, joined, mesh, grid, change);
  EXPECT_EQ(derived.make(far_side, std::vector<fem::NodeId>{tet[2], tet[1]}, mesh, grid, change), shared);
  EXPECT_EQ(change.new_nodes.size(), 1u);
  // The copy of tet[1] made where the point opens (same place): the far side parts.
  const fem::NodeId copy = mesh.add_node(mesh.rest_position(tet[1]));
  grid.add_node(mesh.rest_position(tet[1]));
  const fem::NodeId parted = derived.make(far_side, std::vector<fem::NodeId>{copy, tet[2]}, mesh, grid, change);
  EXPECT_NE(parted, shared);
  EXPECT_EQ(mesh.rest_position(parted), mesh.rest_position(shared));
  EXPECT_EQ(derived.find(near_side, joined), shared);
  EXPECT_EQ(derived.find(far_side, std::vector<fem::NodeId>{tet[2], copy}), parted);
  // The same parents on another face are another node.
  MeshPatternNode other_face = near_side;
  other_face.face = fem::make_face_key(tet[1], tet[2], tet[3]);
  EXPECT_EQ(derived.find(other_face, joined), fem::kInvalidNode);
  // Centres alike, per tet: both sides over the same three parents are one node.
  fem::TetNodes sorted = tet;
  std::sort(sorted.begin(), sorted.end());
  MeshPatternNode centre_a{PatternNodeKind::centre, tet[0], {}, {}, sorted};
  MeshPatternNode centre_b = centre_a;
  centre_b.vertex = tet[3];
  const std::vector<fem::NodeId> three{tet[1], tet[2], tet[3]};
  const fem::NodeId centre = derived.make(centre_a, three, mesh, grid, change);
  EXPECT_EQ(derived.make(centre_b, std::vector<fem::NodeId>{tet[3], tet[1], tet[2]}, mesh, grid, change), centre);
  EXPECT_NE(centre, shared);
  EXPECT_THROW(derived.make(centre_a, std::vector<fem::NodeId>{tet[1]}, mesh, grid, change), std::invalid_argument);
}

// The variants choose the rule: the progressive ones and the hybrid default to the paper's
// patterns, with or without snapping; the rule is refused where no tet is cut progressively.
TEST(SymmetricSubdivision, TheProgressiveVariantsDefaultToItAndTheOthersRefuseIt) {
  EXPECT_EQ(Cutter::default_face_rule(CutterVariant::progressive_ss), FaceRule::chord_midpoint);
  EXPECT_EQ(Cutter::default_face_rule(CutterVariant::progressive_ss_shortcut), FaceRule::chord_midpoint);
  EXPECT_EQ(Cutter::default_face_rule(CutterVariant::hybrid), FaceRule::chord_midpoint);
  EXPECT_EQ(Cutter::default_face_rule(CutterVariant::mes), FaceRule::quad_diagonal);
  EXPECT_EQ(Cutter::default_face_rule(CutterVariant::element_deletion), FaceRule::quad_diagonal);
  fem::TetMesh mesh = box_mesh(2);
  for (const CutterVariant variant : all_cutter_variants()) {
    const bool built = Cutter::default_face_rule(variant) == FaceRule::chord_midpoint;
    if (built) {
      EXPECT_NO_THROW(Cutter(variant, mesh, {}, 0.0, FaceRule::chord_midpoint));
    } else {
      EXPECT_THROW(Cutter(variant, mesh, {}, 0.0, FaceRule::chord_midpoint), std::invalid_argument)
          << to_string(variant);
    }
    EXPECT_NO_THROW(Cutter(variant, mesh, {}, 0.0, FaceRule::quad_diagonal)) << to_string(variant);
  }
  // With snapping too (the progressive variants then cut on the non-progressive machinery); mes
  // has no progressive tet to subdivide symmetrically.
  EXPECT_NO_THROW(Cutter(CutterVariant::progressive_ss, mesh, {}, 0.05, FaceRule::chord_midpoint));
  EXPECT_NO_THROW(Cutter(CutterVariant::hybrid, mesh, {}, 0.05, FaceRule::chord_midpoint));
  EXPECT_THROW(Cutter(CutterVariant::mes, mesh, {}, 0.05, FaceRule::chord_midpoint), std::invalid_argument);
  EXPECT_THROW(
      NonProgressiveCutter(mesh, {}, 0.0, HullCutting::non_progressive, ShortcutMode::on, FaceRule::chord_midpoint),
      std::invalid_argument);
}

// The progressive variants with snapping run on the non-progressive machinery with every tet
// progressive; with the symmetric patterns there they bisect every face, as ProgressiveCutter
// does. With 30 % snapping the sheared box stays valid after every step with every node where the
// FEM puts it (the snapped tets bisect the chords opposite their snapped vertex), and ends with
// fewer tets than without snapping and more than the minimal patterns with it.
TEST(SymmetricSubdivision, ProgressiveVariantsWithSnappingTakeItToo) {
  const SweepResult plain = cut_sheared_box(CutterVariant::progressive_ss_shortcut, FaceRule::chord_midpoint, 40, 6);
  const SweepResult snapping =
      cut_sheared_box(CutterVariant::progressive_ss_shortcut, FaceRule::chord_midpoint, 40, 6, 0.3);
  const SweepResult minimal_snapping =
      cut_sheared_box(CutterVariant::progressive_ss_shortcut, FaceRule::quad_diagonal, 40, 6, 0.3);
  RecordProperty("plain_tets", static_cast<int>(plain.tets));
  RecordProperty("snap30_tets", static_cast<int>(snapping.tets));
  RecordProperty("snap30_snapped", snapping.snapped);
  RecordProperty("minimal_snap30_tets", static_cast<int>(minimal_snapping.tets));
  EXPECT_GT(snapping.snapped, 0);
  EXPECT_GT(snapping.midpoints, 0);
  EXPECT_LT(snapping.tets, plain.tets);
  EXPECT_GT(snapping.tets, minimal_snapping.tets);
}

}  // namespace
}  // namespace softcut::cutting
