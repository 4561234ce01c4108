#pragma once
// Rotation of a 3 x 3 deformation gradient that stays a proper rotation for flat and inverted F.

#include <Eigen/Core>

namespace softcut::fem {

// F = U diag(sigma) V^T with U, V proper rotations (det = +1) and sigma1 >= sigma2 >= |sigma3|.
// sigma3 carries the sign of det F. The rotation of the polar decomposition is R = U V^T and the
// symmetric stretch S = R^T F = V diag(sigma) V^T.
//
// Method: Eigen's two-sided Jacobi SVD, then the sign fix of Irving, Teran and Fedkiw,
// "Invertible finite elements for robust simulation of large deformation", SCA 2004, sec. 4:
// if det U < 0 negate U's last column and sigma3; if det V < 0 negate V's last column and sigma3.
// The smallest singular value takes the sign, so an inverted element gets the rotation that
// un-inverts it along its thinnest direction, and a flat one (sigma3 = 0) still gets det R = 1.
// Plain polar decomposition would return a reflection for det F < 0.
struct SignedSvd {
  Eigen::Matrix3d left = Eigen::Matrix3d::Identity();   // U
  Eigen::Vector3d singular_values = Eigen::Vector3d::Ones();
  Eigen::Matrix3d right = Eigen::Matrix3d::Identity();  // V

  Eigen::Matrix3d rotation() const { return left * right.transpose(); }
};

// Requires a finite F (the caller checks); the result is finite for every finite F.
SignedSvd signed_svd(const Eigen::Matrix3d& deformation_gradient);

}  // namespace softcut::fem
