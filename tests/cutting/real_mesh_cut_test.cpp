// Cuts of the real meshes of ../shared/data (SOFTCUT_EXTERNAL_DATA): a planar blade through the
// middle of each, in one step (cut_through) and in several (ProgressiveCutter).
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <numeric>
#include <string>

#include "softcut/cutting/cutter_variant.h"
#include "softcut/cutting/element_deletion.h"
#include "softcut/cutting/exact_predicates.h"
#include "softcut/cutting/mes_through_cut.h"
#include "softcut/cutting/non_progressive_cutter.h"
#include "softcut/cutting/progressive_cutter.h"
#include "softcut/fem/topology_change.h"
#include "softcut/scenes/mesh_reader.h"
#include "real_mesh_sweeps.h"
#include "test_data.h"

namespace softcut::cutting {
namespace {

struct PlanarBlade {
  fem::Vec3 centre, along, across;
  double reach = 0;
  BladePose at(double s) const {
    return BladePose{{centre + s * across - reach * along, centre + s * across + reach * along}};
  }
};

PlanarBlade blade_through_middle(const fem::TetMesh& mesh) {
  Eigen::AlignedBox3d bounds;
  bounds.setEmpty();
  for (const fem::Vec3& x : mesh.rest_positions()) bounds.extend(x);
  const fem::Vec3 normal = fem::Vec3(0.31, 0.83, 0.46).normalized();
  const fem::Vec3 along = normal.unitOrthogonal();
  return {bounds.center(), along, normal.cross(along), bounds.sizes().norm()};
}

// The pieces a complete planar cut must leave, counted independently of the cutter: every
// sub-tet of the MES patterns holds an original vertex, so the pieces are the components of the
// original vertices joined by edges the plane does not cross (sides decided exactly, against the
// strip's first triangle).
int expected_pieces(const fem::TetMesh& mesh, const SweptSurface& strip) {
  const auto& t = strip.triangles.front();
  std::vector<int> side(mesh.num_nodes());
  for (std::size_t n = 0; n < mesh.num_nodes(); ++n)
    side[n] = orient3d(t[0], t[1], t[2], mesh.rest_position(static_cast<fem::NodeId>(n)));
  std::vector<int> parent(mesh.num_nodes());
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int x) {
    while (parent[static_cast<std::size_t>(x)] != x)
      x = parent[static_cast<std::size_t>(x)] =
          parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
    return x;
  };
  mesh.for_each_tet([&](fem::TetId, const fem::TetNodes& tet) {
    for (int e = 0; e < 6; ++e) {
      const fem::EdgeKey edge = fem::edge_key_of(tet, e);
      if (side[static_cast<std::size_t>(edge.nodes[0])] ==
          side[static_cast<std::size_t>(edge.nodes[1])])
        parent[static_cast<std::size_t>(root(edge.nodes[0]))] = root(edge.nodes[1]);
    }
  });
  int pieces = 0;
  for (std::size_t n = 0; n < mesh.num_nodes(); ++n)
    if (root(static_cast<int>(n)) == static_cast<int>(n) &&
        !mesh.tets_of_node(static_cast<fem::NodeId>(n)).empty())
      ++pieces;
  return pieces;
}

void expect_valid(const fem::TetMesh& mesh, double volume, const std::string& context) {
  const auto violations = mesh.validate();
  ASSERT_TRUE(violations.empty()) << context << ": " << violations.size()
                                  << " violations, first: " << violations.front().message;
  // The tolerance; rounding of ~1e4 sub-tet volumes stays near 1e-14 relative.
  ASSERT_NEAR(mesh.total_volume(), volume, 1e-12 * volume) << context;
}

class RealMeshCut : public ::testing::TestWithParam<std::string> {};

TEST_P(RealMeshCut, OneStepThroughCutLeavesTheExpectedPieces) {
  SOFTCUT_EXTERNAL_FILE_OR_RETURN(path, GetParam());
  fem::TetMesh mesh = scenes::read_mesh(path).mesh;
  ASSERT_TRUE(mesh.validate().empty());
  const double volume = mesh.total_volume();
  const PlanarBlade blade = blade_through_middle(mesh);
  const SweptSurface strip = sweep(blade.at(-blade.reach), blade.at(blade.reach));
  const int pieces = expected_pieces(mesh, strip);
  SpatialGrid grid = SpatialGrid::over_mesh(mesh, mesh.rest_positions());
  const TopologyChange result = cut_through(mesh, grid, strip);
  EXPECT_FALSE(result.removed_tets.empty());
  expect_valid(mesh, volume, GetParam());
  RecordProperty("pieces", pieces);
  RecordProperty("tets_after", static_cast<int>(mesh.num_tets()));
  EXPECT_GE(pieces, 2);
  EXPECT_EQ(mesh.connected_components().count, pieces) << GetParam();
}

TEST_P(RealMeshCut, ProgressiveCutMatchesTheOneStepCut) {
  SOFTCUT_EXTERNAL_FILE_OR_RETURN(path, GetParam());
  fem::TetMesh mesh = scenes::read_mesh(path).mesh;
  const double volume = mesh.total_volume();
  const PlanarBlade blade = blade_through_middle(mesh);
  const int pieces = expected_pieces(mesh, sweep(blade.at(-blade.reach), blade.at(blade.reach)));
  ProgressiveCutter cutter(mesh, ShortcutMode::on);
  // Steps shorter than the tets, so that some tets stay under temporary subdivision for a while.
  const int steps = 25;
  for (int k = 0; k < steps; ++k) {
    cutter.step(blade.at(-blade.reach + 2 * blade.reach * k / steps),
                blade.at(-blade.reach + 2 * blade.reach * (k + 1) / steps));
    expect_valid(mesh, volume, GetParam() + " step " + std::to_string(k));
  }
  EXPECT_TRUE(cutter.penetrated().empty());
  EXPECT_EQ(mesh.connected_components().count, pieces) << GetParam();
  EXPECT_GT(cutter.totals().temporary_deletions + cutter.totals().temporary_updates, 0);
}

// The other variants on the same cut: the hybrid (frozen core fronts) and a cut of the sheared
// shape with the sheared blade make the progressive cut's tets and pieces; element deletion
// leaves a mesh valid up to the non-manifold kinds it accepts (element_deletion.h).
TEST_P(RealMeshCut, HybridDeformedAndElementDeletionVariants) {
  SOFTCUT_EXTERNAL_FILE_OR_RETURN(path, GetParam());
  const fem::TetMesh original = scenes::read_mesh(path).mesh;
  const double volume = original.total_volume();
  const PlanarBlade blade = blade_through_middle(original);
  const int pieces = expected_pieces(original, sweep(blade.at(-blade.reach), blade.at(blade.reach)));
  const int steps = 25;
  auto s_at = [&](int k) { return -blade.reach + 2 * blade.reach * k / steps; };
  // x' = x + 0.3 y: affine, so the sheared blade cuts the sheared shape where the blade cuts
  // the rest shape.
  auto shear = [](const fem::Vec3& p) { return fem::Vec3(p.x() + 0.3 * p.y(), p.y(), p.z()); };
  auto sheared_pose = [&](const BladePose& pose) {
    BladePose out = pose;
    for (fem::Vec3& p : out.points) p = shear(p);
    return out;
  };

  fem::TetMesh reference = original;
  ProgressiveCutter follow(reference, ShortcutMode::on);
  for (int k = 0; k < steps; ++k) follow.step(blade.at(s_at(k)), blade.at(s_at(k + 1)));

  fem::TetMesh hybrid = original;
  ProgressiveCutter frozen(hybrid, ShortcutMode::on, {}, CoreFronts::frozen);
  for (int k = 0; k < steps; ++k) {
    const auto report = frozen.step(blade.at(s_at(k)), blade.at(s_at(k + 1)));
    expect_valid(hybrid, volume, GetParam() + " hybrid step " + std::to_string(k));
    ASSERT_TRUE(fem::check_topology_change(hybrid, to_fem_change(report.change, hybrid)).empty());
  }
  EXPECT_EQ(hybrid.num_tets(), reference.num_tets()) << GetParam();
  EXPECT_EQ(hybrid.connected_components().count, pieces) << GetParam();

  // Non-progressive (mes): every tet cut once after the blade left it, valid after every step;
  // the end state is the progressive one's (the same MES sub-tets).
  fem::TetMesh non_progressive = original;
  NonProgressiveCutter mes(non_progressive);
  for (int k = 0; k < steps; ++k) {
    const auto report = mes.step(blade.at(s_at(k)), blade.at(s_at(k + 1)));
    expect_valid(non_progressive, volume, GetParam() + " mes step " + std::to_string(k));
    ASSERT_TRUE(fem::check_topology_change(non_progressive,
                                           to_fem_change(report.change, non_progressive))
                    .empty());
  }
  EXPECT_EQ(mes.waiting_count(), 0u) << GetParam();
  EXPECT_EQ(mes.joined_edge_count(), 0u) << GetParam();
  EXPECT_EQ(non_progressive.num_tets(), reference.num_tets()) << GetParam();
  EXPECT_EQ(non_progressive.connected_components().count, pieces) << GetParam();

  // The paper's hybrid (hull progressive, core non-progressive): valid after every step, with
  // the progressive cut's tets and pieces at the end.
  fem::TetMesh paper_hybrid = original;
  NonProgressiveCutter true_hybrid(paper_hybrid, {}, 0.0, HullCutting::progressive);
  for (int k = 0; k < steps; ++k) {
    const auto report = true_hybrid.step(blade.at(s_at(k)), blade.at(s_at(k + 1)));
    expect_valid(paper_hybrid, volume, GetParam() + " paper hybrid step " + std::to_string(k));
    ASSERT_TRUE(fem::check_topology_change(paper_hybrid, to_fem_change(report.change, paper_hybrid)).empty());
  }
  EXPECT_EQ(paper_hybrid.num_tets(), reference.num_tets()) << GetParam();
  EXPECT_EQ(paper_hybrid.connected_components().count, pieces) << GetParam();

  // mes with 15 % snapping (the paper's larger threshold): valid after every step, the same pieces.
  fem::TetMesh snapped_mesh = original;
  NonProgressiveCutter snapping(snapped_mesh, {}, 0.15);
  for (int k = 0; k < steps; ++k) {
    const auto report = snapping.step(blade.at(s_at(k)), blade.at(s_at(k + 1)));
    const auto violations = snapped_mesh.validate();
    ASSERT_TRUE(violations.empty()) << GetParam() << " snapping step " << k << ": " << violations.front().message;
    ASSERT_TRUE(fem::check_topology_change(snapped_mesh, to_fem_change(report.change, snapped_mesh)).empty());
  }
  snapped_mesh.for_each_tet([&](fem::TetId t, const fem::TetNodes&) {
    ASSERT_GT(snapped_mesh.signed_volume(t), 0.0) << GetParam() << " tet " << t;
  });
  EXPECT_GT(snapping.totals().snapped_vertices, 0) << GetParam();
  EXPECT_LT(snapped_mesh.num_tets(), reference.num_tets()) << GetParam();
  EXPECT_EQ(snapped_mesh.connected_components().count, pieces) << GetParam();
  RecordProperty("snapped_vertices", snapping.totals().snapped_vertices);

  fem::TetMesh deformed = original;
  Eigen::VectorXd current(3 * static_cast<Eigen::Index>(deformed.num_nodes()));
  for (std::size_t n = 0; n < deformed.num_nodes(); ++n)
    current.segment<3>(3 * static_cast<Eigen::Index>(n)) =
        shear(deformed.rest_position(static_cast<fem::NodeId>(n)));
  auto positions = [&] {
    std::vector<fem::Vec3> out(static_cast<std::size_t>(current.size() / 3));
    for (std::size_t n = 0; n < out.size(); ++n)
      out[n] = current.segment<3>(3 * static_cast<Eigen::Index>(n));
    return out;
  };
  ProgressiveCutter sheared(deformed, ShortcutMode::on, positions());
  for (int k = 0; k < steps; ++k) {
    const auto report = sheared.step(sheared_pose(blade.at(s_at(k))),
                                     sheared_pose(blade.at(s_at(k + 1))), positions());
    expect_valid(deformed, volume, GetParam() + " sheared step " + std::to_string(k));
    const fem::TopologyChange change = to_fem_change(report.change, deformed);
    ASSERT_TRUE(fem::check_topology_change(deformed, change).empty());
    fem::carry_node_vector(change, current);  // as the FEM carries its positions
  }
  EXPECT_EQ(deformed.num_tets(), reference.num_tets()) << GetParam();
  EXPECT_EQ(deformed.connected_components().count, pieces) << GetParam();

  fem::TetMesh deleted = original;
  ElementDeletionCutter deletion(deleted);
  for (int k = 0; k < steps; ++k) deletion.step(blade.at(s_at(k)), blade.at(s_at(k + 1)));
  for (const auto& violation : deleted.validate())
    EXPECT_TRUE(is_acceptable_after_deletion(violation)) << GetParam() << ": " << violation.message;
  EXPECT_GT(deletion.totals().tets_removed, 0);
  EXPECT_LT(deleted.total_volume(), volume);
  RecordProperty("deleted_tets", deletion.totals().tets_removed);
}

// The IPC bunny cut by a vertical blade moving across it (scenes/paper-bunny-cut.json on the rest
// shape) with mes snapping. A snap once moved vertex 171 past a face of a cut tet around it, and
// the snapped pattern, which orders each sub-tet's nodes by its sign, made the folded sub-tet look
// positive: two tets on the same side of a face (15 %, step 27); at 30 % a tet got all four
// vertices on the cut (an exception). Now such snaps are refused. After every step no tets
// overlap (the transient pinches of cutting/README.md "Known defect" are not asserted here),
// and after withdrawal the mesh is valid and cut through.
TEST(RealMeshCutBunny, SnappingNeverFoldsATetOverItsNeighbour) {
  SOFTCUT_EXTERNAL_FILE_OR_RETURN(path, "ipc/bunny.msh");
  for (const double snap_threshold : {0.15, 0.3}) {
    fem::TetMesh mesh = scenes::read_mesh(path).mesh;
    for (std::size_t n = 0; n < mesh.num_nodes(); ++n)
      mesh.set_rest_position(static_cast<fem::NodeId>(n), 0.03 * mesh.rest_position(static_cast<fem::NodeId>(n)));
    Cutter cutter(CutterVariant::mes, mesh, {}, snap_threshold);
    // The scene's blade: 12 cm, vertical, in the plane x = -1 cm, 1.33 mm per step along y.
    const auto pose = [](int step) {
      const fem::Vec3 centre(-0.01, -0.02 + 0.112 * std::clamp((0.01 * step - 0.1) / 0.84, 0.0, 1.0), 0.0);
      return BladePose{{centre - fem::Vec3(0, 0, 0.06), centre + fem::Vec3(0, 0, 0.06)}};
    };
    const std::string context = "snap threshold " + std::to_string(snap_threshold);
    for (int step = 0; step < 100; ++step) {
      cutter.step(pose(step), pose(step + 1));
      for (const fem::MeshViolation& violation : mesh.validate())
        ASSERT_TRUE(violation.kind != fem::MeshViolation::Kind::inconsistent_face_orientation &&
                    violation.kind != fem::MeshViolation::Kind::overfull_face &&
                    violation.kind != fem::MeshViolation::Kind::non_positive_volume)
            << context << ", step " << step << ": " << violation.message;
    }
    cutter.withdraw();
    const auto violations = mesh.validate();
    EXPECT_TRUE(violations.empty()) << context << ": " << violations.front().message;
    EXPECT_GE(mesh.connected_components().count, 2) << context;
    EXPECT_GT(cutter.totals().snapped_vertices, 0) << context;
  }
}

// The non-progressive crack must stay a manifold boundary while some of its points wait joined:
// on this vertical cut of the bunny it used to pinch (a joined crack segment between two open
// sides: a boundary edge of four faces, hybrid step 22, mes step 29; a joined point between two
// open sheets, step 32). validate() must be clean after every one of the 100 steps, for both
// non-progressive variants, with and without snapping.
TEST(RealMeshCutBunny, NonProgressiveCrackStaysManifoldWhilePointsWait) {
  SOFTCUT_EXTERNAL_FILE_OR_RETURN(path, "ipc/bunny.msh");
  for (const CutterVariant variant : {CutterVariant::mes, CutterVariant::hybrid}) {
    for (const double snap_threshold : {0.0, 0.15}) {
      fem::TetMesh mesh = scenes::read_mesh(path).mesh;
      for (std::size_t n = 0; n < mesh.num_nodes(); ++n)
        mesh.set_rest_position(static_cast<fem::NodeId>(n),
                               0.03 * mesh.rest_position(static_cast<fem::NodeId>(n)));
      const double volume = mesh.total_volume();
      Cutter cutter(variant, mesh, {}, snap_threshold);
      const auto pose = [](int step) {
        const fem::Vec3 centre(-0.01, -0.02 + 0.112 * std::clamp((0.01 * step - 0.1) / 0.84, 0.0, 1.0), 0.0);
        return BladePose{{centre - fem::Vec3(0, 0, 0.06), centre + fem::Vec3(0, 0, 0.06)}};
      };
      const std::string context =
          std::string(to_string(variant)) + ", snap threshold " + std::to_string(snap_threshold);
      for (int step = 0; step < 100; ++step) {
        cutter.step(pose(step), pose(step + 1));
        const auto violations = mesh.validate();
        ASSERT_TRUE(violations.empty()) << context << ", step " << step << ": " << violations.front().message;
      }
      cutter.withdraw();
      const auto violations = mesh.validate();
      EXPECT_TRUE(violations.empty()) << context << ": " << violations.front().message;
      EXPECT_GE(mesh.connected_components().count, 2) << context;
      // Without snapping the volume is kept to rounding (1e-12 relative: sums of ~20k tets).
      if (snap_threshold == 0.0) {
        EXPECT_NEAR(mesh.total_volume(), volume, 1e-12 * volume) << context;
      }
    }
  }
}

// Property test of the same (real_mesh_sweeps.h): 12 random sweeps per mesh here; the long
// label runs 400 (real_mesh_sweep_long_test.cpp).
TEST(RealMeshCutSweeps, RandomNonProgressiveSweepsKeepTheBoundaryManifold) {
  const SweepTotals totals = check_random_non_progressive_sweeps(12);
  RecordProperty("steps_checked", totals.steps_checked);
  RecordProperty("openings_deferred", totals.openings_deferred);
  EXPECT_GT(totals.openings_deferred, 0);  // these seeds make the opening order defer a point
}

// Sweeps in the plane of a mesh face (real_mesh_sweeps.h, FacePlaneSweep: one pose exactly along
// a mesh edge, one through a vertex) that left a sub-tet inverted by rounding until front nodes
// and edge points were moved inside (cut_point_placement.h): valid after every step with the
// progressive cutter and the hybrid. (The long census counts the sweeps still failing.)
TEST(RealMeshCutSweeps, FacePlaneSweepsKeepTheirTemporarySubTetsPositive) {
  SweepTotals totals;
  for (const auto& [file, seeds] : {std::pair{"ipc/bar-2523.msh", std::vector<unsigned>{4, 5, 8}},
                                    std::pair{"sofa/liver2.msh", std::vector<unsigned>{11, 13, 17, 22}}}) {
    const std::filesystem::path path = ::softcut::testing::external_mesh(file);
    if (path.empty()) continue;
    const fem::TetMesh original = scenes::read_mesh(path).mesh;
    for (unsigned seed : seeds)
      for (CutterVariant variant : {CutterVariant::progressive_ss, CutterVariant::hybrid}) {
        FacePlaneSweep sweep(original, bounds_of(original), seed);
        fem::TetMesh mesh = original;
        run_checked_sweep(mesh, sweep.poses(), variant, 0.0,
                          std::string(file) + " face-plane seed " + std::to_string(seed) + " " +
                              std::string(to_string(variant)),
                          totals);
      }
  }
  RecordProperty("points_moved_inside", totals.points_moved_inside);
  EXPECT_GT(totals.points_moved_inside, 0);
}

// Blades that bend (1 to 3 segments bowed out of their plane) and turn about their direction of
// travel, with pauses (real_mesh_sweeps.h, BendingBladeSweep): every variant at 0 to 30 %
// snapping, validate() clean after every step and no step refused. Before the strip of a twisted
// step was cut into pieces (blade.h), 2 of these 16 sweeps were refused ("a face holds more than
// 2 boundary points": the two long triangles of a twisted quad fold by as much as the twist, and
// the surface crossed edges back and forth). The long census counts the rare refusals left.
TEST(RealMeshCutSweeps, BendingAndTwistingBladesCutWithoutRefusal) {
  SweepTotals totals;
  for_each_sweep_mesh([&](const std::string& file, const fem::TetMesh& original) {
    for (unsigned seed = 0; seed < 8; ++seed) {
      const BendingBladeSweep sweep(bounds_of(original), seed, true, true, true);
      const CutterVariant variant = kSweepVariants[seed % 4];
      const double snap = kSweepSnapThresholds[(seed / 2) % 4];
      fem::TetMesh mesh = original;
      run_checked_sweep(mesh, sweep.poses(), variant, snap,
                        file + " bending seed " + std::to_string(seed) + " " + std::string(to_string(variant)) +
                            " snap " + std::to_string(snap),
                        totals);
    }
  });
  RecordProperty("steps_checked", totals.steps_checked);
}

// A bent cut whose pieces of surface put a vertex on both sides (liver2, BendingBladeSweep seed 92,
// bowed and twisted, mes at 30 % snapping): with one point per edge a tet would hold three cut
// edges on one face, and the step was refused. reconcile_crossings (step_observation.h) changes
// that step's decisions around the vertex instead: the sweep runs to the end, valid after every
// step.
TEST(RealMeshCutSweeps, ABentCutThatPassesAVertexOnBothSidesIsReconciled) {
  const std::filesystem::path path = ::softcut::testing::external_mesh("sofa/liver2.msh");
  if (path.empty()) GTEST_SKIP() << "SOFTCUT_EXTERNAL_DATA is not set";
  fem::TetMesh mesh = scenes::read_mesh(path).mesh;
  const BendingBladeSweep sweep(bounds_of(mesh), 92, true, true, true);
  SweepTotals totals;
  EXPECT_TRUE(run_checked_sweep(mesh, sweep.poses(), CutterVariant::mes, 0.3, "seed 92", totals));
  EXPECT_GT(totals.crossings_reconciled, 0);
}

// The same with a hand that goes back and forth: 15 % of the poses step back by 0.3 of a step
// (BendingBladeSweep's reversals), straight and bending blades, every variant at 0 to 30 %
// snapping: valid after every step, no step refused (a step back sweeps nothing, blade.h
// CuttingDirection; without it 3 of these 16 sweeps were refused, and 90 of 400 in fuzzing were
// refused or left the mesh invalid).
TEST(RealMeshCutSweeps, BladesThatStepBackAlongTheirCutCutWithoutRefusal) {
  SweepTotals totals;
  int retractions = 0;
  for_each_sweep_mesh([&](const std::string& file, const fem::TetMesh& original) {
    for (unsigned seed = 0; seed < 8; ++seed) {
      const bool bending = seed % 2 == 1;
      const BendingBladeSweep sweep(bounds_of(original), seed, bending, bending, true, true);
      const CutterVariant variant = kSweepVariants[(seed / 2) % 4];
      const double snap = kSweepSnapThresholds[seed % 4];
      fem::TetMesh mesh = original;
      const std::string context = file + " step-back seed " + std::to_string(seed) + " " +
                                  std::string(to_string(variant)) + " snap " + std::to_string(snap);
      run_checked_sweep(mesh, sweep.poses(), variant, snap, context, totals);
      for (std::size_t k = 1; k < sweep.progress.size(); ++k)
        retractions += sweep.progress[k] < sweep.progress[k - 1] ? 1 : 0;
    }
  });
  EXPECT_GT(retractions, 0);  // the sweeps did step back
  RecordProperty("steps_checked", totals.steps_checked);
}

// Blades shorter than the tissue (BendingBladeSweep's short_blade: the tip stops near the sweep's
// line through the middle of the mesh), straight and bending, with pauses: the tip's path is the
// bottom of the cut (cut_trail.h). Every variant at 0 to 30 % snapping, valid after every step,
// no step refused; each sweep through the mesh cut (made nodes: cut points, or copies of snapped
// vertices). Before the trail every such sweep whose
// tip met the tissue was refused ("front points must number 0 or 2"): 202 of 480 in fuzzing.
TEST(RealMeshCutSweeps, ShortBladesCutWithTheirTipInsideTheTissue) {
  SweepTotals totals;
  for_each_sweep_mesh([&](const std::string& file, const fem::TetMesh& original) {
    for (unsigned seed = 0; seed < 8; ++seed) {
      const bool bending = seed % 2 == 1;
      const BendingBladeSweep sweep(bounds_of(original), seed, bending, bending, true, false, true);
      const CutterVariant variant = kSweepVariants[(seed / 2) % 4];
      const double snap = kSweepSnapThresholds[seed % 4];
      fem::TetMesh mesh = original;
      const std::string context = file + " short-blade seed " + std::to_string(seed) + " " +
                                  std::string(to_string(variant)) + " snap " + std::to_string(snap);
      run_checked_sweep(mesh, sweep.poses(), variant, snap, context, totals);
      // A sweep through the mesh passes its middle: it cut (a sweep that stops may stop short).
      if (sweep.stop == sweep.reach) {
        EXPECT_GT(mesh.num_nodes(), original.num_nodes()) << context << ": nothing was cut";
      }
    }
  });
  RecordProperty("steps_checked", totals.steps_checked);
}

// A short blade whose tip goes around an edge (liver2, BendingBladeSweep seed 99 with a short
// blade, straight, progressive-ss-shortcut): one tet of the ring around that edge held the tip's
// path and the blade as two front arcs meeting beyond the edge, and the step was refused.
// defer_excursions (step_observation.h) holds the edge's crossing back a step instead: the sweep
// runs to the end, valid after every step, and is withdrawn valid.
TEST(RealMeshCutSweeps, AShortBladesTipGoingAroundAnEdgeIsHeldBackAStep) {
  const std::filesystem::path path = ::softcut::testing::external_mesh("sofa/liver2.msh");
  if (path.empty()) GTEST_SKIP() << "SOFTCUT_EXTERNAL_DATA is not set";
  fem::TetMesh mesh = scenes::read_mesh(path).mesh;
  const BendingBladeSweep sweep(bounds_of(mesh), 99, false, false, true, false, true);
  SweepTotals totals;
  EXPECT_TRUE(run_checked_sweep(mesh, sweep.poses(), CutterVariant::progressive_ss_shortcut, 0.0, "seed 99", totals));
  EXPECT_GT(totals.excursions_deferred, 0);
}

// A bowed and turning blade whose cutting edge dips through a face of a tet it has cut through
// and back (bar-2523, BendingBladeSweep seed 16, mes without snapping): the face is a notch
// beside three cut edges, and the step was refused ("a face holds more than 2 boundary points").
// A notch face's two points are never a pattern's nodes (the notch alone keeps the tet whole), so
// the tet drops them and is cut through: the sweep runs to the end, valid after every step.
TEST(RealMeshCutSweeps, ACuttingEdgeDippingThroughTheFaceOfACutTetIsANotch) {
  const std::filesystem::path path = ::softcut::testing::external_mesh("ipc/bar-2523.msh");
  if (path.empty()) GTEST_SKIP() << "SOFTCUT_EXTERNAL_DATA is not set";
  fem::TetMesh mesh = scenes::read_mesh(path).mesh;
  const BendingBladeSweep sweep(bounds_of(mesh), 16, true, true, true);
  SweepTotals totals;
  EXPECT_TRUE(run_checked_sweep(mesh, sweep.poses(), CutterVariant::mes, 0.0, "seed 16", totals));
}

// A blade turning about its direction of travel (liver2, BendingBladeSweep seed 59, twisted,
// progressive-ss-shortcut at 15 %): its strip, in pieces, crosses a mesh edge three times, two of
// them in pieces that share an edge (a fold between them). The step was refused; the folded pair
// cancels (strip_crossing, segment_triangle.h) and the edge is crossed once, so the sweep runs to
// the end, valid after every step.
TEST(RealMeshCutSweeps, AnEdgeThatATwistedStripCrossesThreeTimesIsCrossedOnce) {
  const std::filesystem::path path = ::softcut::testing::external_mesh("sofa/liver2.msh");
  if (path.empty()) GTEST_SKIP() << "SOFTCUT_EXTERNAL_DATA is not set";
  fem::TetMesh mesh = scenes::read_mesh(path).mesh;
  const BendingBladeSweep sweep(bounds_of(mesh), 59, false, true, true);
  SweepTotals totals;
  EXPECT_TRUE(run_checked_sweep(mesh, sweep.poses(), CutterVariant::progressive_ss_shortcut, 0.15, "seed 59", totals));
}

INSTANTIATE_TEST_SUITE_P(SharedData, RealMeshCut,
                         ::testing::Values("sofa/liver.msh", "sofa/liver2.msh", "ipc/bunny.msh",
                                           "ipc/bar-2523.msh"),
                         [](const auto& info) {
                           std::string name = info.param;
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

}  // namespace
}  // namespace softcut::cutting
