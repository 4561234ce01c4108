// Element-level properties of the corotational linear tet: rigid invariance, the rest stiffness
// null space, the patch test, and finite-difference checks of force and tangent.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include <cmath>
#include <random>
#include <stdexcept>

#include "softcut/fem/corotational_tet.h"
#include "softcut/fem/corotational_tet_batch.h"
#include "softcut/fem/polar_decomposition.h"
#include "softcut/fem/tet_rest_data.h"

namespace softcut::fem {
namespace {

const LameParameters kLame = lame_parameters(Material{.youngs_modulus = 1e4, .poisson_ratio = 0.45, .density = 1000});

std::array<Vec3, 4> reference_tet() {
  // A generic (not right-angled) positively oriented tet, edges of order 1.
  return {Vec3(0.1, -0.2, 0.05), Vec3(1.2, 0.1, -0.1), Vec3(0.3, 0.9, 0.2), Vec3(0.2, 0.3, 1.1)};
}

TetPositions as_columns(const std::array<Vec3, 4>& points) {
  TetPositions columns;
  for (int a = 0; a < 4; ++a) columns.col(a) = points[a];
  return columns;
}

Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
  return q.normalized().toRotationMatrix();
}

double relative_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / std::max(b.norm(), 1e-300);
}

TEST(Material, RejectsValuesOutsideTheirRangesAndNamesThem) {
  EXPECT_THROW(validate(Material{.youngs_modulus = 0.0}), std::invalid_argument);
  EXPECT_THROW(validate(Material{.poisson_ratio = 0.5}), std::invalid_argument);
  EXPECT_THROW(validate(Material{.poisson_ratio = -1.0}), std::invalid_argument);
  EXPECT_THROW(validate(Material{.density = -1.0}), std::invalid_argument);
  EXPECT_THROW(validate(Material{.youngs_modulus = std::nan("")}), std::invalid_argument);
  try {
    validate(Material{.poisson_ratio = 0.7});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("poisson_ratio"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("0.7"), std::string::npos) << error.what();
  }
}

TEST(Material, LameParametersMatchTheTextbookFormulas) {
  const LameParameters lame = lame_parameters(Material{.youngs_modulus = 2.6, .poisson_ratio = 0.3});
  EXPECT_DOUBLE_EQ(lame.mu, 1.0);                      // 2.6 / (2 * 1.3)
  EXPECT_DOUBLE_EQ(lame.lambda, 2.6 * 0.3 / (1.3 * 0.4));
}

TEST(TetRestData, VolumeGradientsAndDegenerateRejection) {
  const auto rest = compute_tet_rest_data(
      {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 3, 0), Vec3(0, 0, 4)}, kLame);
  EXPECT_DOUBLE_EQ(rest.volume, 4.0);
  // Shape functions: N1 = x/2, N2 = y/3, N3 = z/4, N0 = 1 - N1 - N2 - N3.
  EXPECT_NEAR((rest.shape_gradients().row(1) - Eigen::RowVector3d(0.5, 0, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR((rest.shape_gradients().row(3) - Eigen::RowVector3d(0, 0, 0.25)).norm(), 0, 1e-15);
  EXPECT_NEAR(rest.shape_gradients().colwise().sum().norm(), 0.0, 1e-15);

  EXPECT_THROW(compute_tet_rest_data({Vec3(0, 0, 0), Vec3(0, 1, 0), Vec3(1, 0, 0), Vec3(0, 0, 1)}, kLame),
               std::invalid_argument);  // inverted
  EXPECT_THROW(compute_tet_rest_data({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0)}, kLame),
               std::invalid_argument);  // flat
}

TEST(TetRestData, RestStiffnessIsSymmetricAndAnnihilatesTheSixRigidModes) {
  const std::array<Vec3, 4> points = reference_tet();
  const TetRestData rest = compute_tet_rest_data(points, kLame);
  const Matrix12 k0 = rest_stiffness_matrix(rest);
  EXPECT_LT((k0 - k0.transpose()).norm(), 1e-12 * k0.norm());

  Eigen::Matrix<double, 12, 6> rigid_modes;
  for (int a = 0; a < 4; ++a) {
    for (int k = 0; k < 3; ++k) {
      rigid_modes.block<3, 1>(3 * a, k) = Vec3::Unit(k);                        // translation
      rigid_modes.block<3, 1>(3 * a, 3 + k) = Vec3::Unit(k).cross(points[a]);  // infinitesimal rotation
    }
  }
  // Tolerance: a few ulps of |K0| |mode|, i.e. exact up to rounding.
  EXPECT_LT((k0 * rigid_modes).norm(), 1e-12 * k0.norm() * rigid_modes.norm());
  // Rank exactly 6: the other eigenvalues are well away from zero.
  const Eigen::SelfAdjointEigenSolver<Matrix12> eigen(k0);
  EXPECT_GT(eigen.eigenvalues()(6), 1e-3 * eigen.eigenvalues()(11));
}

TEST(SignedSvd, GivesAProperRotationForGeneralFlatAndInvertedGradients) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Matrix3d f;
    for (int i = 0; i < 9; ++i) f(i) = uniform(rng);
    if (trial % 3 == 1) f.col(2) = 0.3 * f.col(0) - 0.7 * f.col(1);  // flat: det F = 0
    if (trial % 3 == 2 && f.determinant() > 0) f.col(0) *= -1.0;    // inverted
    const SignedSvd svd = signed_svd(f);
    const Eigen::Matrix3d r = svd.rotation();
    EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
    EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_LT((svd.left * svd.singular_values.asDiagonal() * svd.right.transpose() - f).norm(), 1e-12);
    EXPECT_GE(svd.singular_values(1), std::abs(svd.singular_values(2)));
    // S = R^T F is symmetric.
    const Eigen::Matrix3d s = r.transpose() * f;
    EXPECT_LT((s - s.transpose()).norm(), 1e-12);
  }
}

