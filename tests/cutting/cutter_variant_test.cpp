#include "softcut/cutting/cutter_variant.h"
#include "softcut/cutting/node_positions.h"

#include <gtest/gtest.h>

#include <string>

#include "softcut/fem/mesh_generators.h"
#include "softcut/fem/topology_change.h"

namespace softcut::cutting {
namespace {

TEST(CutterVariant, NamesRoundTripAndUnknownNamesAreRefused) {
  for (const CutterVariant variant : all_cutter_variants())
    EXPECT_EQ(parse_cutter_variant(to_string(variant)), variant);
  EXPECT_EQ(all_cutter_variants().size(), 6u);
  try {
    parse_cutter_variant("scalpel");
    FAIL() << "scalpel is no variant";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("unknown"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("nearest-node"), std::string::npos) << error.what();
  }
}

// Every variant cuts a box through in steps: valid after each step (element deletion up to the
// non-manifold kinds it accepts), the change consistent, two pieces at the end.
TEST(CutterVariant, EveryVariantCutsABoxThroughInSteps) {
  auto blade = [](double y) {
    auto on_plane = [](double y_at, double z) { return Vec3(0.37 + 0.1 * y_at + 0.05 * z, y_at, z); };
    return BladePose{{on_plane(y, -0.5), on_plane(y, 1.6)}};
  };
  for (const CutterVariant variant : all_cutter_variants()) {
    const std::string name(to_string(variant));
    fem::BoxMeshSpec spec;
    spec.cells = {4, 4, 4};
    fem::TetMesh mesh = fem::make_box_mesh(spec);
    Cutter cutter(variant, mesh);
    EXPECT_EQ(cutter.variant(), variant);
    const int steps = 8;
    for (int k = 0; k < steps; ++k) {
      const auto report =
          cutter.step(blade(-0.45 + 1.95 * k / steps), blade(-0.45 + 1.95 * (k + 1) / steps));
      EXPECT_TRUE(fem::check_topology_change(mesh, to_fem_change(report.change, mesh)).empty())
          << name << " step " << k;
      for (const auto& violation : mesh.validate())
        // The baselines may leave non-manifold spots.
        EXPECT_TRUE((variant == CutterVariant::element_deletion ||
                     variant == CutterVariant::nearest_node) &&
                    is_acceptable_after_deletion(violation))
            << name << " step " << k << ": " << violation.message;
    }
    cutter.withdraw();
    EXPECT_EQ(mesh.connected_components().count, 2) << name;
    EXPECT_GT(cutter.totals().tets_removed, 0) << name;
  }
}

TEST(NodePositions, ConvertsTheFemsNodeMajorVector) {
  Eigen::VectorXd values(6);
  values << 1, 2, 3, 4, 5, 6;
  const auto points = node_positions(values);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[1], Vec3(4, 5, 6));
  EXPECT_THROW(node_positions(Eigen::VectorXd(5)), std::invalid_argument);
}

}  // namespace
}  // namespace softcut::cutting
