#pragma once
// The corotational tet kernel (corotational_tet.h) over a batch of up to kTetBatchWidth tets at
// once, in SIMD lanes: each step of the rotation iteration and of the tangent runs for all lanes
// together, so a tet's chain of dependent iterations overlaps with its neighbours'.
//
// The lanes follow the scalar kernel's own decisions: a lane whose F is well-shaped (det F > 0
// and not close to flat) gets its rotation in the batch, by Newton-Schulz near a rotation
// (|F^T F - I|_F <= 1/2) and Higham's scaled Newton farther out; every other lane (inverted or
// nearly flat F: signed SVD; an iteration that does not converge; ElementModel::linear) is
// computed by corotational_tet_forces / corotational_tet_tangent themselves, which stay the
// reference. Batch lanes equal the scalar
// kernel to rounding (the operations are the same, in a different order; tested to 1e-12
// relative), and a lane's result does not depend on the other lanes of its batch or on its
// position in it, so threaded assembly stays bitwise equal to serial.
//
// On x86-64 with GCC the batch loop is compiled three times (function multiversioning): for
// AVX-512 (x86-64-v4: the 8 lanes in one vector), AVX2 + FMA (x86-64-v3: two halves of 4 lanes)
// and the baseline (SSE2: the same halves, 2 lanes per instruction); the CPU picks at run time.
// No -march flag is needed.

#include <array>
#include <span>

#include "softcut/fem/corotational_tet.h"
#include "softcut/fem/tet_rest_data.h"

namespace softcut::fem {

// Tets per batch: one AVX-512 vector of doubles (two AVX2 vectors).
inline constexpr int kTetBatchWidth = 8;

// Inputs of one batch: lanes 0 .. size - 1 are used.
struct TetBatchInput {
  int size = 0;
  std::array<const TetRestData*, kTetBatchWidth> rest{};
  std::array<TetPositions, kTetBatchWidth> positions;
  // Tangent only. The batch's stiffness is w K for w = stiffness_weight (w enters through the
  // element volume: a weight of 1 gives K bitwise); with with_velocities, the batch also gives
  // (w K) v_e for the nodal velocities velocities[lane] (node-major, like forces). What the
  // linearised implicit step needs of K, (h beta + h^2) K and its product with v, is then made
  // while the element matrix is in cache.
  double stiffness_weight = 1.0;
  bool with_velocities = false;
  std::array<Vector12, kTetBatchWidth> velocities;
};

// Results of one batch, structure of arrays: quantity q of lane l is at [q][l], with the same
// meaning and units as the fields of CorotationalTetForces / CorotationalTetTangent. Matrices are
// column-major like Eigen's: rotation entry (r, c) at [3 c + r], stiffness entry (r, c) at
// [12 c + r]. Only the lanes below the input's size are meaningful.
struct CorotationalTetBatch {
  alignas(64) double rotation[9][kTetBatchWidth];
  alignas(64) double forces[12][kTetBatchWidth];
  alignas(64) double elastic_energy[kTetBatchWidth];
  alignas(64) double deformation_determinant[kTetBatchWidth];
  alignas(64) double stiffness[144][kTetBatchWidth];  // tangent only (times the input's stiffness_weight)
  alignas(64) double stiffness_times_velocity[12][kTetBatchWidth];  // with velocities only: (w K) v_e
  std::array<bool, kTetBatchWidth> used_warped_fallback{};  // tangent only
  // True for the lanes the scalar kernel computed (the batch could not).
  std::array<bool, kTetBatchWidth> used_scalar_kernel{};

  // Lane `lane` in the scalar kernel's result type (for tests and callers that want one tet).
  CorotationalTetTangent lane(int lane) const;
};

// Rotations, forces, energies and determinants of the batch's tets (stiffness not filled).
void corotational_tet_forces_batch(const TetBatchInput& input, ElementModel model,
                                   CorotationalTetBatch& out);

// The same plus the 12 x 12 stiffness in `mode`.
void corotational_tet_tangent_batch(const TetBatchInput& input, StiffnessMode mode,
                                    ElementModel model, CorotationalTetBatch& out);

// Lanes per vector the batch runs at: 8 on a CPU with AVX-512 (x86-64-v4), else 4.
int tet_batch_vector_width();
// For tests and benchmarks: run at `width` lanes (4, or 8 on a CPU with AVX-512) in this
// process, or by the CPU again (0). Results differ between widths only by rounding (FMA
// contraction). Throws std::invalid_argument for other widths.
void set_tet_batch_vector_width(int width);

}  // namespace softcut::fem
