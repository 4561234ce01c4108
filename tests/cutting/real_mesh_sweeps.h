#pragma once
// Property test of the non-progressive machinery on real meshes (README "Opening order"): random
// planar sweeps over two unstructured meshes of ../shared/data (liver2, bar-2523), with `mes` and
// `hybrid` (and, at length, the progressive variants, which snap on the same machinery) at 0 and
// 15 % snapping; validate() must be clean after every step and after the
// withdrawal. A failure names its mesh and seed for replay. (The structured box of the other
// sweeps never pinched; these meshes did, 1 sweep in 12, before the opening order.)

#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "softcut/cutting/cutter_variant.h"
#include "softcut/scenes/mesh_reader.h"
#include "test_data.h"

namespace softcut::cutting {

struct SweepTotals {
  int steps_checked = 0;
  int openings_deferred = 0;
};

// Seeds 1..seeds_per_mesh on each mesh: a random plane through a random centre in the middle 40 %
// of the bounding box, swept from outside in 6 to 29 steps, through the mesh or stopping midway,
// then withdrawn; seed % (number of variants) picks the variant, seed % 4 the snap threshold.
inline SweepTotals check_random_non_progressive_sweeps(
    unsigned seeds_per_mesh, const std::vector<CutterVariant>& variants = {CutterVariant::hybrid, CutterVariant::mes}) {
  SweepTotals totals;
  for (const char* file : {"sofa/liver2.msh", "ipc/bar-2523.msh"}) {
    bool failed = false;  // the first failure on a mesh ends that mesh's seeds
    // A missing file is a recorded failure when SOFTCUT_EXTERNAL_DATA is set; otherwise skipped.
    const std::filesystem::path path = ::softcut::testing::external_mesh(file);
    if (path.empty()) continue;
    const fem::TetMesh original = scenes::read_mesh(path).mesh;
    Eigen::AlignedBox3d bounds;
    bounds.setEmpty();
    for (const fem::Vec3& x : original.rest_positions()) bounds.extend(x);
    const double reach = bounds.sizes().norm();
    for (unsigned seed = 1; seed <= seeds_per_mesh && !failed; ++seed) {
      std::mt19937 random(seed);
      std::uniform_real_distribution<double> uniform(0.0, 1.0);
      std::normal_distribution<double> gaussian;
      const fem::Vec3 centre =
          bounds.min() +
          (0.3 * fem::Vec3::Ones() + 0.4 * fem::Vec3(uniform(random), uniform(random), uniform(random)))
              .cwiseProduct(bounds.sizes());
      const fem::Vec3 normal = fem::Vec3(gaussian(random), gaussian(random), gaussian(random)).normalized();
      const fem::Vec3 along = normal.unitOrthogonal(), across = normal.cross(along);
      const double stop = uniform(random) < 0.5 ? reach : (uniform(random) - 0.5) * 0.5 * reach;
      const int steps = 6 + static_cast<int>(uniform(random) * 24);
      const auto pose = [&](int k) {
        const fem::Vec3 at = centre + (-reach + (stop + reach) * k / steps) * across;
        return BladePose{{at - reach * along, at + reach * along}};
      };
      const CutterVariant variant = variants[seed % variants.size()];
      const double snap_threshold = seed % 4 < 2 ? 0.0 : 0.15;
      fem::TetMesh mesh = original;
      Cutter cutter(variant, mesh, {}, snap_threshold);
      const std::string context = std::string(file) + " seed " + std::to_string(seed) + " (" +
                                  std::string(to_string(variant)) + ", snap " +
                                  std::to_string(snap_threshold) + ")";
      try {
        for (int k = 0; k < steps; ++k) {
          cutter.step(pose(k), pose(k + 1));
          const auto violations = mesh.validate();
          if (!violations.empty()) {
            ADD_FAILURE() << context << " step " << k << ": " << violations.front().message;
            failed = true;
            break;
          }
          ++totals.steps_checked;
        }
      } catch (const std::runtime_error& error) {
        // No step may be refused: exact contacts are decided by the symbolic perturbation.
        ADD_FAILURE() << context << ": refused: " << error.what();
        continue;
      }
      if (failed) break;
      cutter.withdraw();
      const auto violations = mesh.validate();
      EXPECT_TRUE(violations.empty()) << context << " withdrawn: " << violations.front().message;
      totals.openings_deferred += cutter.totals().openings_deferred;
    }
  }
  return totals;
}

}  // namespace softcut::cutting
