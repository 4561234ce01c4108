#pragma once
// The lag of the incision behind the blade (Zhang et al. 2009, Fig. 12): along the blade's
// direction of motion, how far the farthest open incision point (cutting/incision.h) is behind
// the farthest edge the blade has crossed, near the surface and deep in the core (0 when the
// incision is open as far as the cut has reached). Non-progressive cutting lags everywhere,
// progressive nowhere (the front nodes ride on the blade), the hybrid only in the core. Measured
// against the crossings rather than the blade itself, so that a blade past a region (or outside
// the tissue) adds nothing.

#include <Eigen/Core>

#include <span>

#include "softcut/cutting/incision.h"

namespace softcut::coupling {

struct IncisionLag {
  double surface = 0.0;  // points on an edge or face with a node on the original surface
  double core = 0.0;     // points at least `kCoreDepth` edges from it
};

inline constexpr int kCoreDepth = 2;

// `depth`: cutting::surface_depth(original mesh, kCoreDepth); `positions`: node-major current
// positions (3 per node); `motion`: the blade's displacement over the step (the direction the lag
// is measured along). A part the blade has not crossed, or a blade that did not move, gives NaN.
IncisionLag incision_lag(std::span<const cutting::IncisionPoint> open,
                         std::span<const cutting::EdgeCrossing> crossings, std::span<const int> depth,
                         const Eigen::VectorXd& positions, const Eigen::Vector3d& motion);

}  // namespace softcut::coupling
