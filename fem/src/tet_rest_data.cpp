#include "softcut/fem/tet_rest_data.h"

#include <Eigen/LU>

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace softcut::fem {

TetRestData compute_tet_rest_data(const std::array<Vec3, 4>& rest_positions,
                                  const LameParameters& lame) {
  for (const Vec3& p : rest_positions)
    if (!p.allFinite())
      throw std::invalid_argument("compute_tet_rest_data: a rest position is not finite");

  Eigen::Matrix3d rest_shape;
  for (int k = 0; k < 3; ++k) rest_shape.col(k) = rest_positions[k + 1] - rest_positions[0];
  const double determinant = rest_shape.determinant();

  double longest_edge = 0.0;
  for (const auto& edge : kLocalEdgeVertices)
    longest_edge = std::max(longest_edge, (rest_positions[edge[1]] - rest_positions[edge[0]]).norm());
  // det(Dm) is 6 V; compare with the cube of the longest edge so the test is scale free.
  const double minimum_determinant = 1e-14 * longest_edge * longest_edge * longest_edge;
  if (!(determinant > minimum_determinant)) {
    std::ostringstream message;
    message << "compute_tet_rest_data: rest tet is inverted or degenerate (6 V = " << determinant
            << ", longest edge " << longest_edge << ")";
    throw std::invalid_argument(message.str());
  }

  TetRestData rest;
  rest.rest_shape_inverse = rest_shape.inverse();
  rest.volume = determinant / 6.0;
  rest.lame = lame;
  return rest;
}

Matrix12 rest_stiffness_matrix(const TetRestData& rest) {
  const double mu = rest.lame.mu;
  const double lambda = rest.lame.lambda;
  const Eigen::Matrix<double, 4, 3> gradients = rest.shape_gradients();
  Matrix12 stiffness;
  for (int a = 0; a < 4; ++a) {
    const Vec3 ga = gradients.row(a).transpose();
    for (int b = 0; b < 4; ++b) {
      const Vec3 gb = gradients.row(b).transpose();
      stiffness.block<3, 3>(3 * a, 3 * b) =
          rest.volume * (lambda * ga * gb.transpose() + mu * gb * ga.transpose() +
                         mu * ga.dot(gb) * Eigen::Matrix3d::Identity());
    }
  }
  return stiffness;
}

}  // namespace softcut::fem
