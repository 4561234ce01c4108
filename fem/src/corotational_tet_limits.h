#pragma once
// Thresholds of the corotational kernel's rotation paths, shared by the scalar kernel
// (corotational_tet.cpp, where each is explained) and the batched one, so both take the same
// path for the same F.

namespace softcut::fem::corotational_limits {

// Fast path (an iteration) when det F > kFastPathDeterminant |F|_F^3 / 3^1.5; else signed SVD.
inline constexpr double kFastPathDeterminant = 1e-3;
// Newton-Schulz: used while |F^T F - I|_F^2 <= this (|E|_F <= 1/2), at most this many iterations,
// stopping after the update made with |E|_F^2 <= kNewtonSchulzConverged.
inline constexpr double kNewtonSchulzLargestSquaredError = 0.25;
inline constexpr double kNewtonSchulzConverged = 1e-12;
inline constexpr int kNewtonSchulzMaxIterations = 8;
// Higham's scaled Newton: stops after the update whose squared change is <= kHighamConverged;
// scales while the iteration is below kHighamScaledIterations and the squared change above
// kHighamUnscaledChange; gives up after kHighamMaxIterations.
inline constexpr double kHighamConverged = 1e-12;
inline constexpr double kHighamUnscaledChange = 1e-4;
inline constexpr int kHighamScaledIterations = 6;
inline constexpr int kHighamMaxIterations = 30;

}  // namespace softcut::fem::corotational_limits
