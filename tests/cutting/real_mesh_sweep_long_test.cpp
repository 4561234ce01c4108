// The random sweeps of real_mesh_sweeps.h at length: 400 seeds per mesh, hybrid, mes and
// progressive-ss-shortcut in turn (with snapping on half of them: NonProgressiveCutter) (label
// long, skipped by CI; 1.5 to 3.5 minutes on the shared machine), and a census of the sweeps in
// the plane of a mesh face that near-coplanar rounding still breaks (below).
#include <gtest/gtest.h>
#include <gtest/gtest-spi.h>

#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "real_mesh_sweeps.h"

namespace softcut::cutting {
namespace {

TEST(RealMeshCutSweepsLong, FourHundredRandomNonProgressiveSweepsPerMeshKeepTheBoundaryManifold) {
  const SweepTotals totals = check_random_non_progressive_sweeps(
      400, {CutterVariant::hybrid, CutterVariant::mes, CutterVariant::progressive_ss_shortcut});
  RecordProperty("steps_checked", totals.steps_checked);
  RecordProperty("openings_deferred", totals.openings_deferred);
  EXPECT_GT(totals.openings_deferred, 0);  // the deferring branch of the opening order ran
}

// A census of a known limit, not a pass/fail property: sweeps in the plane of a mesh face
// (real_mesh_sweeps.h, FacePlaneSweep: one pose exactly along a mesh edge, one through a mesh
// vertex, every face of that plane on the strip up to the rounding of the blade's points). The
// symbolic perturbation decides every contact, but the new nodes are rounded constructions, and
// next to such near-coplanar contacts the temporary SS sub-tets (whose face points then sit
// within about 1e-6 of each other) can come out inverted by 1e-20 to 1e-8 in volume; MES
// sub-tets less often. Measured on 24 seeds per mesh (liver2, bar-2523) at 0 and 15 % snapping:
// every variant 1 of 48 sweeps with a refusal at either threshold (2026-12-13 evening, with the
// symmetric patterns in every variant that has them): liver2 seed 16, a tet whose face would
// hold more than two boundary points (E{e1,e4,e5} F{f0,f3}), refused with the mesh untouched.
// Earlier the same day progressive-ss, progressive-ss-shortcut and hybrid had 3 of 48 (two
// sub-tets whose four points all lay in the blade's plane up to rounding), mes 1.
// Before strip_crossing cancelled two crossings of strip triangles sharing an edge (an edge in
// the plane up to rounding was often refused as crossed twice) 21 and 7 of 48; then 18 and 2
// before front nodes, and 6 and 1 before edge points, were moved inside (cut_point_placement.h).
// The test prints the counts and fails if a variant gets worse.
TEST(RealMeshCutSweepsLong, FacePlaneSweepsCensusOfNearCoplanarFailures) {
  const std::vector<std::pair<CutterVariant, int>> measured{{CutterVariant::hybrid, 1},
                                                            {CutterVariant::mes, 1},
                                                            {CutterVariant::progressive_ss, 1},
                                                            {CutterVariant::progressive_ss_shortcut, 1}};
  for (const auto& [variant, worst] : measured)
    for (const double snap : {0.0, 0.15}) {
      int failed = 0, runs = 0;
      for_each_sweep_mesh([&](const std::string& file, const fem::TetMesh& original) {
        for (unsigned seed = 1; seed <= 24; ++seed) {
          FacePlaneSweep sweep(original, bounds_of(original), seed);
          fem::TetMesh mesh = original;
          SweepTotals totals;
          ::testing::TestPartResultArray failures;
          {
            const ::testing::ScopedFakeTestPartResultReporter count_only(
                ::testing::ScopedFakeTestPartResultReporter::INTERCEPT_ONLY_CURRENT_THREAD, &failures);
            run_checked_sweep(mesh, sweep.poses(), variant, snap, file, totals);
          }
          ++runs;
          failed += failures.size() > 0;
        }
      });
      std::printf("face-plane sweeps, %s, snap %.2f: %d of %d with a violation or refusal\n",
                  std::string(to_string(variant)).c_str(), snap, failed, runs);
      EXPECT_LE(failed, worst) << to_string(variant) << " snap " << snap;
    }
}

// A census of bending and twisting blades (real_mesh_sweeps.h, BendingBladeSweep, with pauses):
// 200 seeds per mesh (liver2, bar-2523) for each of bowed, twisted and both, every variant in
// turn at 0 / 5 / 15 / 30 % snapping. No step may leave the mesh invalid; refused steps are
// counted. Measured 2026-12-13 (session 8) on the 1200 sweeps: none refused. Before: 1 (a
// twisted strip crossing an edge three times, two of them in pieces sharing an edge: the folded
// pair now cancels, segment_triangle.h), and before that 4 (a cutting edge bending through a
// face into the next tet and back, now a notch there: step_observation.h), 6 without the
// reconciliation of bent crossings, 171 with two long triangles per twisted step (before blade.h
// cut them into pieces), 129 with the reconciliation alone. Fails if any is refused.
TEST(RealMeshCutSweepsLong, BendingBladeSweepsCensusOfRefusals) {
  constexpr int kMeasuredRefusals = 0;
  int refused = 0, runs = 0, invalid = 0;
  SweepTotals totals;
  for_each_sweep_mesh([&](const std::string& file, const fem::TetMesh& original) {
    const Eigen::AlignedBox3d bounds = bounds_of(original);
    for (const auto& [bowed, twisted] : {std::pair{true, false}, std::pair{false, true}, std::pair{true, true}})
      for (unsigned seed = 0; seed < 200; ++seed) {
        const BendingBladeSweep sweep(bounds, seed, bowed, twisted, true);
        const CutterVariant variant = kSweepVariants[seed % 4];
        const double snap = kSweepSnapThresholds[(seed / 4) % 4];
        fem::TetMesh mesh = original;
        const std::string context = file + " seed " + std::to_string(seed) + " bow " + std::to_string(bowed) +
                                    " twist " + std::to_string(twisted) + " " + std::string(to_string(variant)) +
                                    " snap " + std::to_string(snap);
        ++runs;
        invalid += run_checked_sweep(mesh, sweep.poses(), variant, snap, context, totals, &refused) ? 0 : 1;
      }
  });
  std::printf("bending-blade sweeps: %d of %d refused, %d left the mesh invalid, %d crossings reconciled\n",
              refused, runs, invalid, totals.crossings_reconciled);
  EXPECT_EQ(invalid, 0);
  EXPECT_LE(refused, kMeasuredRefusals);
  EXPECT_GT(totals.crossings_reconciled, 0);  // the reconciliation of bent crossings ran
}

// Blades shorter than the tissue, 200 seeds x {straight, bowed and turning} x {liver2, bar-2523},
// with pauses, every variant at 0 / 5 / 15 / 30 % snapping: no step may leave the mesh invalid;
// refused steps are counted. Measured 2026-12-13: none (4 before defer_excursions, where the tip's
// path and the blade were two front arcs of one tet meeting beyond an edge of it; every such
// sweep whose tip met the tissue before the trail of cut_trail.h). Fails if any is refused.
TEST(RealMeshCutSweepsLong, ShortBladeSweepsCensusOfRefusals) {
  constexpr int kMeasuredRefusals = 0;
  int refused = 0, runs = 0, invalid = 0;
  SweepTotals totals;
  for_each_sweep_mesh([&](const std::string& file, const fem::TetMesh& original) {
    const Eigen::AlignedBox3d bounds = bounds_of(original);
    for (const bool bending : {false, true})
      for (unsigned seed = 0; seed < 200; ++seed) {
        const BendingBladeSweep sweep(bounds, seed, bending, bending, true, false, true);
        const CutterVariant variant = kSweepVariants[seed % 4];
        const double snap = kSweepSnapThresholds[(seed / 4) % 4];
        fem::TetMesh mesh = original;
        const std::string context = file + " seed " + std::to_string(seed) + " bending " + std::to_string(bending) +
                                    " " + std::string(to_string(variant)) + " snap " + std::to_string(snap);
        ++runs;
        invalid += run_checked_sweep(mesh, sweep.poses(), variant, snap, context, totals, &refused) ? 0 : 1;
      }
  });
  std::printf("short-blade sweeps: %d of %d refused, %d left the mesh invalid\n", refused, runs, invalid);
  EXPECT_EQ(invalid, 0);
  EXPECT_LE(refused, kMeasuredRefusals);
}

}  // namespace
}  // namespace softcut::cutting
