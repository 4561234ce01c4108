#pragma once
// Checks and blades shared by the cutting tests.

#include <gtest/gtest.h>

#include <string>

#include "softcut/cutting/blade.h"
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

}  // namespace softcut::cutting::testing
