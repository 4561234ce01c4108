#include "softcut/fem/corotational_tet_batch.h"

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

#include "corotational_tet_limits.h"

// The formulas are the scalar kernel's (see the top of corotational_tet.cpp), written over lanes:
//   F = Ds Dm^-1; R by Newton-Schulz X <- X - X (X^T X - I) / 2 (or, farther from a rotation,
//   Higham's scaled Newton); S = sym(R^T F);
//   P = 2 mu (F - R) + lambda tr(S - I) R,  f_a = -V P g_a,  E = V (mu |S - I|^2 + lambda/2 tr^2);
//   K_ab = V (lambda h_a h_b^T + 2 mu (g_a . g_b) I) + (V [h_a]x W) [h_b]x^T,  h_a = R g_a,
//   W = c Gw^-1 (exact tangent, Gw = tr S I - sym(F R^T), c = lambda tr(S - I) - 2 mu) or -mu I.
// K is symmetric: the entries of the upper triangle (blocks a <= b, and i <= j within the diagonal
// blocks) are computed and mirrored, so the batch's K is exactly symmetric.
//
// Lanes are GCC/Clang vector extensions: arithmetic on a Lanes value acts on every lane, and the
// compiler emits one vector instruction per operation (see the entry points at the end for the
// instruction sets and widths). The helpers below return
// vectors by value; they are always inlined into the batch loop, so no call crosses the ABI that
// -Wpsabi warns about.
#if defined(__clang__)
#pragma clang diagnostic ignored "-Wunknown-warning-option"
#endif
#pragma GCC diagnostic ignored "-Wpsabi"

namespace softcut::fem {
namespace {

// Lane vectors of W doubles and their comparison masks (all ones = true).
template <int W>
struct LaneTypes;
template <>
struct LaneTypes<4> {
  using Lanes = double __attribute__((vector_size(4 * sizeof(double))));
  using Mask = std::int64_t __attribute__((vector_size(4 * sizeof(double))));
};
template <>
struct LaneTypes<8> {
  using Lanes = double __attribute__((vector_size(8 * sizeof(double))));
  using Mask = std::int64_t __attribute__((vector_size(8 * sizeof(double))));
};

// 3 x 3 matrix of lanes, entry (row, column) at e[row][column].
template <class Lanes>
struct LaneMatrix3 {
  Lanes e[3][3];
};

template <class Mask, class Lanes>
[[gnu::always_inline]] inline Lanes select(const Mask& mask, const Lanes& if_true, const Lanes& if_false) {
  return reinterpret_cast<Lanes>((reinterpret_cast<Mask>(if_true) & mask) | (reinterpret_cast<Mask>(if_false) & ~mask));
}

template <class Mask>
[[gnu::always_inline]] inline bool any(const Mask& mask) {
  std::int64_t bits = 0;
  for (std::size_t l = 0; l < sizeof(Mask) / sizeof(std::int64_t); ++l) bits |= mask[l];
  return bits != 0;
}

// A B.
template <class Lanes>
[[gnu::always_inline]] inline LaneMatrix3<Lanes> product(const LaneMatrix3<Lanes>& a, const LaneMatrix3<Lanes>& b) {
  LaneMatrix3<Lanes> c;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) c.e[i][j] = a.e[i][0] * b.e[0][j] + a.e[i][1] * b.e[1][j] + a.e[i][2] * b.e[2][j];
  return c;
}

// A^T B.
template <class Lanes>
[[gnu::always_inline]] inline LaneMatrix3<Lanes> transpose_product(const LaneMatrix3<Lanes>& a,
                                                                   const LaneMatrix3<Lanes>& b) {
  LaneMatrix3<Lanes> c;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) c.e[i][j] = a.e[0][i] * b.e[0][j] + a.e[1][i] * b.e[1][j] + a.e[2][i] * b.e[2][j];
  return c;
}

