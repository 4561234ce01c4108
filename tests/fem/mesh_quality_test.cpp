// Mesh-level quality summary: AvgD and QAR of Zhang et al. 2009, extremes and counts.

#include "softcut/fem/mesh_quality.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "softcut/fem/mesh_generators.h"

namespace softcut::fem {
namespace {

// Sums of a few dozen terms of size ~1: 1e-14 is a few hundred ulps.
constexpr double kSumTolerance = 1e-14;

// A mesh of disjoint corner tets (0,0,0), (s,0,0), (0,1,0), (0,0,1) scaled by s along x:
// volume s / 6, edges s, 1, 1, sqrt(1 + s^2), sqrt(1 + s^2), sqrt(2).
TetMesh stretched_corner_tets(const std::vector<double>& stretch, bool invert_last = false) {
  TetMesh mesh;
  double offset = 0.0;
  for (std::size_t i = 0; i < stretch.size(); ++i) {
    const double s = stretch[i];
    const Vec3 origin(offset, 0.0, 0.0);
    const NodeId a = mesh.add_node(origin);
    const NodeId b = mesh.add_node(origin + Vec3(s, 0, 0));
    const NodeId c = mesh.add_node(origin + Vec3(0, 1, 0));
    const NodeId d = mesh.add_node(origin + Vec3(0, 0, 1));
    const bool invert = invert_last && i + 1 == stretch.size();
    mesh.add_tet(invert ? TetNodes{b, a, c, d} : TetNodes{a, b, c, d});
    offset += s + 1.0;
  }
  return mesh;
}

TEST(MeshQuality, EmptyMeshGivesZeros) {
  const TetMesh mesh;
  const MeshQualityReport report = measure_mesh_quality(mesh, mesh.rest_positions());
  EXPECT_EQ(report.tets, 0u);
  EXPECT_EQ(report.avg_d, 0.0);
  EXPECT_EQ(report.qar, 0.0);
  EXPECT_EQ(report.min_dihedral_deg, 0.0);
  EXPECT_EQ(report.max_dihedral_deg, 0.0);
  EXPECT_EQ(report.min_mean_ratio, 0.0);
  EXPECT_EQ(report.volume_mean, 0.0);
  EXPECT_EQ(report.inverted, 0u);
  EXPECT_TRUE(per_tet_quality(mesh, mesh.rest_positions()).empty());
}

TEST(MeshQuality, TooFewPositionsThrows) {
  const TetMesh mesh = make_box_mesh({});
  const std::vector<Vec3> positions(mesh.num_nodes() - 1, Vec3::Zero());
  EXPECT_THROW(measure_mesh_quality(mesh, positions), std::invalid_argument);
  EXPECT_THROW(per_tet_quality(mesh, positions), std::invalid_argument);
}

TEST(MeshQuality, BoxOfCongruentKuhnTets) {
  // Every cube is split into six congruent Kuhn tets: equal volumes (AvgD = 0), edges 1, sqrt 2
  // and sqrt 3 (QAR = 1 / sqrt 3), dihedral angles 45, 60 and 90 degrees.
  const TetMesh mesh = make_box_mesh({.min_corner = Vec3(0, 0, 0),
                                      .max_corner = Vec3(2, 2, 2),
                                      .cells = {2, 2, 2}});
  const MeshQualityReport report = measure_mesh_quality(mesh, mesh.rest_positions());
  EXPECT_EQ(report.tets, 48u);
  EXPECT_NEAR(report.avg_d, 0.0, kSumTolerance);
  EXPECT_NEAR(report.qar, 1.0 / std::sqrt(3.0), kSumTolerance);
  EXPECT_NEAR(report.min_dihedral_deg, 45.0, 1e-11);
  EXPECT_NEAR(report.max_dihedral_deg, 90.0, 1e-11);
  EXPECT_NEAR(report.max_edge_ratio, std::sqrt(3.0), kSumTolerance);
  EXPECT_NEAR(report.volume_min, 1.0 / 6.0, kSumTolerance);
  EXPECT_NEAR(report.volume_max, 1.0 / 6.0, kSumTolerance);
  EXPECT_NEAR(report.volume_mean, 1.0 / 6.0, kSumTolerance);
  EXPECT_EQ(report.inverted, 0u);
  for (std::size_t count : report.tets_with_min_dihedral_below) EXPECT_EQ(count, 0u);
  for (std::size_t count : report.tets_with_mean_ratio_below) EXPECT_EQ(count, 0u);
}

TEST(MeshQuality, AvgDAndQarOfAKnownSet) {
  // Volumes 1/6, 2/6, 3/6: v_avg = 2/6, AvgD = (1 + 0 + 1) / 3 / 2 = 1/3.
  // Edge quotients 1/sqrt(2), 1/sqrt(5), 1/sqrt(10).
  const TetMesh mesh = stretched_corner_tets({1.0, 2.0, 3.0});
  const MeshQualityReport report = measure_mesh_quality(mesh, mesh.rest_positions());
  EXPECT_EQ(report.tets, 3u);
  EXPECT_NEAR(report.avg_d, 1.0 / 3.0, kSumTolerance);
  EXPECT_NEAR(report.qar, (1.0 / std::sqrt(2.0) + 1.0 / std::sqrt(5.0) + 1.0 / std::sqrt(10.0)) / 3.0,
              kSumTolerance);
  EXPECT_NEAR(report.volume_min, 1.0 / 6.0, kSumTolerance);
  EXPECT_NEAR(report.volume_max, 3.0 / 6.0, kSumTolerance);
  EXPECT_NEAR(report.volume_mean, 2.0 / 6.0, kSumTolerance);
}

TEST(MeshQuality, InvertedTetCountsByItsSizeInAvgD) {
  // |volumes| 1/6, 2/6, 3/6, 2/6 (the last inverted): v_avg = 2/6, AvgD = (1+0+1+0)/4/2 = 1/4.
  const TetMesh mesh = stretched_corner_tets({1.0, 2.0, 3.0, 2.0}, /*invert_last=*/true);
  const MeshQualityReport report = measure_mesh_quality(mesh, mesh.rest_positions());
  EXPECT_EQ(report.inverted, 1u);
  EXPECT_NEAR(report.avg_d, 0.25, kSumTolerance);
  EXPECT_NEAR(report.volume_min, -2.0 / 6.0, kSumTolerance);
  EXPECT_NEAR(report.volume_mean, (1.0 + 2.0 + 3.0 - 2.0) / 6.0 / 4.0, kSumTolerance);
  EXPECT_LT(report.min_mean_ratio, 0.0);
  // The inverted tet has a negative mean ratio, so it is "poor" at every threshold.
  for (std::size_t count : report.tets_with_mean_ratio_below) EXPECT_GE(count, 1u);
}

TEST(MeshQuality, AllFlatTetsGiveZeroAvgD) {
  TetMesh mesh;
  for (int i = 0; i < 2; ++i) {
    const Vec3 origin(3.0 * i, 0, 0);
    mesh.add_tet({mesh.add_node(origin), mesh.add_node(origin + Vec3(1, 0, 0)),
                  mesh.add_node(origin + Vec3(0, 1, 0)), mesh.add_node(origin + Vec3(1, 1, 0))});
  }
  const MeshQualityReport report = measure_mesh_quality(mesh, mesh.rest_positions());
  EXPECT_EQ(report.avg_d, 0.0);
  EXPECT_EQ(report.inverted, 2u);
  EXPECT_EQ(report.max_radius_ratio, kDegenerateRatio);
  EXPECT_EQ(report.tets_with_min_dihedral_below[0], 2u);
}

TEST(MeshQuality, SliverCountsFollowThresholds) {
  // Square corners lifted alternately by +-h: min dihedral arccos(1 / (1 + 4 h^2)).
  // h = 0.05 -> 8.07 deg (below 10 and 20), h = 0.1 -> 15.9 deg (below 20 only).
  TetMesh mesh;
  double x = 0.0;
  for (double h : {0.05, 0.1}) {
    mesh.add_tet({mesh.add_node(Vec3(x + 1, 0, h)), mesh.add_node(Vec3(x - 1, 0, h)),
                  mesh.add_node(Vec3(x, 1, -h)), mesh.add_node(Vec3(x, -1, -h))});
    x += 5.0;
  }
  const MeshQualityReport report = measure_mesh_quality(mesh, mesh.rest_positions());
  ASSERT_EQ(kSliverDihedralThresholdsDeg, (std::array<double, 3>{5.0, 10.0, 20.0}));
  EXPECT_EQ(report.tets_with_min_dihedral_below[0], 0u);
  EXPECT_EQ(report.tets_with_min_dihedral_below[1], 1u);
  EXPECT_EQ(report.tets_with_min_dihedral_below[2], 2u);
  EXPECT_NEAR(report.min_dihedral_deg, std::acos(1.0 / 1.01) * 180.0 / std::acos(-1.0), 1e-10);
}

TEST(MeshQuality, DeadSlotsAreZeroAndIgnored) {
  TetMesh mesh = stretched_corner_tets({1.0, 2.0, 3.0});
  mesh.remove_tet(1);
  const auto per_tet = per_tet_quality(mesh, mesh.rest_positions());
  ASSERT_EQ(per_tet.size(), 3u);
  EXPECT_EQ(per_tet[1].signed_volume, 0.0);
  EXPECT_EQ(per_tet[1].edge_ratio, 0.0);
  EXPECT_EQ(per_tet[1].mean_ratio, 0.0);
  EXPECT_NEAR(per_tet[2].signed_volume, 0.5, kSumTolerance);

  // Volumes 1/6 and 3/6: v_avg = 2/6, AvgD = 1/2.
  const MeshQualityReport report = measure_mesh_quality(mesh, mesh.rest_positions());
  EXPECT_EQ(report.tets, 2u);
  EXPECT_NEAR(report.avg_d, 0.5, kSumTolerance);
}

TEST(MeshQuality, MeasuresTheGivenPositionsNotTheRestShape) {
  const TetMesh mesh = stretched_corner_tets({1.0, 2.0, 3.0});
  std::vector<Vec3> doubled(mesh.rest_positions().begin(), mesh.rest_positions().end());
  for (Vec3& x : doubled) x *= 2.0;
  const MeshQualityReport rest = measure_mesh_quality(mesh, mesh.rest_positions());
  const MeshQualityReport deformed = measure_mesh_quality(mesh, doubled);
  EXPECT_NEAR(deformed.avg_d, rest.avg_d, kSumTolerance);
  EXPECT_NEAR(deformed.qar, rest.qar, kSumTolerance);
  EXPECT_NEAR(deformed.volume_mean, 8.0 * rest.volume_mean, kSumTolerance);
}

TEST(MeshQuality, PerTetMatchesTetQuality) {
  const TetMesh mesh = make_box_mesh({.cells = {2, 1, 1}});
  const auto per_tet = per_tet_quality(mesh, mesh.rest_positions());
  ASSERT_EQ(per_tet.size(), mesh.tet_slot_count());
  mesh.for_each_tet([&](TetId tet, const TetNodes& n) {
    const auto x = mesh.rest_positions();
    const TetQuality expected = tet_quality(x[static_cast<std::size_t>(n[0])],
                                            x[static_cast<std::size_t>(n[1])],
                                            x[static_cast<std::size_t>(n[2])],
                                            x[static_cast<std::size_t>(n[3])]);
    EXPECT_EQ(per_tet[static_cast<std::size_t>(tet)].radius_ratio, expected.radius_ratio);
    EXPECT_EQ(per_tet[static_cast<std::size_t>(tet)].signed_volume, expected.signed_volume);
  });
}

}  // namespace
}  // namespace softcut::fem