class CorotationalTetModes : public ::testing::TestWithParam<StiffnessMode> {};

TEST_P(CorotationalTetModes, RigidMotionGivesZeroForceAndEnergy) {
  const std::array<Vec3, 4> points = reference_tet();
  const TetRestData rest = compute_tet_rest_data(points, kLame);
  std::mt19937 rng(11);
  // Scale of the forces a 10% strain would give, to make "zero" relative.
  TetPositions stretched = as_columns(points);
  stretched.row(0) *= 1.1;
  const double force_scale = corotational_tet_forces(rest, stretched).forces.norm();
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix3d rotation = random_rotation(rng);
    const Vec3 translation(1.5 * trial, -2.0, 0.5);
    TetPositions moved;
    for (int a = 0; a < 4; ++a) moved.col(a) = rotation * points[a] + translation;
    const CorotationalTetTangent result = corotational_tet_tangent(rest, moved, GetParam());
    EXPECT_LT(result.forces.norm(), 1e-10 * force_scale);
    EXPECT_LT(result.elastic_energy, 1e-20 * rest.lame.mu * rest.volume);
    EXPECT_LT((result.rotation - rotation).norm(), 1e-10);
    // At a rigid pose both modes reduce to R K0 R^T.
    Eigen::Matrix<double, 12, 12> rotation_blocks = Eigen::Matrix<double, 12, 12>::Zero();
    for (int a = 0; a < 4; ++a) rotation_blocks.block<3, 3>(3 * a, 3 * a) = rotation;
    const Matrix12 warped = rotation_blocks * rest_stiffness_matrix(rest) * rotation_blocks.transpose();
    EXPECT_LT(relative_difference(result.stiffness, warped), 1e-10);
  }
}

// Random deformed states: rigid motion composed with a random affine stretch of up to 30% and
// independent nodal noise of 10% of the edge length, so F is far from a rotation.
TetPositions random_deformed(const std::array<Vec3, 4>& points, std::mt19937& rng) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::Matrix3d stretch = Eigen::Matrix3d::Identity();
  for (int i = 0; i < 9; ++i) stretch(i) += 0.3 * uniform(rng);
  const Eigen::Matrix3d rotation = random_rotation(rng);
  TetPositions deformed;
  for (int a = 0; a < 4; ++a)
    deformed.col(a) = rotation * stretch * points[a] +
                      0.1 * Vec3(uniform(rng), uniform(rng), uniform(rng));
  return deformed;
}

// Central differences with step 1e-6 of the edge length: truncation ~1e-12 and rounding
// ~1e-16 / 1e-6 = 1e-10 relative, so 1e-6 relative is a safe yet sharp bound.
constexpr double kStep = 1e-6;
constexpr double kFiniteDifferenceTolerance = 1e-6;

