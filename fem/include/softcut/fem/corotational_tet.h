#pragma once
// The corotational linear tetrahedron: a pure function of the rest data and 4 current positions.
//
// Model (Mueller & Gross, "Interactive virtual materials", GI 2004; energy form as in Sifakis &
// Barbic, "FEM simulation of 3D deformable solids", SIGGRAPH 2012 course, sec. 5):
//   F = Ds Dm^-1,  F = R S (polar decomposition with det R = 1 always: Newton-Schulz or Higham's
//   iteration for well-shaped non-inverted F, signed_svd for inverted or nearly flat F, which
//   gives the same R where both apply),
//   strain  eps = S - I,   energy  E = V (mu |eps|_F^2 + lambda/2 tr(eps)^2),
//   first Piola stress  P = dPsi/dF = 2 mu (F - R) + lambda tr(S - I) R.
// E equals 1/2 u^T K0 u with u = R^T x - X (node-wise), the warped-stiffness energy. Because R^T F
// is symmetric, the terms in dR/dx drop out of the gradient, so the Mueller-Gross force
// R K0 (R^T x - X) is the exact -dE/dx; they do not drop out of the Hessian.
//
// Sign convention: `forces` are the physical elastic forces on the nodes, f = -dE/dx, and
// `stiffness` is K = -df/dx = d2E/dx2 (symmetric, PSD at rest). So M a = f + f_ext.

#include "softcut/fem/fem_types.h"
#include "softcut/fem/tet_rest_data.h"

namespace softcut::fem {

// Which strain the element measures.
//   corotational: the rotation R of the polar decomposition F = R S is factored out, strain
//                 S - I (Mueller & Gross 2004): rotation-invariant;
//   linear:       plain linear elasticity, R = I, strain sym(F) - I: the stiffness is the
//                 constant K0, so the system matrix is constant between cuts (a direct factor
//                 can be reused and modified in place), but rotated shapes inflate.
enum class ElementModel { corotational, linear };

enum class StiffnessMode {
  // K_e = R K0 R^T (Mueller & Gross 2004): symmetric PSD, the approximate tangent.
  warped,
  // K_e = d2E/dx2 including the dR/dx terms (Barbic 2012 tech. report "Exact corotational linear
  // FEM stiffness matrix"; derivation in the .cpp). Symmetric, may be indefinite when compressed.
  exact_tangent,
};

struct CorotationalTetForces {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // R, det R = 1
  Vector12 forces = Vector12::Zero();                      // f = -dE/dx [N], node-major
  double elastic_energy = 0.0;                             // E [J]
  double deformation_determinant = 1.0;                    // det F; <= 0 means inverted or flat
};

struct CorotationalTetTangent : CorotationalTetForces {
  Matrix12 stiffness = Matrix12::Zero();  // K = -df/dx [N/m]
  // exact_tangent only: true when the dR/dx term was singular (two signed singular values sum to
  // about zero, i.e. the rotation is not differentiable) and the warped stiffness was used.
  bool used_warped_fallback = false;
};

// Deformation gradient F = Ds Dm^-1 of the current positions (columns of `positions`).
Eigen::Matrix3d deformation_gradient(const TetRestData& rest, const TetPositions& positions);

CorotationalTetForces corotational_tet_forces(const TetRestData& rest,
                                              const TetPositions& positions,
                                              ElementModel model = ElementModel::corotational);

// With ElementModel::linear both stiffness modes give K0 (there is no rotation to differentiate).
CorotationalTetTangent corotational_tet_tangent(const TetRestData& rest,
                                                const TetPositions& positions, StiffnessMode mode,
                                                ElementModel model = ElementModel::corotational);

}  // namespace softcut::fem