// A B^T.
template <class Lanes>
[[gnu::always_inline]] inline LaneMatrix3<Lanes> product_transpose(const LaneMatrix3<Lanes>& a,
                                                                   const LaneMatrix3<Lanes>& b) {
  LaneMatrix3<Lanes> c;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) c.e[i][j] = a.e[i][0] * b.e[j][0] + a.e[i][1] * b.e[j][1] + a.e[i][2] * b.e[j][2];
  return c;
}

// (A + A^T) / 2.
template <class Lanes>
[[gnu::always_inline]] inline LaneMatrix3<Lanes> symmetric_part(const LaneMatrix3<Lanes>& a) {
  LaneMatrix3<Lanes> s;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) s.e[i][j] = 0.5 * (a.e[i][j] + a.e[j][i]);
  return s;
}

template <class Lanes>
[[gnu::always_inline]] inline Lanes squared_norm(const LaneMatrix3<Lanes>& a) {
  Lanes sum = a.e[0][0] * a.e[0][0];
  for (int k = 1; k < 9; ++k) sum += a.e[k / 3][k % 3] * a.e[k / 3][k % 3];
  return sum;
}

template <class Lanes>
[[gnu::always_inline]] inline Lanes trace(const LaneMatrix3<Lanes>& a) {
  return a.e[0][0] + a.e[1][1] + a.e[2][2];
}

// Cofactor matrix, columns = cross products of the columns (cof X = det X X^-T), and det X.
template <class Lanes>
[[gnu::always_inline]] inline LaneMatrix3<Lanes> cofactor_matrix(const LaneMatrix3<Lanes>& x, Lanes& determinant) {
  LaneMatrix3<Lanes> c;
  for (int column = 0; column < 3; ++column) {
    const int p = (column + 1) % 3, q = (column + 2) % 3;
    c.e[0][column] = x.e[1][p] * x.e[2][q] - x.e[2][p] * x.e[1][q];
    c.e[1][column] = x.e[2][p] * x.e[0][q] - x.e[0][p] * x.e[2][q];
    c.e[2][column] = x.e[0][p] * x.e[1][q] - x.e[1][p] * x.e[0][q];
  }
  determinant = x.e[0][0] * c.e[0][0] + x.e[1][0] * c.e[1][0] + x.e[2][0] * c.e[2][0];
  return c;
}

// u x v for lane 3-vectors.
template <class Lanes>
[[gnu::always_inline]] inline void cross(const Lanes u[3], const Lanes v[3], Lanes out[3]) {
  out[0] = u[1] * v[2] - u[2] * v[1];
  out[1] = u[2] * v[0] - u[0] * v[2];
  out[2] = u[0] * v[1] - u[1] * v[0];
}

template <class Lanes>
[[gnu::always_inline]] inline void store(double* lanes, const Lanes& value) {
  std::memcpy(lanes, &value, sizeof value);
}

template <class Lanes>
[[gnu::always_inline]] inline Lanes load(const double* lanes) {
  Lanes value;
  std::memcpy(&value, lanes, sizeof value);
  return value;
}

using LaneFlags = std::array<bool, kTetBatchWidth>;

