#include "softcut/fem/corotational_tet.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "softcut/fem/polar_decomposition.h"
#include "corotational_tet_limits.h"

// Exact tangent, derived here (index-free; g_a = grad N_a, h_a = R g_a, W = R^T dR skew).
//
// dE/dx_a = V P g_a, so the Hessian block (a, b) applied to a unit direction e_d is V dP g_a with
// dF = e_d g_b^T. Differentiating P = 2 mu (F - R) + lambda (tr S - 3) R, and using
// tr(dR^T F) = tr(W^T S) = 0 (W skew, S symmetric):
//   dP = 2 mu dF + lambda tr(R^T dF) R + c dR,          c = lambda (tr S - 3) - 2 mu.
// dR from F = R S: R^T dF = W S + dS, whose skew part gives W S + S W = R^T dF - dF^T R. For
// symmetric S, [w]x S + S [w]x = [(tr S I - S) w]x, so with G = tr S I - S and, for
// dF = e_d g_b^T, R^T dF - dF^T R = [g_b x R^T e_d]x:
//   w = G^-1 (g_b x R^T e_d).
// Rotating everything to the world frame (R (u x v) = R u x R v, R G^-1 R^T = Gw^-1 with
// Gw = tr S I - U diag(sigma) U^T = U diag(s2+s3, s1+s3, s1+s2) U^T) gives, with
// [a]x [b]x = b a^T - (a . b) I folded into the 2 mu dF term,
//   K_ab = V (lambda h_a h_b^T + 2 mu (g_a . g_b) I - c [h_a]x Gw^-1 [h_b]x).
// At rest (R = I, S = I): c = -2 mu, Gw^-1 = I / 2, and K_ab reduces to K0_ab. Gw is singular when
// two signed singular values sum to zero (sigma3 = -sigma2: inverted, or collapsed to a line);
// there dR/dF does not exist, and we fall back to the warped stiffness.
//
// Warped blocks: R K0_ab R^T = V (lambda h_a h_b^T + mu h_b h_a^T + mu (g_a . g_b) I), and with
// h_b h_a^T = [h_a]x [h_b]x + (h_a . h_b) I and h_a . h_b = g_a . g_b:
//   R K0_ab R^T = V (lambda h_a h_b^T + 2 mu (g_a . g_b) I - mu [h_a]x [h_b]x).
// Both modes are therefore one formula, with H the 12 x 3 stack of the [h_a]x and [h]x^T = -[h]x:
//   K = V (lambda h h^T + 2 mu (g_a . g_b) I (blocks) + H W H^T),
//   W = c Gw^-1 (exact tangent),  W = -mu I (warped; also the exact tangent at rest).