TEST(CorotationalTet, ForceIsMinusTheEnergyGradient) {
  const std::array<Vec3, 4> points = reference_tet();
  const TetRestData rest = compute_tet_rest_data(points, kLame);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const TetPositions x = random_deformed(points, rng);
    const Vector12 force = corotational_tet_forces(rest, x).forces;
    Vector12 difference;
    for (int i = 0; i < 12; ++i) {
      TetPositions plus = x, minus = x;
      plus(i) += kStep;
      minus(i) -= kStep;
      difference(i) = -(corotational_tet_forces(rest, plus).elastic_energy -
                        corotational_tet_forces(rest, minus).elastic_energy) / (2 * kStep);
    }
    EXPECT_LT(relative_difference(force, difference), kFiniteDifferenceTolerance) << "trial " << trial;
  }
}

TEST(CorotationalTet, ExactTangentIsMinusTheForceJacobian) {
  const std::array<Vec3, 4> points = reference_tet();
  const TetRestData rest = compute_tet_rest_data(points, kLame);
  std::mt19937 rng(5);
  double warped_error = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    const TetPositions x = random_deformed(points, rng);
    const CorotationalTetTangent exact = corotational_tet_tangent(rest, x, StiffnessMode::exact_tangent);
    ASSERT_FALSE(exact.used_warped_fallback);
    Matrix12 difference;
    for (int i = 0; i < 12; ++i) {
      TetPositions plus = x, minus = x;
      plus(i) += kStep;
      minus(i) -= kStep;
      difference.col(i) = -(corotational_tet_forces(rest, plus).forces -
                            corotational_tet_forces(rest, minus).forces) / (2 * kStep);
    }
    EXPECT_LT(relative_difference(exact.stiffness, difference), kFiniteDifferenceTolerance)
        << "trial " << trial;
    EXPECT_LT((exact.stiffness - exact.stiffness.transpose()).norm(), 1e-12 * exact.stiffness.norm());
    warped_error = std::max(warped_error,
        relative_difference(corotational_tet_tangent(rest, x, StiffnessMode::warped).stiffness, difference));
  }
  // The warped stiffness is only an approximation away from rest: the check above is sharp.
  EXPECT_GT(warped_error, 1e-2);
}

// The kernel's fast rotation (Newton-Schulz or Higham's iteration, non-inverted well-shaped F) is
// the rotation of the signed SVD, to rounding (1e-12), on the random deformed states.
TEST(CorotationalTet, FastRotationEqualsTheSignedSvdRotation) {
  const std::array<Vec3, 4> points = reference_tet();
  const TetRestData rest = compute_tet_rest_data(points, kLame);
  std::mt19937 rng(13);
  for (int trial = 0; trial < 100; ++trial) {
    const TetPositions x = random_deformed(points, rng);
    const Eigen::Matrix3d f = deformation_gradient(rest, x);
    const Eigen::Matrix3d kernel_rotation = corotational_tet_forces(rest, x).rotation;
    EXPECT_LT((kernel_rotation - signed_svd(f).rotation()).norm(), 1e-12) << "trial " << trial;
  }
}

// The fast rotation has two iterations (Newton-Schulz near a rotation, |F^T F - I|_F <= 1/2;
// Higham's scaled Newton farther out) and the SVD for flat or inverted F. Across strain levels
// that land in each, the rotation equals the signed SVD's to 1e-12: both iterations stop when
// their own error estimate is below 5e-13, so 1e-12 is the bound they promise, with room for
// the SVD's rounding.
TEST(CorotationalTet, RotationEqualsTheSignedSvdRotationAtEveryStrainLevel) {
  const std::array<Vec3, 4> points = reference_tet();
  const TetRestData rest = compute_tet_rest_data(points, kLame);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (double strain : {1e-8, 1e-3, 0.05, 0.2, 0.4, 0.8}) {
    for (int trial = 0; trial < 50; ++trial) {
      Eigen::Matrix3d stretch = Eigen::Matrix3d::Identity();
      for (int i = 0; i < 9; ++i) stretch(i) += strain * uniform(rng);
      const Eigen::Matrix3d rotation = random_rotation(rng);
      TetPositions x;
      for (int a = 0; a < 4; ++a) x.col(a) = rotation * stretch * points[a];
      const Eigen::Matrix3d f = deformation_gradient(rest, x);
      EXPECT_LT((corotational_tet_forces(rest, x).rotation - signed_svd(f).rotation()).norm(), 1e-12)
          << "strain " << strain << ", trial " << trial;
    }
  }
}

