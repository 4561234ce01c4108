#include "softcut/fem/polar_decomposition.h"

#include <Eigen/LU>
#include <Eigen/SVD>

namespace softcut::fem {

SignedSvd signed_svd(const Eigen::Matrix3d& deformation_gradient) {
  const Eigen::JacobiSVD<Eigen::Matrix3d, Eigen::NoQRPreconditioner> svd(
      deformation_gradient, Eigen::ComputeFullU | Eigen::ComputeFullV);
  SignedSvd result{svd.matrixU(), svd.singularValues(), svd.matrixV()};
  if (result.left.determinant() < 0.0) {
    result.left.col(2) *= -1.0;
    result.singular_values(2) *= -1.0;
  }
  if (result.right.determinant() < 0.0) {
    result.right.col(2) *= -1.0;
    result.singular_values(2) *= -1.0;
  }
  return result;
}

}  // namespace softcut::fem
