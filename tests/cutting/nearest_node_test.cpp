// The nearest-node baseline: the mesh separates along existing faces near the path; no tet is
// added or reshaped, so the count and the volume are kept exactly.
#include <gtest/gtest.h>

#include "cut_checks.h"

#include <string>

#include "softcut/cutting/element_deletion.h"
#include "softcut/cutting/nearest_node_cutter.h"
#include "softcut/fem/mesh_generators.h"
#include "softcut/fem/topology_change.h"

namespace softcut::cutting {
namespace {

using testing::box_mesh;
using testing::tilted_blade;

TEST(NearestNode, SeparatesAlongFacesKeepingTetsAndVolume) {
  fem::TetMesh mesh = box_mesh(6);
  const std::size_t tets = mesh.num_tets();
  const double volume = mesh.total_volume();
  NearestNodeCutter cutter(mesh);
  const int steps = 12;
  for (int k = 0; k < steps; ++k) {
    const std::string context = "step " + std::to_string(k);
    const auto report = cutter.step(tilted_blade(-0.45 + 1.95 * k / steps),
                                    tilted_blade(-0.45 + 1.95 * (k + 1) / steps));
    for (const auto& violation : mesh.validate())
      ASSERT_TRUE(is_acceptable_after_deletion(violation)) << context << ": " << violation.message;
    ASSERT_TRUE(fem::check_topology_change(mesh, to_fem_change(report.change, mesh)).empty()) << context;
    ASSERT_EQ(mesh.num_tets(), tets) << context;
    // The same tets relabelled: the volume sum is the same numbers added in another order.
    ASSERT_NEAR(mesh.total_volume(), volume, 1e-12 * volume) << context;
    if (k == steps / 2 - 1) {
      EXPECT_EQ(mesh.connected_components().count, 1) << "half way";
    }
  }
  EXPECT_EQ(mesh.connected_components().count, 2);
  EXPECT_GT(mesh.num_nodes(), 7u * 7u * 7u);  // nodes were split
}

}  // namespace
}  // namespace softcut::cutting
