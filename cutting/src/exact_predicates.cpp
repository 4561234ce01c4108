#include "softcut/cutting/exact_predicates.h"

#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace softcut::cutting {
namespace {

// x + y = a + b exactly, |y| <= ulp(x) / 2 (Knuth's Two-Sum).
inline void two_sum(double a, double b, double& x, double& y) {
  x = a + b;
  const double b_virtual = x - a;
  const double a_virtual = x - b_virtual;
  y = (a - a_virtual) + (b - b_virtual);
}

// x + y = a * b exactly (the fma computes the rounding error of the product exactly).
inline void two_product(double a, double b, double& x, double& y) {
  x = a * b;
  y = std::fma(a, b, -x);
}

// Shewchuk's Grow-Expansion with zero elimination: `e` is a non-overlapping expansion in
// increasing magnitude; afterwards it represents e + b exactly, still non-overlapping.
void grow_expansion(std::vector<double>& e, double b, std::vector<double>& scratch) {
  scratch.clear();
  double q = b;
  for (double component : e) {
    double sum, error;
    two_sum(q, component, sum, error);
    if (error != 0.0) scratch.push_back(error);
    q = sum;
  }
  if (q != 0.0) scratch.push_back(q);
  e.swap(scratch);
}

int sign_of(double x) { return (x > 0) - (x < 0); }

}  // namespace

int orient3d_exact(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                   const Eigen::Vector3d& d) {
  // det(b - a, c - a, d - a) is the 4 x 4 determinant with rows (1, x, y, z) of a, b, c, d. Its
  // Leibniz expansion has 24 terms, each +-1 times a product of three coordinates (the 1 comes
  // from one row, x, y, z from the other three): every product is split exactly into 4 doubles
  // and summed exactly.
  const std::array<const Eigen::Vector3d*, 4> rows{&a, &b, &c, &d};
  std::vector<double> sum, scratch;
  sum.reserve(96);
  scratch.reserve(97);
  std::array<int, 4> perm{0, 1, 2, 3};  // row i takes column perm[i]; column 0 is the 1
  do {
    int inversions = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
        if (perm[static_cast<std::size_t>(i)] > perm[static_cast<std::size_t>(j)]) ++inversions;
    const double parity = inversions % 2 == 0 ? 1.0 : -1.0;
    std::array<double, 3> factor{};
    int k = 0;
    for (int i = 0; i < 4; ++i) {
      const int col = perm[static_cast<std::size_t>(i)];
      if (col != 0)
        factor[static_cast<std::size_t>(k++)] = (*rows[static_cast<std::size_t>(i)])(col - 1);
    }
    double p, e;
    two_product(factor[0], factor[1], p, e);
    double p1, e1, p2, e2;
    two_product(p, factor[2], p1, e1);
    two_product(e, factor[2], p2, e2);
    for (double part : {p1, e1, p2, e2})
      if (part != 0.0) grow_expansion(sum, parity * part, scratch);
  } while (std::next_permutation(perm.begin(), perm.end()));
  return sum.empty() ? 0 : sign_of(sum.back());
}

int orient3d(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
             const Eigen::Vector3d& d) {
  const Eigen::Vector3d u = b - a, v = c - a, w = d - a;
  const double uv_z = u.x() * v.y() - u.y() * v.x();
  const double uv_y = u.z() * v.x() - u.x() * v.z();
  const double uv_x = u.y() * v.z() - u.z() * v.y();
  const double det = w.x() * uv_x + w.y() * uv_y + w.z() * uv_z;
  const double permanent = std::abs(w.x()) * (std::abs(u.y() * v.z()) + std::abs(u.z() * v.y())) +
                           std::abs(w.y()) * (std::abs(u.z() * v.x()) + std::abs(u.x() * v.z())) +
                           std::abs(w.z()) * (std::abs(u.x() * v.y()) + std::abs(u.y() * v.x()));
  // Shewchuk's forward error bound for this evaluation (rounded differences included) is
  // (7 + 56 eps) eps times the permanent; we use 16 eps for margin. Beyond it the sign is
  // certain; within it the exact evaluation decides.
  constexpr double eps = std::numeric_limits<double>::epsilon() / 2;
  constexpr double bound_factor = (16.0 + 224.0 * eps) * eps;
  if (std::abs(det) > bound_factor * permanent) return sign_of(det);
  return orient3d_exact(a, b, c, d);
}

}  // namespace softcut::cutting
