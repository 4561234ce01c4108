#include "softcut/cutting/exact_predicates.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "softcut/fem/tet_mesh.h"

namespace softcut::cutting {
namespace {

using Vec3 = Eigen::Vector3d;
// __extension__: __int128 is a GCC/Clang extension, exact for the integers used here.
__extension__ typedef __int128 Int;

// The exact sign for integer coordinates (|x| < 2^30: differences < 2^31, the determinant's
// terms < 2^95, so __int128 holds it exactly).
int integer_orient3d(const std::array<std::array<long long, 3>, 4>& p) {
  auto d = [&](int i, int k) {
    return static_cast<Int>(p[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)]) -
           p[0][static_cast<std::size_t>(k)];
  };
  const Int det = d(1, 0) * (d(2, 1) * d(3, 2) - d(2, 2) * d(3, 1)) -
                  d(1, 1) * (d(2, 0) * d(3, 2) - d(2, 2) * d(3, 0)) +
                  d(1, 2) * (d(2, 0) * d(3, 1) - d(2, 1) * d(3, 0));
  return (det > 0) - (det < 0);
}

// Random integer points, a third of them exactly coplanar (d = a + i (b - a) + j (c - a)) and a
// third off the plane by one unit, all scaled by a power of two (exact) into a non-integer range
// near 2^28 where the plain floating-point determinant is wrong often.
TEST(ExactPredicates, Orient3dMatchesExactIntegerArithmetic) {
  std::mt19937_64 random(42);
  std::uniform_int_distribution<long long> coordinate(-(1LL << 29), 1LL << 29);
  std::uniform_int_distribution<long long> small(-3, 3);
  int zeros = 0, naive_wrong = 0;
  for (int sample = 0; sample < 20000; ++sample) {
    std::array<std::array<long long, 3>, 4> p{};
    for (int i = 0; i < 3; ++i)
      for (auto& x : p[static_cast<std::size_t>(i)]) x = coordinate(random);
    const long long si = small(random), sj = small(random);
    for (std::size_t k = 0; k < 3; ++k)
      p[3][k] = p[0][k] + si * (p[1][k] - p[0][k]) + sj * (p[2][k] - p[0][k]);
    const int kind = sample % 3;
    if (kind == 1) p[3][0] += 1;
    if (kind == 2)
      for (auto& x : p[3]) x = coordinate(random);
    bool fits = true;
    for (const auto& q : p)
      for (long long x : q) fits = fits && std::llabs(x) < (1LL << 30);
    if (!fits) continue;
    const double scale = std::ldexp(1.0, -7);
    std::array<Vec3, 4> v;
    for (std::size_t i = 0; i < 4; ++i)
      v[i] = scale * Vec3(static_cast<double>(p[i][0]), static_cast<double>(p[i][1]),
                          static_cast<double>(p[i][2]));
    const int expected = integer_orient3d(p);
    ASSERT_EQ(orient3d(v[0], v[1], v[2], v[3]), expected) << "sample " << sample;
    ASSERT_EQ(orient3d_exact(v[0], v[1], v[2], v[3]), expected) << "sample " << sample;
    if (expected == 0) ++zeros;
    const double naive = fem::signed_tet_volume(v[0], v[1], v[2], v[3]);
    if ((naive > 0) - (naive < 0) != expected) ++naive_wrong;
  }
  EXPECT_GT(zeros, 1000);  // the exactly coplanar samples that fit the 2^30 range
  // The cases are hard enough that plain floating point gets many wrong.
  EXPECT_GT(naive_wrong, 100);
}

TEST(ExactPredicates, Orient3dFollowsTheVolumeConventionAndSymmetries) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0), d(0, 0, 1);
  EXPECT_EQ(orient3d(a, b, c, d), 1);
  EXPECT_EQ(orient3d(a, c, b, d), -1);
  EXPECT_EQ(orient3d(b, c, d, a), -1);  // an odd permutation of (a b c d)
  EXPECT_EQ(orient3d(a, b, c, Vec3(0.3, 0.3, 0)), 0);
  // 0.1 + 0.2 is not 0.3 in floating point, but all three points are exact doubles: the point
  // (0.1, 0.2, 0) lies in the plane z = 0 exactly, whatever rounding the filter sees.
  EXPECT_EQ(orient3d(Vec3(0.1, 0.7, 0), Vec3(0.3, 0.11, 0), Vec3(0.9, 0.5, 0), Vec3(0.1, 0.2, 0)),
            0);
  EXPECT_EQ(orient3d(a, b, c, Vec3(0.3, 0.3, 1e-300)), 1);
}

}  // namespace
}  // namespace softcut::cutting
