#include "softcut/fem/corotational_tet.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "softcut/fem/polar_decomposition.h"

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
// Warped blocks: R K0_ab R^T = V (lambda h_a h_b^T + mu h_b h_a^T + mu (g_a . g_b) I).

namespace softcut::fem {
namespace {

// Relative size of the smallest pair sum s_i + s_j (against s1 + s2) below which dR/dF is treated
// as singular. 1e-8 keeps Gw^-1 below ~1e8 / |F|, far from overflow, and is far below any pair sum
// a meshed element reaches unless it is collapsing.
constexpr double kSingularPairSumTolerance = 1e-8;

// The fast path (Higham's iteration) is taken when det F > kFastPathDeterminant |F|_F^3 / 3^1.5,
// i.e. the element is not inverted and not close to flat; otherwise the signed SVD decides.
constexpr double kFastPathDeterminant = 1e-3;

struct ElementKinematics {
  Eigen::Matrix3d deformation_gradient;
  Eigen::Matrix3d rotation;  // R, det R = 1
  Eigen::Matrix3d stretch;   // S = R^T F, symmetric (sym F for the linear model)
  bool linear = false;       // ElementModel::linear: R = I
  // Only when the SVD path was taken (inverted or nearly flat elements).
  bool has_svd = false;
  SignedSvd svd;
};

// Rotation of the polar decomposition of F for a well-shaped, non-inverted F by Higham's scaled
// Newton iteration X <- (g X + X^-T / g) / 2, g = (|X^-1|_F / |X|_F)^(1/2) (Higham, "Computing
// the polar decomposition - with applications", SIAM J. Sci. Stat. Comput. 7(4), 1986). It
// converges quadratically to the orthogonal polar factor, a rotation since det F > 0; near a
// rotation (the usual case) 2-4 iterations reach rounding. Returns false if it did not converge.
bool higham_rotation(const Eigen::Matrix3d& f, Eigen::Matrix3d& rotation) {
  Eigen::Matrix3d x = f;
  double previous_change = INFINITY;
  for (int iteration = 0; iteration < 30; ++iteration) {
    const Eigen::Matrix3d inverse_transpose = x.inverse().transpose();
    const double scale = iteration < 6 ? std::sqrt(std::sqrt(inverse_transpose.squaredNorm() / x.squaredNorm())) : 1.0;
    const Eigen::Matrix3d next = 0.5 * (scale * x + inverse_transpose / scale);
    const double change = (next - x).squaredNorm();
    x = next;
    // Quadratic convergence: after a change below 1e-8 (squared 1e-16) the next is at rounding.
    if (change <= 1e-30 || previous_change <= 1e-16) {
      rotation = x;
      return true;
    }
    previous_change = change;
  }
  return false;
}

ElementKinematics kinematics(const TetRestData& rest, const TetPositions& positions,
                             ElementModel model) {
  ElementKinematics result;
  const Eigen::Matrix3d& f = result.deformation_gradient = deformation_gradient(rest, positions);
  if (model == ElementModel::linear) {
    result.linear = true;
    result.rotation.setIdentity();
    result.stretch = 0.5 * (f + f.transpose());
    return result;
  }
  const double norm = f.norm();
  const bool fast = f.determinant() > kFastPathDeterminant * norm * norm * norm / (3.0 * std::sqrt(3.0)) &&
                    higham_rotation(f, result.rotation);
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
  out.deformation_determinant = element.deformation_gradient.determinant();
  // f_a = -V P g_a.
  const Eigen::Matrix<double, 3, 4> nodal =
      -rest.volume * stress * rest.shape_gradients.transpose();
  out.forces = Eigen::Map<const Vector12>(nodal.data());
}

Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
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
  const Eigen::Matrix<double, 3, 4> rotated_gradients =
      element.rotation * rest.shape_gradients.transpose();
  const Eigen::Matrix4d gradient_dots = rest.shape_gradients * rest.shape_gradients.transpose();

  bool exact = mode == StiffnessMode::exact_tangent && model == ElementModel::corotational;
  Eigen::Matrix3d weighted_inverse_g = Eigen::Matrix3d::Zero();  // c Gw^-1
  if (exact) {
    const double c = lambda * (element.stretch.trace() - 3.0) - 2.0 * mu;
    if (element.has_svd) {
      const Eigen::Vector3d& s = element.svd.singular_values;
      const Eigen::Vector3d pair_sums(s(1) + s(2), s(0) + s(2), s(0) + s(1));
      const double scale = std::max(s(0) + s(1), 1e-300);
      if (pair_sums.minCoeff() <= kSingularPairSumTolerance * scale) {
        exact = false;
        out.used_warped_fallback = true;
      } else {
        const Eigen::Matrix3d& u = element.svd.left;
        weighted_inverse_g = c * u * pair_sums.cwiseInverse().asDiagonal() * u.transpose();
      }
    } else {
      // Fast path (all singular values well above zero): Gw = tr S I - R S R^T, SPD.
      Eigen::Matrix3d world_stretch = element.rotation * element.stretch * element.rotation.transpose();
      world_stretch = 0.5 * (world_stretch + world_stretch.transpose());
      const Eigen::Matrix3d g = element.stretch.trace() * Eigen::Matrix3d::Identity() - world_stretch;
      weighted_inverse_g = c * g.inverse();
    }
  }

  // V-scaled quantities, so each block is a sum of a few 3 x 3 terms.
  const Eigen::Matrix<double, 3, 4> scaled_gradients = volume * rotated_gradients;  // V h_a
  std::array<Eigen::Matrix3d, 4> left_factors;  // V [h_a]x c Gw^-1 (exact tangent only)
  if (exact)
    for (int a = 0; a < 4; ++a) left_factors[a] = cross_matrix(scaled_gradients.col(a)) * weighted_inverse_g;
  const double shear_weight = (exact ? 2.0 : 1.0) * mu * volume;
  for (int a = 0; a < 4; ++a) {
    for (int b = a; b < 4; ++b) {
      const Eigen::Vector3d hb = rotated_gradients.col(b);
      Eigen::Matrix3d block = lambda * scaled_gradients.col(a) * hb.transpose();
      if (exact) {
        block.noalias() -= left_factors[a] * cross_matrix(hb);
      } else {
        block.noalias() += mu * scaled_gradients.col(b) * rotated_gradients.col(a).transpose();
      }
      block.diagonal().array() += shear_weight * gradient_dots(a, b);
      out.stiffness.block<3, 3>(3 * a, 3 * b) = block;
      if (b != a) out.stiffness.block<3, 3>(3 * b, 3 * a) = block.transpose();
    }
  }
  return out;
}

}  // namespace softcut::fem
