// Closed-form values and invariances of the per-tet quality measures.

#include "softcut/fem/tet_quality.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <random>

namespace softcut::fem {
namespace {

// A handful of flops per measure, so closed forms hold to a few ulps; 1e-13 leaves margin.
constexpr double kClosedFormTolerance = 1e-13;

const double kRegularDihedralDeg = std::acos(1.0 / 3.0) * 180.0 / std::numbers::pi;

TetQuality quality_of(const std::array<Vec3, 4>& p) { return tet_quality(p[0], p[1], p[2], p[3]); }

// Regular tet with edge length 2 sqrt(2), positively oriented.
std::array<Vec3, 4> regular_tet() {
  return {Vec3(1, 1, 1), Vec3(-1, -1, 1), Vec3(-1, 1, -1), Vec3(1, -1, -1)};
}

// The corner of the unit cube: edges 1, 1, 1 along the axes and sqrt(2) opposite.
std::array<Vec3, 4> corner_tet() {
  return {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
}

void expect_all_finite(const TetQuality& q) {
  for (double value : {q.signed_volume, q.min_edge, q.max_edge, q.edge_ratio,
                       q.max_aspect_ratio_quotient, q.min_dihedral_deg, q.max_dihedral_deg,
                       q.radius_ratio, q.mean_ratio, q.aspect_ratio})
    EXPECT_TRUE(std::isfinite(value)) << value;
}

TEST(TetQuality, RegularTetIsIdealForEveryMeasure) {
  const TetQuality q = quality_of(regular_tet());
  const double edge = 2.0 * std::sqrt(2.0);
  EXPECT_NEAR(q.signed_volume, edge * edge * edge / (6.0 * std::sqrt(2.0)), kClosedFormTolerance);
  EXPECT_NEAR(q.min_edge, edge, kClosedFormTolerance);
  EXPECT_NEAR(q.max_edge, edge, kClosedFormTolerance);
  EXPECT_NEAR(q.edge_ratio, 1.0, kClosedFormTolerance);
  EXPECT_NEAR(q.max_aspect_ratio_quotient, 1.0, kClosedFormTolerance);
  EXPECT_NEAR(q.min_dihedral_deg, kRegularDihedralDeg, 1e-11);
  EXPECT_NEAR(q.max_dihedral_deg, kRegularDihedralDeg, 1e-11);
  EXPECT_NEAR(q.radius_ratio, 1.0, kClosedFormTolerance);
  EXPECT_NEAR(q.mean_ratio, 1.0, kClosedFormTolerance);
  EXPECT_NEAR(q.aspect_ratio, 1.0, kClosedFormTolerance);
}

TEST(TetQuality, CornerTetMatchesHandValues) {
  const TetQuality q = quality_of(corner_tet());
  const double sqrt2 = std::sqrt(2.0);
  const double sqrt3 = std::sqrt(3.0);
  EXPECT_NEAR(q.signed_volume, 1.0 / 6.0, kClosedFormTolerance);
  EXPECT_NEAR(q.min_edge, 1.0, kClosedFormTolerance);
  EXPECT_NEAR(q.max_edge, sqrt2, kClosedFormTolerance);
  EXPECT_NEAR(q.edge_ratio, sqrt2, kClosedFormTolerance);
  EXPECT_NEAR(q.max_aspect_ratio_quotient, 1.0 / sqrt2, kClosedFormTolerance);
  // The three faces on the axes meet at 90 degrees; the slanted face x + y + z = 1 meets each of
  // them at arccos(1 / sqrt(3)).
  const double slanted_deg = std::acos(1.0 / sqrt3) * 180.0 / std::numbers::pi;
  EXPECT_NEAR(q.min_dihedral_deg, slanted_deg, 1e-11);
  EXPECT_NEAR(q.max_dihedral_deg, 90.0, 1e-11);
  // R = sqrt(3)/2 (centre (1/2, 1/2, 1/2)); r = 3 V / sum(A) = 1 / (3 + sqrt(3)).
  // R / (3 r) = (1 + sqrt(3)) / 2, and h_max / (2 sqrt(6) r) is the same number here.
  EXPECT_NEAR(q.radius_ratio, (1.0 + sqrt3) / 2.0, kClosedFormTolerance);
  EXPECT_NEAR(q.aspect_ratio, (1.0 + sqrt3) / 2.0, kClosedFormTolerance);
  // 12 (3 V)^(2/3) / sum(h^2) = 12 (1/2)^(2/3) / 9.
  EXPECT_NEAR(q.mean_ratio, 12.0 * std::cbrt(0.25) / 9.0, kClosedFormTolerance);
}

TEST(TetQuality, DihedralAnglesAreIndexedByLocalEdge) {
  const auto [p0, p1, p2, p3] = corner_tet();
  const auto angles = tet_dihedral_angles_deg(p0, p1, p2, p3);
  const double slanted_deg = std::acos(1.0 / std::sqrt(3.0)) * 180.0 / std::numbers::pi;
  // Local edges 0..2 run from the corner along the axes; 3..5 lie in the slanted face.
  for (int e = 0; e < 3; ++e) EXPECT_NEAR(angles[static_cast<std::size_t>(e)], 90.0, 1e-11);
  for (int e = 3; e < 6; ++e) EXPECT_NEAR(angles[static_cast<std::size_t>(e)], slanted_deg, 1e-11);
}

TEST(TetQuality, SliverAnglesMatchClosedForm) {
  // Corners of a square, alternately lifted by +-h: the two square diagonals are edges with a
  // dihedral angle of 180 - 2 atan(2 h); the four sides have arccos(1 / (1 + 4 h^2)).
  // The acos form loses digits near 0 degrees, hence 1e-10 for the small angle.
  const double h = 0.05;
  const TetQuality q =
      tet_quality(Vec3(1, 0, h), Vec3(-1, 0, h), Vec3(0, 1, -h), Vec3(0, -1, -h));
  const double deg = 180.0 / std::numbers::pi;
  EXPECT_NEAR(q.max_dihedral_deg, 180.0 - 2.0 * std::atan(2.0 * h) * deg, 1e-11);
  EXPECT_NEAR(q.min_dihedral_deg, std::acos(1.0 / (1.0 + 4.0 * h * h)) * deg, 1e-10);
  // All corners lie on the sphere of radius R = sqrt(1 + h^2) about the origin; V = 4h/3 and each
  // face has area sqrt(1 + 4h^2), so r = h / sqrt(1 + 4h^2); sum(h_i^2) = 16 (1 + h^2).
  EXPECT_NEAR(q.radius_ratio, std::sqrt(1.0 + h * h) * std::sqrt(1.0 + 4.0 * h * h) / (3.0 * h),
              kClosedFormTolerance * q.radius_ratio);
  EXPECT_NEAR(q.mean_ratio, 0.75 * std::cbrt(16.0 * h * h) / (1.0 + h * h), kClosedFormTolerance);
}

class TetQualityInvariance : public ::testing::Test {
 protected:
  std::array<Vec3, 4> random_tet() {
    std::uniform_real_distribution<double> coordinate(-1.0, 1.0);
    std::array<Vec3, 4> p;
    do {
      for (Vec3& x : p) x = Vec3(coordinate(rng_), coordinate(rng_), coordinate(rng_));
    } while (quality_of(p).signed_volume < 0.05);
    return p;
  }
  std::mt19937 rng_{20240607};
};

void expect_same_shape(const TetQuality& a, const TetQuality& b, double relative_tolerance) {
  const auto near = [&](double x, double y) {
    EXPECT_NEAR(x, y, relative_tolerance * std::max(std::abs(x), std::abs(y)));
  };
  near(a.edge_ratio, b.edge_ratio);
  near(a.max_aspect_ratio_quotient, b.max_aspect_ratio_quotient);
  near(a.min_dihedral_deg, b.min_dihedral_deg);
  near(a.max_dihedral_deg, b.max_dihedral_deg);
  near(a.radius_ratio, b.radius_ratio);
  near(a.mean_ratio, b.mean_ratio);
  near(a.aspect_ratio, b.aspect_ratio);
}

TEST_F(TetQualityInvariance, ShapeMeasuresIgnoreScaleRotationAndTranslation) {
  const double scale = 3.7;
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(0.9, Vec3(1.0, -2.0, 0.5).normalized()).toRotationMatrix();
  const Vec3 shift(10.0, -4.0, 2.5);
  for (int trial = 0; trial < 20; ++trial) {
    const auto p = random_tet();
    std::array<Vec3, 4> moved;
    for (std::size_t i = 0; i < 4; ++i) moved[i] = scale * (rotation * p[i]) + shift;
    const TetQuality a = quality_of(p);
    const TetQuality b = quality_of(moved);
    // A translation by ~10 loses about log10(10 / edge) digits in the differences; 1e-11 covers it.
    expect_same_shape(a, b, 1e-11);
    EXPECT_NEAR(b.signed_volume, scale * scale * scale * a.signed_volume,
                1e-11 * std::abs(b.signed_volume));
    EXPECT_NEAR(b.max_edge, scale * a.max_edge, 1e-11 * b.max_edge);
  }
}

TEST_F(TetQualityInvariance, EvenPermutationsKeepEveryMeasure) {
  for (int trial = 0; trial < 20; ++trial) {
    const auto p = random_tet();
    const TetQuality a = quality_of(p);
    // (0 1 2 3) -> (1 2 0 3) and (2 3 0 1) are even: orientation and all values are kept.
    const TetQuality b = tet_quality(p[1], p[2], p[0], p[3]);
    const TetQuality c = tet_quality(p[2], p[3], p[0], p[1]);
    expect_same_shape(a, b, 1e-12);
    expect_same_shape(a, c, 1e-12);
    EXPECT_NEAR(a.signed_volume, b.signed_volume, 1e-14);
    EXPECT_NEAR(a.signed_volume, c.signed_volume, 1e-14);
  }
}

TEST_F(TetQualityInvariance, InversionFlipsOnlyTheSignedMeasures) {
  for (int trial = 0; trial < 20; ++trial) {
    const auto p = random_tet();
    const TetQuality a = quality_of(p);
    const TetQuality inverted = tet_quality(p[1], p[0], p[2], p[3]);
    EXPECT_NEAR(inverted.signed_volume, -a.signed_volume, 1e-14);
    EXPECT_NEAR(inverted.mean_ratio, -a.mean_ratio, 1e-12);
    EXPECT_LT(inverted.mean_ratio, 0.0);
    EXPECT_NEAR(inverted.radius_ratio, a.radius_ratio, 1e-12 * a.radius_ratio);
    EXPECT_NEAR(inverted.aspect_ratio, a.aspect_ratio, 1e-12 * a.aspect_ratio);
    EXPECT_NEAR(inverted.edge_ratio, a.edge_ratio, 1e-12 * a.edge_ratio);
    EXPECT_NEAR(inverted.min_dihedral_deg, a.min_dihedral_deg, 1e-10);
    EXPECT_NEAR(inverted.max_dihedral_deg, a.max_dihedral_deg, 1e-10);
  }
}

TEST(TetQualityDegenerate, FlatTetGivesDocumentedValues) {
  // Four corners of a unit square: zero volume, but every face has positive area.
  const TetQuality q = tet_quality(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0));
  expect_all_finite(q);
  EXPECT_EQ(q.signed_volume, 0.0);
  EXPECT_NEAR(q.edge_ratio, std::sqrt(2.0), kClosedFormTolerance);
  EXPECT_EQ(q.radius_ratio, kDegenerateRatio);
  EXPECT_EQ(q.aspect_ratio, kDegenerateRatio);
  EXPECT_EQ(q.mean_ratio, 0.0);
  EXPECT_NEAR(q.min_dihedral_deg, 0.0, 1e-12);
  EXPECT_NEAR(q.max_dihedral_deg, 180.0, 1e-12);
}

TEST(TetQualityDegenerate, CollinearFaceGivesZeroAnd180Degrees) {
  // Corners 0, 1, 2 on a line: face 3 has zero area and its normal is undefined.
  const TetQuality q = tet_quality(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(0, 1, 0));
  expect_all_finite(q);
  EXPECT_EQ(q.min_dihedral_deg, 0.0);
  EXPECT_EQ(q.max_dihedral_deg, 180.0);
  EXPECT_EQ(q.radius_ratio, kDegenerateRatio);
  EXPECT_EQ(q.mean_ratio, 0.0);
}

TEST(TetQualityDegenerate, CoincidentCornersGiveSentinelsNotNaN) {
  const Vec3 p(0.3, 0.2, 0.1);
  const TetQuality all_same = tet_quality(p, p, p, p);
  expect_all_finite(all_same);
  EXPECT_EQ(all_same.edge_ratio, kDegenerateRatio);
  EXPECT_EQ(all_same.max_aspect_ratio_quotient, 0.0);
  EXPECT_EQ(all_same.radius_ratio, kDegenerateRatio);
  EXPECT_EQ(all_same.aspect_ratio, kDegenerateRatio);
  EXPECT_EQ(all_same.mean_ratio, 0.0);
  EXPECT_EQ(all_same.min_dihedral_deg, 0.0);
  EXPECT_EQ(all_same.max_dihedral_deg, 180.0);

  const TetQuality two_same = tet_quality(p, p, Vec3(1, 0, 0), Vec3(0, 1, 0));
  expect_all_finite(two_same);
  EXPECT_EQ(two_same.edge_ratio, kDegenerateRatio);
  EXPECT_EQ(two_same.max_aspect_ratio_quotient, 0.0);
}

TEST(TetQualityDegenerate, NearlyFlatTetStaysFiniteAndOrdered) {
  // Heights down to 1e-15 of the edge length: ratios grow but stay finite and below the sentinel.
  for (double height : {1e-3, 1e-6, 1e-9, 1e-12, 1e-15}) {
    const TetQuality q =
        tet_quality(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0.3, 0.3, height));
    expect_all_finite(q);
    EXPECT_GT(q.radius_ratio, 0.1 / height);
    EXPECT_LE(q.radius_ratio, kDegenerateRatio);
    EXPECT_GT(q.mean_ratio, 0.0);
    // The apex is 0.3 from the nearest base edges: min angle ~ atan(height / 0.3) = 191 height deg.
    EXPECT_LT(q.min_dihedral_deg, 250.0 * height);
  }
}

}  // namespace
}  // namespace softcut::fem