// The batch path for lanes first_lane .. first_lane + W - 1 of the batch, for every lane that can
// take it; `computed[l]` tells which did. Lanes past input.size repeat lane 0 (their results
// are not read).
template <int W>
[[gnu::always_inline]] inline void batch_lanes_of_width(const TetBatchInput& input, int first_lane,
                                                       bool with_stiffness, bool exact_tangent,
                                                       CorotationalTetBatch& out, LaneFlags& computed) {
  using Lanes = typename LaneTypes<W>::Lanes;
  using LaneMask = typename LaneTypes<W>::Mask;
  using Matrix = LaneMatrix3<Lanes>;
  namespace limits = corotational_limits;
  Matrix current_shape, rest_inverse;  // Ds, Dm^-1
  Lanes gradients[4][3];               // g_a = grad N_a
  Lanes volume, mu, lambda;
  for (int l = 0; l < W; ++l) {
    const int source = first_lane + l < input.size ? first_lane + l : 0;
    const TetRestData& rest = *input.rest[static_cast<std::size_t>(source)];
    const TetPositions& x = input.positions[static_cast<std::size_t>(source)];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        current_shape.e[i][j][l] = x(i, j + 1) - x(i, 0);
        rest_inverse.e[i][j][l] = rest.rest_shape_inverse(i, j);
      }
    // TetRestData::shape_gradients(), in the same order of sums.
    for (int k = 0; k < 3; ++k) {
      for (int a = 1; a < 4; ++a) gradients[a][k][l] = rest.rest_shape_inverse(a - 1, k);
      gradients[0][k][l] = -(gradients[1][k][l] + (gradients[2][k][l] + gradients[3][k][l]));
    }
    volume[l] = rest.volume;
    mu[l] = rest.lame.mu;
    lambda[l] = rest.lame.lambda;
  }

  const Matrix f = product(current_shape, rest_inverse);
  Lanes determinant;
  cofactor_matrix(f, determinant);
  // det F > k |F|^3 / 3^1.5, squared (both sides positive): det^2 > k^2 |F|^6 / 27.
  const Lanes norm2 = squared_norm(f);
  constexpr double kSquaredThreshold = limits::kFastPathDeterminant * limits::kFastPathDeterminant / 27.0;
  LaneMask active = (determinant > 0.0) & (determinant * determinant > kSquaredThreshold * norm2 * norm2 * norm2);

  // Newton-Schulz, lane by lane the scalar kernel's loop: a lane leaves when it converged (and
  // keeps its iterate) or when its error is too large for the iteration (scalar kernel then).
  Matrix rotation = f;
  LaneMask converged = {};
  for (int iteration = 0; iteration < limits::kNewtonSchulzMaxIterations && any(active); ++iteration) {
    Matrix error = transpose_product(rotation, rotation);  // E = X^T X - I
    for (int i = 0; i < 3; ++i) error.e[i][i] -= 1.0;
    const Lanes squared_error = squared_norm(error);
    active &= squared_error <= limits::kNewtonSchulzLargestSquaredError;
    const Matrix correction = product(rotation, error);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        rotation.e[i][j] = select(active, rotation.e[i][j] - 0.5 * correction.e[i][j], rotation.e[i][j]);
    const LaneMask done = active & (squared_error <= limits::kNewtonSchulzConverged);
    converged |= done;
    active &= ~done;
  }
  // Lanes farther from a rotation (Newton-Schulz gave up on them): Higham's scaled Newton from F,
  // again lane by lane the scalar kernel's loop, X <- (g X + X^-T / g) / 2 with X^-T = cof X / det X
  // and g = (|cof X|^2 / (det X^2 |X|^2))^(1/4) while scaling.
  LaneMask far = (determinant > 0.0) &
                 (determinant * determinant > kSquaredThreshold * norm2 * norm2 * norm2) & ~converged;
  if (any(far)) {
    Matrix x = f;
    LaneMask scaled = far;
    for (int iteration = 0; iteration < limits::kHighamMaxIterations && any(far); ++iteration) {
      Lanes x_determinant;
      const Matrix cofactors = cofactor_matrix(x, x_determinant);
      far &= x_determinant > 0.0;
      const Lanes inverse_determinant = 1.0 / x_determinant;
      const Lanes squared_ratio = squared_norm(cofactors) * inverse_determinant * inverse_determinant / squared_norm(x);
      Lanes scale;
      for (int l = 0; l < W; ++l) scale[l] = scaled[l] != 0 ? std::sqrt(std::sqrt(squared_ratio[l])) : 1.0;
      const Lanes x_weight = 0.5 * scale;
      const Lanes cofactor_weight = 0.5 * inverse_determinant / scale;
      Lanes change = {};
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          const Lanes next = x_weight * x.e[i][j] + cofactor_weight * cofactors.e[i][j];
          change += (next - x.e[i][j]) * (next - x.e[i][j]);
          x.e[i][j] = select(far, next, x.e[i][j]);
        }
      const LaneMask done = far & (change <= limits::kHighamConverged);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) rotation.e[i][j] = select(done, x.e[i][j], rotation.e[i][j]);
      converged |= done;
      far &= ~done;
      scaled &= (iteration < limits::kHighamScaledIterations) & (change > limits::kHighamUnscaledChange);
    }
  }
  for (int l = 0; l < W; ++l)
    computed[static_cast<std::size_t>(first_lane + l)] = first_lane + l < input.size && converged[l] != 0;
  if (!any(converged)) return;

  // Forces and energy.
  const Matrix stretch = symmetric_part(transpose_product(rotation, f));  // S = sym(R^T F)
  const Lanes stretch_trace = trace(stretch);
  const Lanes trace_strain = stretch_trace - 3.0;
  Matrix strain = stretch;
  for (int i = 0; i < 3; ++i) strain.e[i][i] -= 1.0;
  Matrix stress;  // P = 2 mu (F - R) + lambda tr(S - I) R
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      stress.e[i][j] = 2.0 * mu * (f.e[i][j] - rotation.e[i][j]) + lambda * trace_strain * rotation.e[i][j];
  const Lanes energy = volume * (mu * squared_norm(strain) + 0.5 * lambda * trace_strain * trace_strain);
  store(out.elastic_energy + first_lane, energy);
  store(out.deformation_determinant + first_lane, determinant);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) store(out.rotation[3 * j + i] + first_lane, rotation.e[i][j]);
  for (int a = 0; a < 4; ++a)
    for (int i = 0; i < 3; ++i)
      store(out.forces[3 * a + i] + first_lane,
            -volume * (stress.e[i][0] * gradients[a][0] + stress.e[i][1] * gradients[a][1] +
                       stress.e[i][2] * gradients[a][2]));
  if (!with_stiffness) return;

  // The middle matrix W.
  Matrix middle;
  if (exact_tangent) {
    const Matrix world_stretch = symmetric_part(product_transpose(f, rotation));  // R S R^T
    Matrix g;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) g.e[i][j] = (i == j ? stretch_trace : Lanes{}) - world_stretch.e[i][j];
    Lanes g_determinant;
    const Matrix g_cofactors = cofactor_matrix(g, g_determinant);
    const Lanes scale = (lambda * trace_strain - 2.0 * mu) / g_determinant;  // c / det Gw
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) middle.e[i][j] = scale * g_cofactors.e[i][j];
  } else {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) middle.e[i][j] = i == j ? -mu : Lanes{};
  }

  // The input's weight w enters through the volume, K = (w V) (...): one product per batch, and
  // exactly K for w = 1.
  const Lanes stiffness_volume = volume * input.stiffness_weight;
  Lanes rotated[4][3];       // h_a = R g_a
  Lanes weighted[4][3][3];   // rows of V [h_a]x W: weighted[a][i] is row i
  for (int a = 0; a < 4; ++a) {
    for (int i = 0; i < 3; ++i)
      rotated[a][i] = rotation.e[i][0] * gradients[a][0] + rotation.e[i][1] * gradients[a][1] +
                      rotation.e[i][2] * gradients[a][2];
    // Column j of [h]x W is h x (column j of W).
    for (int j = 0; j < 3; ++j) {
      const Lanes column[3] = {stiffness_volume * middle.e[0][j], stiffness_volume * middle.e[1][j],
                               stiffness_volume * middle.e[2][j]};
      Lanes product_column[3];
      cross(rotated[a], column, product_column);
      for (int i = 0; i < 3; ++i) weighted[a][i][j] = product_column[i];
    }
  }
  const Lanes lambda_volume = lambda * stiffness_volume;
  const Lanes two_mu_volume = 2.0 * mu * stiffness_volume;
  for (int a = 0; a < 4; ++a)
    for (int b = a; b < 4; ++b) {
      const Lanes gradient_dot =
          two_mu_volume * (gradients[a][0] * gradients[b][0] + gradients[a][1] * gradients[b][1] +
                           gradients[a][2] * gradients[b][2]);
      for (int i = 0; i < 3; ++i) {
        // Row i of (V [h_a]x W) [h_b]x^T is h_b x (row i of V [h_a]x W).
        Lanes rotational[3];
        cross(rotated[b], weighted[a][i], rotational);
        for (int j = b == a ? i : 0; j < 3; ++j) {  // diagonal blocks: upper triangle
          Lanes value = lambda_volume * rotated[a][i] * rotated[b][j] + rotational[j];
          if (i == j) value += gradient_dot;
          store(out.stiffness[12 * (3 * b + j) + 3 * a + i] + first_lane, value);
          store(out.stiffness[12 * (3 * a + i) + 3 * b + j] + first_lane, value);  // its mirror (itself for i = j)
        }
      }
    }
  if (!input.with_velocities) return;
  // (W v)_r = sum_c W_rc v_c, W = w K, from the entries just stored (in L1): a pass of its own, so
  // that the loop above keeps its registers.
  Lanes product[12] = {};
  for (int c = 0; c < 12; ++c) {
    Lanes velocity;
    for (int l = 0; l < W; ++l) {
      const int source = first_lane + l < input.size ? first_lane + l : 0;
      velocity[l] = input.velocities[static_cast<std::size_t>(source)](c);
    }
    for (int r = 0; r < 12; ++r) product[r] += load<Lanes>(out.stiffness[12 * c + r] + first_lane) * velocity;
  }
  for (int r = 0; r < 12; ++r) store(out.stiffness_times_velocity[r] + first_lane, product[r]);
}


