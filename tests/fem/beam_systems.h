#pragma once
// Cantilever beams for the integrator and solver tests: a box mesh along x, clamped at x = 0.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <optional>

#include "softcut/fem/fem_state.h"
#include "softcut/fem/fem_system.h"
#include "softcut/fem/integrator.h"
#include "softcut/fem/mesh_generators.h"

namespace softcut::fem::testing {

// A beam [0, length] x [0, width] x [0, width] with cells along x and `cells_across` across.
inline TetMesh make_test_beam(double length, double width, int cells_along, int cells_across) {
  return make_box_mesh(BoxMeshSpec{.min_corner = Vec3(0, 0, 0),
                                   .max_corner = Vec3(length, width, width),
                                   .cells = {cells_along, cells_across, cells_across}});
}

// A system on `mesh` with every node at x = 0 fixed at its rest position.
inline std::unique_ptr<FemSystem> make_clamped_system(const TetMesh& mesh, const FemSystemOptions& options) {
  auto system = std::make_unique<FemSystem>(mesh, options);
  const auto clamped = nodes_in_box(mesh, Vec3(-1e30, -1e30, -1e30), Vec3(1e-9, 1e30, 1e30));
  system->constraints().fix(mesh, clamped);
  return system;
}

// Mean z displacement of the nodes at x = x_end.
inline double mean_z_displacement_at(const TetMesh& mesh, const Eigen::VectorXd& positions, double x_end) {
  double sum = 0.0;
  int count = 0;
  for (std::size_t node = 0; node < mesh.num_nodes(); ++node) {
    const Vec3& rest = mesh.rest_position(static_cast<NodeId>(node));
    if (rest.x() < x_end - 1e-9) continue;
    sum += positions(3 * static_cast<Eigen::Index>(node) + 2) - rest.z();
    ++count;
  }
  return sum / count;
}

// Tip deflection of the 10 x 1 x 1 beam (make_beam_mesh) clamped at x = 0 under gravity -z,
// solved quasi-statically (Newton to equilibrium, exact tangent).
inline double quasi_static_tip_deflection(int cells_across, const Material& material, double gravity) {
  const TetMesh mesh = make_beam_mesh(cells_across);
  FemSystemOptions options;
  options.material = material;
  options.stiffness_mode = StiffnessMode::exact_tangent;
  options.loads.gravity = Vec3(0, 0, -gravity);
  const auto system = make_clamped_system(mesh, options);
  IntegratorOptions integrator_options;
  integrator_options.newton_tolerance = 1e-7;  // deflection needed to ~1e-4 only
  const auto integrator = make_integrator("quasi-static", integrator_options);
  FemState state = make_rest_state(mesh);
  const StepReport report = integrator->step(*system, state, 1.0);
  EXPECT_TRUE(report.converged) << "n = " << cells_across;
  return -mean_z_displacement_at(mesh, state.positions, 10.0);
}

// Extremes: nearly incompressible (nu 0.49, 0.499), E from 1e2 to 1e9 Pa, dt from 1e-5 to
// 1e-1 s. Three linearised backward Euler steps under gravity from rest stay finite and bounded
// by twice the backward Euler free-fall distance g h^2 n (n + 1) / 2 (the elastic forces only
// resist the fall).
struct Extreme {
  double poisson_ratio, youngs_modulus, dt;
};

inline void expect_bounded(const Extreme& extreme, std::optional<double>* reciprocal_condition = nullptr,
                           const char* integrator_name = "backward-euler") {
  const TetMesh mesh = make_test_beam(1.0, 0.2, 10, 2);
  FemSystemOptions options;
  options.material = {.youngs_modulus = extreme.youngs_modulus, .poisson_ratio = extreme.poisson_ratio,
                      .density = 1000};
  options.loads.gravity = Vec3(0, 0, -9.81);
  const auto system = make_clamped_system(mesh, options);
  FemState state = make_rest_state(mesh);
  const Eigen::VectorXd rest = state.positions;
  auto integrator = make_integrator(integrator_name);
  constexpr int kSteps = 3;
  for (int step = 0; step < kSteps; ++step) integrator->step(*system, state, extreme.dt);
  ASSERT_TRUE(state.positions.allFinite());
  ASSERT_TRUE(state.velocities.allFinite());
  const double free_fall = 9.81 * extreme.dt * extreme.dt * kSteps * (kSteps + 1) / 2.0;
  EXPECT_LE((state.positions - rest).cwiseAbs().maxCoeff(), 2.0 * free_fall)
      << integrator_name << ": nu " << extreme.poisson_ratio << " E " << extreme.youngs_modulus << " dt " << extreme.dt;
  if (reciprocal_condition != nullptr) *reciprocal_condition = integrator->linear_solver()->reciprocal_condition_estimate();
}

}  // namespace softcut::fem::testing
