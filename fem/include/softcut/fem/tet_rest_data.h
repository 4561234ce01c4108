#pragma once
// Rest-configuration data of one linear tetrahedron: everything the element kernel needs that does
// not change while the element exists. Computed once per tet (and only for tets a cut adds).

#include <array>

#include "softcut/fem/fem_types.h"
#include "softcut/fem/material.h"
#include "softcut/fem/tet_mesh.h"

namespace softcut::fem {

// 12 doubles (96 bytes): an assembly over 100k tets streams them from memory at every call, so
// what can be derived from them (the shape gradients) is derived, not stored.
struct TetRestData {
  // Dm^-1 with Dm = [X1 - X0, X2 - X0, X3 - X0] (rest edge matrix); F = Ds Dm^-1.
  Eigen::Matrix3d rest_shape_inverse = Eigen::Matrix3d::Identity();
  // Rest volume V = det(Dm) / 6 > 0 [m^3].
  double volume = 0.0;
  // Lame parameters of this tet's material (per tet, so regions may differ).
  LameParameters lame;

  // Row a is grad N_a, the constant gradient of the linear shape function of local node a [1/m]:
  // rows 1..3 are the rows of Dm^-1 and grad N_0 = -(grad N_1 + (grad N_2 + grad N_3)), summed in
  // that order here and in the batched kernel, so that both kernels see the same bits.
  Eigen::Matrix<double, 4, 3> shape_gradients() const {
    Eigen::Matrix<double, 4, 3> gradients;
    gradients.bottomRows<3>() = rest_shape_inverse;
    for (int k = 0; k < 3; ++k)
      gradients(0, k) = -(rest_shape_inverse(0, k) + (rest_shape_inverse(1, k) + rest_shape_inverse(2, k)));
    return gradients;
  }
};
static_assert(sizeof(TetRestData) == 12 * sizeof(double), "the rest data is its 12 doubles, no more");

// Throws std::invalid_argument if the rest tet is not positively oriented with a volume above
// 1e-14 of its longest edge cubed (no finite Dm^-1), or a position is not finite.
TetRestData compute_tet_rest_data(const std::array<Vec3, 4>& rest_positions,
                                  const LameParameters& lame);

// The 12 x 12 linear-elastic rest stiffness K0 = V B^T C B (isotropic Hooke tensor C, engineering
// shear strain). Block (a, b), the 3 x 3 coupling of local nodes a and b, is
//   K0_ab = V (lambda g_a g_b^T + mu g_b g_a^T + mu (g_a . g_b) I),   g_a = grad N_a.
// It is rank 6: its null space is the 6 rigid modes. The kernel does not store it: it builds
// the rotated blocks directly from R g_a, which is cheaper than R K0 R^T and keeps the rest data small.
Matrix12 rest_stiffness_matrix(const TetRestData& rest);

}  // namespace softcut::fem