// Entry points, compiled for several instruction sets. On x86-64 with GCC: AVX-512 (x86-64-v4)
// takes all 8 lanes in one 512-bit vector; otherwise two halves of 4 lanes, as one AVX2 + FMA
// (x86-64-v3) vector each or two SSE2 ones (8-lane vectors there would not fit the 16 vector
// registers and spill). The choice is made once, from the CPU (__builtin_cpu_supports).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
__attribute__((target("arch=x86-64-v4"))) [[gnu::flatten]] void batch_lanes_avx512(
    const TetBatchInput& input, bool with_stiffness, bool exact_tangent, CorotationalTetBatch& out,
    LaneFlags& computed) {
  batch_lanes_of_width<8>(input, 0, with_stiffness, exact_tangent, out, computed);
}

__attribute__((target_clones("arch=x86-64-v3", "default"))) [[gnu::flatten]] void batch_lanes_by_four(
    const TetBatchInput& input, bool with_stiffness, bool exact_tangent, CorotationalTetBatch& out,
    LaneFlags& computed) {
  batch_lanes_of_width<4>(input, 0, with_stiffness, exact_tangent, out, computed);
  if (input.size > 4) batch_lanes_of_width<4>(input, 4, with_stiffness, exact_tangent, out, computed);
}

bool cpu_has_avx512() {
  static const bool has = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
           __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512bw") &&
           __builtin_cpu_supports("avx512vl");
  }();
  return has;
}

