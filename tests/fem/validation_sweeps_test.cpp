// Expensive validation sweeps (label `long`, skipped by CI): the full grid of extreme parameters
// for both backward Euler variants.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "beam_systems.h"

namespace softcut::fem {
namespace {

TEST(ExtremesLong, FullGridStaysFiniteAndBounded) {
  for (double nu : {0.0, 0.3, 0.45, 0.49, 0.499})
    for (double e : {1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9})
      for (double dt : {1e-5, 1e-4, 1e-3, 1e-2, 1e-1})
        for (const char* integrator : {"backward-euler", "backward-euler-newton"})
          testing::expect_bounded({nu, e, dt}, nullptr, integrator);
}

// The cantilever of cantilever_validation_test.cpp one refinement further: n = 16 (245760 tets).
// The 1/n^2 fit of the errors at n = 2, 4, 8, 12 (44%, 17%, 4.4%, 1.6%) predicts ~1%; measured 0.57%.
TEST(CantileverBeamLong, FinerMeshIsWithinOneAndAHalfPercentOfEulerBernoulli) {
  const Material material{.youngs_modulus = 1e9, .poisson_ratio = 0.0, .density = 1000};
  const double euler_bernoulli = material.density * 9.81 * 1e4 / (8.0 * material.youngs_modulus / 12.0);
  const double deflection = testing::quasi_static_tip_deflection(16, material, 9.81);
  const double error = std::abs(deflection - euler_bernoulli) / euler_bernoulli;
  std::printf("cantilever n = 16: tip deflection %.6g m, error %.2f%%\n", deflection, 100 * error);
  EXPECT_LT(error, 0.015);
}

}  // namespace
}  // namespace softcut::fem