TEST(CorotationalTet, InvertedElementGetsAProperRotationAndARestoringForce) {
  const std::array<Vec3, 4> points = reference_tet();
  const TetRestData rest = compute_tet_rest_data(points, kLame);
  // Push node 3 through the opposite face: reflect it across the plane of nodes 0, 1, 2.
  TetPositions inverted = as_columns(points);
  const Vec3 normal = (points[1] - points[0]).cross(points[2] - points[0]).normalized();
  const Vec3 node3 = points[3] - 2.0 * normal.dot(points[3] - points[0]) * normal;
  inverted.col(3) = node3;
  const CorotationalTetTangent result = corotational_tet_tangent(rest, inverted, StiffnessMode::exact_tangent);
  EXPECT_LT(result.deformation_determinant, 0.0);
  EXPECT_NEAR(result.rotation.determinant(), 1.0, 1e-12);
  EXPECT_TRUE(result.forces.allFinite());
  EXPECT_TRUE(result.stiffness.allFinite());
  // The force on node 3 pushes it back towards the side it came from (+normal).
  EXPECT_GT(result.forces.segment<3>(9).dot(normal), 0.0);
}

TEST(CorotationalTet, FlatAndCollapsedElementsStayFinite) {
  const std::array<Vec3, 4> points = reference_tet();
  const TetRestData rest = compute_tet_rest_data(points, kLame);
  TetPositions flat = as_columns(points);
  flat.row(2).setZero();  // squashed into the plane z = 0
  TetPositions line = flat;
  line.row(1).setZero();  // collapsed onto the x axis: sigma2 = sigma3 = 0, dR/dF undefined
  TetPositions point = TetPositions::Zero();
  for (const TetPositions& x : {flat, line, point}) {
    for (StiffnessMode mode : {StiffnessMode::warped, StiffnessMode::exact_tangent}) {
      const CorotationalTetTangent result = corotational_tet_tangent(rest, x, mode);
      EXPECT_TRUE(result.forces.allFinite());
      EXPECT_TRUE(result.stiffness.allFinite());
      EXPECT_NEAR(result.rotation.determinant(), 1.0, 1e-12);
    }
  }
  EXPECT_TRUE(corotational_tet_tangent(rest, line, StiffnessMode::exact_tangent).used_warped_fallback);
  EXPECT_FALSE(corotational_tet_tangent(rest, flat, StiffnessMode::exact_tangent).used_warped_fallback);
}

// The batched kernel equals the scalar kernel on every lane. Each batch mixes lanes of five kinds:
// near a rotation (Newton-Schulz, strains 1e-6 to 0.06) and far from it (stretches 1.9 / 0.45:
// Higham's iteration), both in the batch; inverted and flat (signed SVD in the scalar kernel),
// and collapsed to a line (SVD and the warped fallback of the exact tangent); batch sizes 1 to
// kTetBatchWidth cover the tail of a tet list that is not a multiple of the width, and both
// vector widths (two halves of 4 lanes: AVX2 / SSE2; 8: AVX-512, where the CPU has it) are
// checked. Batch lanes run the scalar
// kernel's iterations with the same stopping rules, in a different operation order, so they differ
// by rounding only: 1e-12 relative to each quantity's scale. For the stiffness that is its norm;
// rotation and determinant are of order 1 (absolute). Forces and energy are small differences of
// large terms near rest (P = 2 mu (F - R) + ...), so their rounding is relative to the terms
// before the cancellation: V (2 mu + 3 lambda) |F| |grad N| for forces and V mu |F|^2 for the
// energy (at strain 1e-6 that is 1e6 times the force itself). Lanes the batch hands over must be
// bitwise the scalar result.
void expect_batch_equals_scalar(StiffnessMode mode);

TEST_P(CorotationalTetModes, BatchedKernelEqualsTheScalarKernelOnEveryLane) {
  for (int width : {4, 8}) {
    if (width == 8 && tet_batch_vector_width() != 8) continue;  // no AVX-512 here
    SCOPED_TRACE(::testing::Message() << width << " lanes per vector");
    set_tet_batch_vector_width(width);
    expect_batch_equals_scalar(GetParam());
  }
  set_tet_batch_vector_width(0);
}

TEST(CorotationalTetBatch, RejectsVectorWidthsItDoesNotHave) {
  EXPECT_THROW(set_tet_batch_vector_width(2), std::invalid_argument);
  EXPECT_THROW(set_tet_batch_vector_width(16), std::invalid_argument);
}

