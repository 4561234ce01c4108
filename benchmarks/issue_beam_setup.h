#pragma once
// The FEM issue's benchmark set-up (issue 3), shared by fem_benchmark.cpp and
// step_breakdown_benchmark.cpp: E = 1e4 Pa, nu = 0.45, rho = 1000 kg/m^3, gravity, assembly on
// two threads; on make_beam_mesh(n) cantilevers the x = 0 end is fixed; backward Euler with a
// PCG tolerance of 1e-6.

#include <string>

#include "softcut/fem/dirichlet_constraints.h"
#include "softcut/fem/fem_state.h"
#include "softcut/fem/fem_system.h"
#include "softcut/fem/integrator.h"
#include "softcut/fem/material.h"
#include "softcut/fem/mesh_generators.h"

namespace softcut::fem::benchmarks {

inline const Material kIssueMaterial{.youngs_modulus = 1e4, .poisson_ratio = 0.45, .density = 1000};

// Material, gravity along -z, two assembly threads.
inline FemSystemOptions issue_system_options() {
  FemSystemOptions options;
  options.material = kIssueMaterial;
  options.loads.gravity = Vec3(0, 0, -9.81);
  options.num_threads = 2;
  return options;
}

// The beam's clamped end: every node at x = 0.
inline void fix_beam_end(FemSystem& system, const TetMesh& beam) {
  system.constraints().fix(beam, nodes_in_box(beam, Vec3(-1, -1, -1), Vec3(1e-9, 2, 2)));
}

// The steps measured are those of the beam's first kStepsPerFall steps from rest (0.5 s at
// dt = 0.01 s); then it starts again from rest. A beam left to fall on would make the state
// measured depend on Google Benchmark's iteration count: at n = 4 (a thousand iterations) half the
// tets are inverted after 1 s (E = 1e4 Pa: the beam falls like a rope) and take the scalar SVD
// path, at n = 12 (forty-odd iterations) none is.
inline constexpr int kStepsPerFall = 50;

// The issue's PCG tolerance (relative residual), as in VegaFEM's reference runs.
inline constexpr double kIssuePcgTolerance = 1e-6;
// The relative residual of a direct solve: cholmod's solves of these systems reach 4e-16 to 1e-15,
// and PCG converges to 1e-14 without stalling (1e-15 it misses by a little at n = 12).
inline constexpr double kDirectAccuracyTolerance = 1e-14;

inline IntegratorOptions issue_integrator_options(const std::string& linear_solver) {
  IntegratorOptions options;
  options.linear_solver = linear_solver;
  options.linear_solver_options.relative_tolerance = kIssuePcgTolerance;
  return options;
}

}  // namespace softcut::fem::benchmarks