// 0: by the CPU; 4 or 8: forced (set_tet_batch_vector_width).
std::atomic<int> forced_vector_width{0};

void batch_lanes(const TetBatchInput& input, bool with_stiffness, bool exact_tangent, CorotationalTetBatch& out,
                 LaneFlags& computed) {
  const int forced = forced_vector_width.load(std::memory_order_relaxed);
  if (forced == 8 || (forced == 0 && cpu_has_avx512()))
    batch_lanes_avx512(input, with_stiffness, exact_tangent, out, computed);
  else
    batch_lanes_by_four(input, with_stiffness, exact_tangent, out, computed);
}
#else
std::atomic<int> forced_vector_width{0};
bool cpu_has_avx512() { return false; }

void batch_lanes(const TetBatchInput& input, bool with_stiffness, bool exact_tangent, CorotationalTetBatch& out,
                 LaneFlags& computed) {
  batch_lanes_of_width<4>(input, 0, with_stiffness, exact_tangent, out, computed);
  if (input.size > 4) batch_lanes_of_width<4>(input, 4, with_stiffness, exact_tangent, out, computed);
}
#endif

void store_lane(const CorotationalTetForces& result, int lane, CorotationalTetBatch& out) {
  for (int e = 0; e < 9; ++e) out.rotation[e][lane] = result.rotation(e);
  for (int e = 0; e < 12; ++e) out.forces[e][lane] = result.forces(e);
  out.elastic_energy[lane] = result.elastic_energy;
  out.deformation_determinant[lane] = result.deformation_determinant;
}