namespace softcut::fem {
namespace {

// Relative size of the smallest pair sum s_i + s_j (against s1 + s2) below which dR/dF is treated
// as singular. 1e-8 keeps Gw^-1 below ~1e8 / |F|, far from overflow, and is far below any pair sum
// a meshed element reaches unless it is collapsing.
constexpr double kSingularPairSumTolerance = 1e-8;

// The fast path (an iteration) is taken when det F > kFastPathDeterminant |F|_F^3 / 3^1.5, i.e.
// the element is not inverted and not close to flat; otherwise the signed SVD decides.
using corotational_limits::kFastPathDeterminant;

struct ElementKinematics {
  Eigen::Matrix3d deformation_gradient;
  double determinant = 1.0;  // det F
  Eigen::Matrix3d rotation;  // R, det R = 1
  Eigen::Matrix3d stretch;   // S = R^T F, symmetric (sym F for the linear model)
  bool linear = false;       // ElementModel::linear: R = I
  // Only when the SVD path was taken (inverted or nearly flat elements).
  bool has_svd = false;
  SignedSvd svd;
};

// Cofactor matrix of a 3 x 3 matrix from the cross products of its columns:
// cof X = [x1 x x2, x2 x x0, x0 x x1] = det X * X^-T, and det X = x0 . (x1 x x2).
Eigen::Matrix3d cofactor_matrix(const Eigen::Matrix3d& x) {
  Eigen::Matrix3d cofactors;
  cofactors.col(0) = x.col(1).cross(x.col(2));
  cofactors.col(1) = x.col(2).cross(x.col(0));
  cofactors.col(2) = x.col(0).cross(x.col(1));
  return cofactors;
}

// Rotation of the polar decomposition of F for a well-shaped, non-inverted F by Higham's scaled
// Newton iteration X <- (g X + X^-T / g) / 2, g = (|X^-1|_F / |X|_F)^(1/2) (Higham, "Computing
// the polar decomposition - with applications", SIAM J. Sci. Stat. Comput. 7(4), 1986). It
// converges quadratically to the orthogonal polar factor, a rotation since det F > 0: each
// singular value goes s -> (s + 1/s) / 2, so an error d becomes d^2 / 2. The change of an
// iteration is about the error of the iterate it started from, so once a change is below 1e-6
// the new iterate is within 5e-13 of R (relative) and the iteration stops there: near a rotation,
// the usual case, that is 2-3 iterations (strain 4 %: errors 4e-2, 8e-4, 3e-7, then 5e-14).
// The scaling only speeds up iterates far from orthogonal (Higham stops it once the change is
// small); near R it is 1 to rounding and is skipped, which saves the two square roots that
// dominate an iteration's latency. Returns false if it did not converge.
bool higham_rotation(const Eigen::Matrix3d& f, Eigen::Matrix3d& rotation) {
  // Squared Frobenius change (1e-6)^2 after which the new iterate is within 5e-13 of R.
  constexpr double kConvergedSquaredChange = corotational_limits::kHighamConverged;
  // Squared change (1e-2)^2 below which the scaling is left out.
  constexpr double kUnscaledSquaredChange = corotational_limits::kHighamUnscaledChange;
  Eigen::Matrix3d x = f;
  bool scaled = true;
  for (int iteration = 0; iteration < corotational_limits::kHighamMaxIterations; ++iteration) {
    const Eigen::Matrix3d cofactors = cofactor_matrix(x);
    const double determinant = x.col(0).dot(cofactors.col(0));
    if (!(determinant > 0.0)) return false;
    const double inverse_determinant = 1.0 / determinant;  // X^-T = cof X / det X
    const double scale =
        scaled ? std::sqrt(std::sqrt(cofactors.squaredNorm() * inverse_determinant * inverse_determinant /
                                     x.squaredNorm()))
               : 1.0;
    const Eigen::Matrix3d next = (0.5 * scale) * x + (0.5 * inverse_determinant / scale) * cofactors;
    const double change = (next - x).squaredNorm();
    x = next;
    if (change <= kConvergedSquaredChange) {
      rotation = x;
      return true;
    }
    scaled = iteration < corotational_limits::kHighamScaledIterations && change > kUnscaledSquaredChange;
  }
  return false;
}

// The same rotation for F near a rotation (the common case), by the inverse-free Newton-Schulz
// iteration X <- X (3 I - X^T X) / 2 = X (I - E / 2), E = X^T X - I (Higham, "Functions of
// Matrices", SIAM 2008, sec. 8.3). Each singular value goes s -> s (3 - s^2) / 2, so an error
// d = s - 1 becomes about -3 d^2 / 2, and E, about 2 d, is the convergence test for free. It needs
// only two 3 x 3 products per iteration (no division, no square root), about a third of the
// latency of a Newton step. It converges for singular values in (0, sqrt 3); it is used only
// when |E|_F <= 1/2 (strains up to about 20 %) and hands anything farther to Higham's iteration.
// Stops after the update made with |E|_F <= 1e-6 (error then about 4e-13).
bool newton_schulz_rotation(const Eigen::Matrix3d& f, Eigen::Matrix3d& rotation) {
  constexpr double kLargestSquaredOrthogonalityError = corotational_limits::kNewtonSchulzLargestSquaredError;
  constexpr double kConvergedSquaredOrthogonalityError = corotational_limits::kNewtonSchulzConverged;
  Eigen::Matrix3d x = f;
  for (int iteration = 0; iteration < corotational_limits::kNewtonSchulzMaxIterations; ++iteration) {
    Eigen::Matrix3d orthogonality_error = x.transpose().lazyProduct(x);
    orthogonality_error.diagonal().array() -= 1.0;
    const double squared_error = orthogonality_error.squaredNorm();
    if (!(squared_error <= kLargestSquaredOrthogonalityError)) return false;
    const Eigen::Matrix3d correction = x.lazyProduct(orthogonality_error);  // not aliased with x
    x -= 0.5 * correction;
    if (squared_error <= kConvergedSquaredOrthogonalityError) {
      rotation = x;
      return true;
    }
  }
  return false;
}

ElementKinematics kinematics(const TetRestData& rest, const TetPositions& positions,
                             ElementModel model) {
  ElementKinematics result;
  const Eigen::Matrix3d& f = result.deformation_gradient = deformation_gradient(rest, positions);
  result.determinant = f.determinant();
  if (model == ElementModel::linear) {
    result.linear = true;
    result.rotation.setIdentity();
    result.stretch = 0.5 * (f + f.transpose());
    return result;
  }
  const double norm = f.norm();
  const bool fast = result.determinant > kFastPathDeterminant * norm * norm * norm / (3.0 * std::sqrt(3.0)) &&
                    (newton_schulz_rotation(f, result.rotation) || higham_rotation(f, result.rotation));
  if (!fast) {
    result.has_svd = true;
    result.svd = signed_svd(f);
    result.rotation = result.svd.rotation();
  }
  const Eigen::Matrix3d stretch = result.rotation.transpose() * f;
  result.stretch = 0.5 * (stretch + stretch.transpose());
  return result;
}

void fill_forces(const TetRestData& rest, const ElementKinematics& element,
                 CorotationalTetForces& out) {
  const double mu = rest.lame.mu;
  const double lambda = rest.lame.lambda;
  const Eigen::Matrix3d strain = element.stretch - Eigen::Matrix3d::Identity();
  const double trace_strain = strain.trace();
  const Eigen::Matrix3d& rotation = element.rotation;
  // Corotational: P = 2 mu (F - R) + lambda tr(S - I) R, with F - R = R (S - I). Linear (R = I):
  // the small-strain stress 2 mu (sym F - I) + lambda tr(sym F - I) I, i.e. F replaced by sym F.
  const Eigen::Matrix3d& f = element.linear ? element.stretch : element.deformation_gradient;
  const Eigen::Matrix3d stress = 2.0 * mu * (f - rotation) + lambda * trace_strain * rotation;

  out.rotation = rotation;
  out.elastic_energy = rest.volume * (mu * strain.squaredNorm() + 0.5 * lambda * trace_strain * trace_strain);
  out.deformation_determinant = element.determinant;
  // f_a = -V P g_a.
  const Eigen::Matrix<double, 3, 4> nodal =
      -rest.volume * stress * rest.shape_gradients().transpose();
  out.forces = Eigen::Map<const Vector12>(nodal.data());
}

}  // namespace

Eigen::Matrix3d deformation_gradient(const TetRestData& rest, const TetPositions& positions) {
  Eigen::Matrix3d current_shape;
  current_shape.col(0) = positions.col(1) - positions.col(0);
  current_shape.col(1) = positions.col(2) - positions.col(0);
  current_shape.col(2) = positions.col(3) - positions.col(0);
  return current_shape * rest.rest_shape_inverse;
}

CorotationalTetForces corotational_tet_forces(const TetRestData& rest,
                                              const TetPositions& positions, ElementModel model) {
  CorotationalTetForces out;
  fill_forces(rest, kinematics(rest, positions, model), out);
  return out;
}

CorotationalTetTangent corotational_tet_tangent(const TetRestData& rest,
                                                const TetPositions& positions, StiffnessMode mode,
                                                ElementModel model) {
  const ElementKinematics element = kinematics(rest, positions, model);
  CorotationalTetTangent out;
  fill_forces(rest, element, out);

  const double mu = rest.lame.mu;
  const double lambda = rest.lame.lambda;
  const double volume = rest.volume;
  // Rotated shape gradients h_a = R g_a, as columns.
  const Eigen::Matrix<double, 4, 3> gradients = rest.shape_gradients();
  const Eigen::Matrix<double, 3, 4> rotated_gradients = element.rotation * gradients.transpose();

  // The middle matrix W of the H W H^T term (see the top of this file): c Gw^-1 for the exact
  // tangent, -mu I for the warped stiffness (and wherever dR/dF does not exist).
  Eigen::Matrix3d middle = -mu * Eigen::Matrix3d::Identity();
  if (mode == StiffnessMode::exact_tangent && model == ElementModel::corotational) {
    const double c = lambda * (element.stretch.trace() - 3.0) - 2.0 * mu;
    if (element.has_svd) {
      const Eigen::Vector3d& s = element.svd.singular_values;
      const Eigen::Vector3d pair_sums(s(1) + s(2), s(0) + s(2), s(0) + s(1));
      const double scale = std::max(s(0) + s(1), 1e-300);
      if (pair_sums.minCoeff() <= kSingularPairSumTolerance * scale) {
        out.used_warped_fallback = true;
      } else {
        const Eigen::Matrix3d& u = element.svd.left;
        middle = c * u * pair_sums.cwiseInverse().asDiagonal() * u.transpose();
      }
    } else {
      // Fast path (all singular values well above zero): Gw = tr S I - R S R^T, SPD, with
      // R S R^T = F R^T (one product instead of two), and G^-1 = cof G / det G.
      Eigen::Matrix3d world_stretch = element.deformation_gradient * element.rotation.transpose();
      world_stretch = 0.5 * (world_stretch + world_stretch.transpose());
      const Eigen::Matrix3d g = element.stretch.trace() * Eigen::Matrix3d::Identity() - world_stretch;
      const Eigen::Matrix3d cofactors = cofactor_matrix(g);
      middle = (c / g.col(0).dot(cofactors.col(0))) * cofactors;
    }
  }

  // K = V (lambda h h^T + 2 mu (G G^T) (x) I3 + H W H^T), h the stacked h_a, H the stacked [h_a]x.
  // Whole 12 x 12 products rather than 10 blocks: fixed-size products vectorise (lazyProduct: a
  // rank-3 update is cheaper coefficient by coefficient than through Eigen's blocked GEMM).
  const Eigen::Map<const Vector12> stacked_gradients(rotated_gradients.data());
  Eigen::Matrix<double, 12, 3> stacked_cross;
  for (int a = 0; a < 4; ++a) {
    const Eigen::Vector3d h = rotated_gradients.col(a);
    stacked_cross.block<3, 3>(3 * a, 0) << 0.0, -h.z(), h.y(), h.z(), 0.0, -h.x(), -h.y(), h.x(), 0.0;
  }
  const Eigen::Matrix<double, 12, 3> weighted_cross = (volume * stacked_cross) * middle;
  out.stiffness.noalias() = (lambda * volume) * stacked_gradients * stacked_gradients.transpose();
  out.stiffness.noalias() += weighted_cross.lazyProduct(stacked_cross.transpose());
  const Eigen::Matrix4d gradient_dots = gradients * gradients.transpose();
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b)
      out.stiffness.block<3, 3>(3 * a, 3 * b).diagonal().array() += 2.0 * mu * volume * gradient_dots(a, b);
  return out;
}

}  // namespace softcut::fem