void expect_batch_equals_scalar(StiffnessMode mode) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const std::array<Vec3, 4> points = reference_tet();
  enum class Kind { near_rotation, far_from_rotation, inverted, flat, line };
  constexpr std::array<Kind, 5> kKinds{Kind::near_rotation, Kind::far_from_rotation, Kind::inverted, Kind::flat,
                                       Kind::line};
  constexpr std::array<double, 4> kNearStrains{1e-6, 1e-3, 0.02, 0.06};
  int batch_lanes = 0, scalar_lanes = 0;
  for (int trial = 0; trial < 60; ++trial) {
    TetBatchInput input;
    input.size = 1 + trial % kTetBatchWidth;
    std::array<TetRestData, kTetBatchWidth> rest;
    std::array<Kind, kTetBatchWidth> kinds{};
    for (int l = 0; l < input.size; ++l) {
      // A different rest tet per lane (and materials), so lanes cannot be confused.
      std::array<Vec3, 4> lane_points = points;
      for (Vec3& p : lane_points) p += 0.05 * Vec3(uniform(rng), uniform(rng), uniform(rng));
      rest[l] = compute_tet_rest_data(lane_points, LameParameters{.mu = kLame.mu * (1.0 + 0.5 * l),
                                                                  .lambda = kLame.lambda * (1.0 - 0.1 * l)});
      input.rest[l] = &rest[l];
      const Kind kind = kinds[l] = kKinds[static_cast<std::size_t>(trial + 3 * l) % kKinds.size()];
      const double strain = kind == Kind::near_rotation ? kNearStrains[static_cast<std::size_t>(trial) % 4] : 0.7;
      Eigen::Matrix3d stretch = Eigen::Matrix3d::Identity();
      for (int i = 0; i < 9; ++i) stretch(i) += strain * uniform(rng);
      if (kind == Kind::far_from_rotation) stretch = Eigen::Vector3d(1.9, 1.0, 0.45).asDiagonal();
      const Eigen::Matrix3d rotation = random_rotation(rng);
      const Vec3 translation(uniform(rng), uniform(rng), uniform(rng));
      TetPositions x;
      for (int a = 0; a < 4; ++a) x.col(a) = lane_points[a];
      if (kind == Kind::inverted) x.col(3) = x.col(0) - 0.5 * (x.col(3) - x.col(0));
      if (kind == Kind::flat) x.row(2).setConstant(0.3);
      if (kind == Kind::line) x.bottomRows(2).setZero();
      for (int a = 0; a < 4; ++a) x.col(a) = rotation * stretch * x.col(a) + translation;
      input.positions[l] = x;
    }
    CorotationalTetBatch tangent_batch, forces_batch;
    corotational_tet_tangent_batch(input, mode, ElementModel::corotational, tangent_batch);
    corotational_tet_forces_batch(input, ElementModel::corotational, forces_batch);
    for (int l = 0; l < input.size; ++l) {
      SCOPED_TRACE(::testing::Message() << "trial " << trial << ", lane " << l << ", kind "
                                        << static_cast<int>(kinds[l]));
      const CorotationalTetTangent expected = corotational_tet_tangent(rest[l], input.positions[l], mode);
      const CorotationalTetTangent batched = tangent_batch.lane(l);
      // Well-shaped lanes are the batch's; inverted, flat and collapsed ones the scalar kernel's.
      const bool well_shaped = kinds[l] == Kind::near_rotation || kinds[l] == Kind::far_from_rotation;
      EXPECT_EQ(tangent_batch.used_scalar_kernel[l], !well_shaped);
      EXPECT_EQ(forces_batch.used_scalar_kernel[l], !well_shaped);
      (tangent_batch.used_scalar_kernel[l] ? scalar_lanes : batch_lanes) += 1;
      if (kinds[l] == Kind::line && mode == StiffnessMode::exact_tangent) {
        EXPECT_TRUE(batched.used_warped_fallback);
      }
      EXPECT_EQ(batched.used_warped_fallback, expected.used_warped_fallback);
      const double energy_scale =
          rest[l].volume * rest[l].lame.mu * deformation_gradient(rest[l], input.positions[l]).squaredNorm();
      EXPECT_LT((batched.rotation - expected.rotation).norm(), 1e-12);
      const double force_scale = rest[l].volume * (2.0 * rest[l].lame.mu + 3.0 * rest[l].lame.lambda) *
                                 deformation_gradient(rest[l], input.positions[l]).norm() *
                                 rest[l].shape_gradients().norm();
      EXPECT_LT((batched.forces - expected.forces).norm(), 1e-12 * force_scale);
      EXPECT_LT(relative_difference(batched.stiffness, expected.stiffness), 1e-12);
      EXPECT_NEAR(batched.elastic_energy, expected.elastic_energy, 1e-12 * energy_scale);
      EXPECT_NEAR(batched.deformation_determinant, expected.deformation_determinant, 1e-12);
      if (tangent_batch.used_scalar_kernel[l]) {
        EXPECT_EQ(batched.forces, expected.forces);
        EXPECT_EQ(batched.stiffness, expected.stiffness);
      }
      // The forces-only batch gives bitwise the same forces, rotation and energy.
      const CorotationalTetTangent forces_only = forces_batch.lane(l);
      EXPECT_EQ(forces_only.forces, batched.forces);
      EXPECT_EQ(forces_only.rotation, batched.rotation);
      EXPECT_EQ(forces_only.elastic_energy, batched.elastic_energy);
      // The batch's K is exactly symmetric (its lower blocks are copies); the scalar one is to rounding.
      if (!tangent_batch.used_scalar_kernel[l]) {
        EXPECT_EQ(batched.stiffness, batched.stiffness.transpose().eval());
      }
    }
  }
  EXPECT_GE(batch_lanes, 55);
  EXPECT_GE(scalar_lanes, 85);
}