void check_size(const TetBatchInput& input, const char* function) {
  if (input.size < 1 || input.size > kTetBatchWidth)
    throw std::invalid_argument(std::string(function) + ": a batch holds 1 to " + std::to_string(kTetBatchWidth) +
                                " tets (got " + std::to_string(input.size) + ")");
  for (int l = 0; l < input.size; ++l)
    if (input.rest[static_cast<std::size_t>(l)] == nullptr)
      throw std::invalid_argument(std::string(function) + ": lane " + std::to_string(l) + " has no rest data");
}

}  // namespace

int tet_batch_vector_width() {
  const int forced = forced_vector_width.load(std::memory_order_relaxed);
  return forced != 0 ? forced : cpu_has_avx512() ? 8 : 4;
}

void set_tet_batch_vector_width(int width) {
  if (width != 0 && width != 4 && !(width == 8 && cpu_has_avx512()))
    throw std::invalid_argument("set_tet_batch_vector_width: " + std::to_string(width) +
                                " is not 0 (by the CPU), 4, or 8 on a CPU with AVX-512");
  forced_vector_width.store(width, std::memory_order_relaxed);
}

CorotationalTetTangent CorotationalTetBatch::lane(int lane) const {
  CorotationalTetTangent result;
  for (int e = 0; e < 9; ++e) result.rotation(e) = rotation[e][lane];
  for (int e = 0; e < 12; ++e) result.forces(e) = forces[e][lane];
  result.elastic_energy = elastic_energy[lane];
  result.deformation_determinant = deformation_determinant[lane];
  for (int e = 0; e < 144; ++e) result.stiffness(e) = stiffness[e][lane];
  result.used_warped_fallback = used_warped_fallback[static_cast<std::size_t>(lane)];
  return result;
}

void corotational_tet_forces_batch(const TetBatchInput& input, ElementModel model, CorotationalTetBatch& out) {
  check_size(input, "corotational_tet_forces_batch");
  LaneFlags computed{};
  if (model == ElementModel::corotational) batch_lanes(input, false, false, out, computed);
  for (int l = 0; l < input.size; ++l) {
    const auto lane = static_cast<std::size_t>(l);
    out.used_warped_fallback[lane] = false;
    out.used_scalar_kernel[lane] = !computed[lane];
    if (!computed[lane])
      store_lane(corotational_tet_forces(*input.rest[lane], input.positions[lane], model), l, out);
  }
}

void corotational_tet_tangent_batch(const TetBatchInput& input, StiffnessMode mode, ElementModel model,
                                    CorotationalTetBatch& out) {
  check_size(input, "corotational_tet_tangent_batch");
  LaneFlags computed{};
  if (model == ElementModel::corotational)
    batch_lanes(input, true, mode == StiffnessMode::exact_tangent, out, computed);
  for (int l = 0; l < input.size; ++l) {
    const auto lane = static_cast<std::size_t>(l);
    out.used_warped_fallback[lane] = false;
    out.used_scalar_kernel[lane] = !computed[lane];
    if (computed[lane]) continue;
    const CorotationalTetTangent result =
        corotational_tet_tangent(*input.rest[lane], input.positions[lane], mode, model);
    store_lane(result, l, out);
    const Matrix12 stiffness = input.stiffness_weight * result.stiffness;
    for (int e = 0; e < 144; ++e) out.stiffness[e][l] = stiffness(e);
    if (input.with_velocities) {
      const Vector12 stiffness_times_velocity = stiffness * input.velocities[lane];
      for (int r = 0; r < 12; ++r) out.stiffness_times_velocity[r][l] = stiffness_times_velocity(r);
    }
    out.used_warped_fallback[lane] = result.used_warped_fallback;
  }
}

}  // namespace softcut::fem
