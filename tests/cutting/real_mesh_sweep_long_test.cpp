// The random sweeps of real_mesh_sweeps.h at length: 400 seeds per mesh, hybrid, mes and
// progressive-ss-shortcut in turn (with snapping on half of them: NonProgressiveCutter) (label
// long, skipped by CI; 1.5 to 3.5 minutes on the shared machine).
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace softcut::cutting
