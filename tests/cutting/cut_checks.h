#pragma once
// Checks and blades shared by the cutting tests.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "softcut/cutting/blade.h"
#include "softcut/fem/mesh_generators.h"
#include "softcut/fem/tet_mesh.h"

namespace softcut::cutting::testing {

// After a cut: validate() clean, every tet positive, and the volume kept. Sub-tet volumes sum to
// the original up to rounding (~1e-15 relative for a few thousand sub-tets); 1e-12 as the issue.
inline void expect_valid(const fem::TetMesh& mesh, double volume, const std::string& context) {
  const auto violations = mesh.validate();
  ASSERT_TRUE(violations.empty()) << context << ": " << violations.size()
                                  << " violations, first: " << violations.front().message;
  ASSERT_NEAR(mesh.total_volume(), volume, 1e-12 * volume) << context;
  mesh.for_each_tet([&](fem::TetId t, const fem::TetNodes&) {
    ASSERT_GT(mesh.signed_volume(t), 0.0) << context << " tet " << t;
  });
}

// A straight blade in the slightly tilted plane x = 0.37 + 0.1 y + 0.05 z, spanning
// z in [-0.5, 1.6], at depth y.
inline BladePose tilted_blade(double y) {
  auto on_plane = [](double y_at, double z) { return Vec3(0.37 + 0.1 * y_at + 0.05 * z, y_at, z); };
  return BladePose{{on_plane(y, -0.5), on_plane(y, 1.6)}};
}

// The unit box in n^3 cubes (6 n^3 tets).
inline fem::TetMesh box_mesh(int n) {
  fem::BoxMeshSpec spec;
  spec.cells = {n, n, n};
  return fem::make_box_mesh(spec);
}

// The box of the random-sweep tests: 5 x 4 x 5 cubes of the unit box.
inline fem::TetMesh sweep_box() {
  fem::BoxMeshSpec spec;
  spec.cells = {5, 4, 5};
  return fem::make_box_mesh(spec);
}

// A random planar sweep over the unit box, replayable from its seed: a straight blade spanning
// the box in a random plane through a random centre, moved from outside in `steps` equal steps
// (4 to 19) either through the box and out, or stopping midway.
struct RandomSweep {
  Vec3 centre, along, across;
  double reach = std::sqrt(3.0);
  double stop = 0.0;
  int steps = 0;

  // The pose after k of the steps.
  BladePose pose(int k) const {
    const double s = -1.2 * reach + (stop + 1.2 * reach) * k / steps;
    return BladePose{{centre + s * across - reach * along, centre + s * across + reach * along}};
  }
};

inline RandomSweep random_sweep(unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> gaussian;
  RandomSweep sweep;
  sweep.centre = Vec3(0.2 + 0.6 * uniform(random), 0.2 + 0.6 * uniform(random), 0.2 + 0.6 * uniform(random));
  const Vec3 normal = Vec3(gaussian(random), gaussian(random), gaussian(random)).normalized();
  sweep.along = normal.unitOrthogonal();
  sweep.across = normal.cross(sweep.along);
  sweep.stop = uniform(random) < 0.5 ? 1.2 * sweep.reach : (uniform(random) * 0.6 - 0.3) * sweep.reach;
  sweep.steps = 4 + static_cast<int>(uniform(random) * 16);
  return sweep;
}

}  // namespace softcut::cutting::testing