TEST(CorotationalTetBatch, ARunOfOneLaneEqualsTheSameLaneInAFullBatchAndBadSizesThrow) {
  // A lane's result does not depend on its neighbours or its position (threaded assembly relies
  // on it to stay bitwise equal to serial): tet k alone equals tet k in a batch of four.
  std::mt19937 rng(29);
  const std::array<Vec3, 4> points = reference_tet();
  const TetRestData rest = compute_tet_rest_data(points, kLame);
  TetBatchInput full;
  full.size = kTetBatchWidth;
  for (int l = 0; l < kTetBatchWidth; ++l) {
    full.rest[l] = &rest;
    full.positions[l] = random_deformed(points, rng);
  }
  CorotationalTetBatch full_result;
  corotational_tet_tangent_batch(full, StiffnessMode::exact_tangent, ElementModel::corotational, full_result);
  for (int l = 0; l < kTetBatchWidth; ++l) {
    TetBatchInput single;
    single.size = 1;
    single.rest[0] = &rest;
    single.positions[0] = full.positions[l];
    CorotationalTetBatch single_result;
    corotational_tet_tangent_batch(single, StiffnessMode::exact_tangent, ElementModel::corotational, single_result);
    EXPECT_EQ(single_result.lane(0).stiffness, full_result.lane(l).stiffness) << "lane " << l;
    EXPECT_EQ(single_result.lane(0).forces, full_result.lane(l).forces) << "lane " << l;
  }
  TetBatchInput empty;
  CorotationalTetBatch out;
  EXPECT_THROW(corotational_tet_forces_batch(empty, ElementModel::corotational, out), std::invalid_argument);
  full.size = kTetBatchWidth + 1;
  EXPECT_THROW(corotational_tet_tangent_batch(full, StiffnessMode::warped, ElementModel::corotational, out),
               std::invalid_argument);
  full.size = 2;
  full.rest[1] = nullptr;
  EXPECT_THROW(corotational_tet_forces_batch(full, ElementModel::corotational, out), std::invalid_argument);
}

// ElementModel::linear goes through the scalar kernel lane by lane.
TEST(CorotationalTetBatch, LinearModelLanesAreTheScalarKernels) {
  std::mt19937 rng(31);
  const std::array<Vec3, 4> points = reference_tet();
  const TetRestData rest = compute_tet_rest_data(points, kLame);
  TetBatchInput input;
  input.size = 3;
  for (int l = 0; l < input.size; ++l) {
    input.rest[l] = &rest;
    input.positions[l] = random_deformed(points, rng);
  }
  CorotationalTetBatch out;
  corotational_tet_tangent_batch(input, StiffnessMode::exact_tangent, ElementModel::linear, out);
  for (int l = 0; l < input.size; ++l) {
    const CorotationalTetTangent expected =
        corotational_tet_tangent(rest, input.positions[l], StiffnessMode::exact_tangent, ElementModel::linear);
    EXPECT_TRUE(out.used_scalar_kernel[l]);
    EXPECT_EQ(out.lane(l).stiffness, expected.stiffness);
    EXPECT_EQ(out.lane(l).forces, expected.forces);
  }
}

INSTANTIATE_TEST_SUITE_P(BothModes, CorotationalTetModes,
                         ::testing::Values(StiffnessMode::warped, StiffnessMode::exact_tangent));

}  // namespace
}  // namespace softcut::fem
