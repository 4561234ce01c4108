// Static validation against theory: the cantilever under gravity against Euler-Bernoulli, and the
// corotational beam under a heavy load keeping its volume where plain linear FEM inflates it.

#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>

#include <cmath>
#include <vector>

#include "beam_systems.h"
#include "softcut/fem/fem_state.h"
#include "softcut/fem/integrator.h"

namespace softcut::fem {
namespace {

double deformed_volume(const TetMesh& mesh, const Eigen::VectorXd& x) {
  double volume = 0.0;
  mesh.for_each_tet([&](TetId, const TetNodes& n) {
    volume += signed_tet_volume(x.segment<3>(3 * n[0]), x.segment<3>(3 * n[1]), x.segment<3>(3 * n[2]),
                                x.segment<3>(3 * n[3]));
  });
  return volume;
}

using testing::quasi_static_tip_deflection;

// Euler-Bernoulli: delta = w L^4 / (8 E I), w = rho g A, A = 1, I = 1/12, L = 10. E = 1e9 makes
// delta = 0.147 m = 1.5% of L, so geometric nonlinearity changes it by ~(delta/L)^2 = 2e-4.
// nu = 0: the clamp then does not stiffen the section, and the shear (Timoshenko) correction is
// E / (3 kappa G L^2) = 0.8%, part of the 3% budget. Linear tets are stiff in bending (the error
// falls like 1/n^2: measured 44%, 17%, 4.4%, 1.6% for n = 2, 4, 8, 12), so the 3% bound needs
// the n = 12 mesh (103680 tets, a few seconds).
TEST(CantileverBeam, QuasiStaticTipDeflectionConvergesToEulerBernoulli) {
  const Material material{.youngs_modulus = 1e9, .poisson_ratio = 0.0, .density = 1000};
  const double gravity = 9.81;
  const double euler_bernoulli = material.density * gravity * 1.0 * std::pow(10.0, 4) /
                                 (8.0 * material.youngs_modulus / 12.0);
  double previous_error = INFINITY;
  double error = INFINITY;
  for (int cells_across : {2, 4, 8, 12}) {
    const double deflection = quasi_static_tip_deflection(cells_across, material, gravity);
    error = std::abs(deflection - euler_bernoulli) / euler_bernoulli;
    EXPECT_LT(error, previous_error) << "n = " << cells_across << ": error must fall under refinement";
    previous_error = error;
    std::printf("cantilever n = %d: tip deflection %.6g m, Euler-Bernoulli %.6g m, error %.2f%%\n",
                cells_across, deflection, euler_bernoulli, 100 * error);
  }
  EXPECT_LT(error, 0.03);
}

// Heavy load: gravity scaled so the linear FEM tip deflection is 0.6 L (linear, so one solve at a
// unit load and a rescale give it exactly). Plain linear FEM moves nodes
// along straight lines, stretching the rotated part of the beam: its volume grows by ~(rotation
// angle)^2 / 2. The corotational beam (load applied in increments, quasi-static Newton) bends
// with no such spurious stretch. Volume ratios measured: linear 1.42, corotational 1.001.
TEST(LargeRotation, CorotationalBeamKeepsItsVolumeWhereLinearFemInflatesIt) {
  const TetMesh mesh = make_beam_mesh(1);
  const Material material{.youngs_modulus = 1e6, .poisson_ratio = 0.3, .density = 1000};
  const double rest_volume = mesh.total_volume();
  const double unit_gravity = 1.0;

  // Plain linear FEM: K0 u = f_ext on the free dofs (K0 = the stiffness at rest).
  FemSystemOptions options;
  options.material = material;
  options.loads.gravity = Vec3(0, 0, -unit_gravity);
  const auto linear_system = testing::make_clamped_system(mesh, options);
  const Eigen::VectorXd rest = make_rest_state(mesh).positions;
  SparseMatrix stiffness = linear_system->assembler().pattern().make_matrix();
  ElasticForces at_rest;
  linear_system->assembler().assemble_tangent(rest, StiffnessMode::warped, at_rest, stiffness);
  const Eigen::VectorXd mask = linear_system->constrained_dof_mask();
  std::vector<int> free_dofs;
  for (Eigen::Index i = 0; i < mask.size(); ++i)
    if (mask(i) == 0.0) free_dofs.push_back(static_cast<int>(i));
  std::vector<int> reduced_index(static_cast<std::size_t>(mask.size()), -1);
  for (std::size_t k = 0; k < free_dofs.size(); ++k) reduced_index[static_cast<std::size_t>(free_dofs[k])] = static_cast<int>(k);
  std::vector<Eigen::Triplet<double>> triplets;
  for (int row = 0; row < stiffness.outerSize(); ++row)
    for (SparseMatrix::InnerIterator it(stiffness, row); it; ++it)
      if (reduced_index[static_cast<std::size_t>(row)] >= 0 && reduced_index[static_cast<std::size_t>(it.col())] >= 0)
        triplets.emplace_back(reduced_index[static_cast<std::size_t>(row)],
                              reduced_index[static_cast<std::size_t>(it.col())], it.value());
  Eigen::SparseMatrix<double> reduced(static_cast<Eigen::Index>(free_dofs.size()),
                                      static_cast<Eigen::Index>(free_dofs.size()));
  reduced.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::VectorXd reduced_load(static_cast<Eigen::Index>(free_dofs.size()));
  for (std::size_t k = 0; k < free_dofs.size(); ++k)
    reduced_load(static_cast<Eigen::Index>(k)) = linear_system->external_forces()(free_dofs[k]);
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(reduced);
  ASSERT_EQ(ldlt.info(), Eigen::Success);
  const Eigen::VectorXd reduced_displacement = ldlt.solve(reduced_load);
  Eigen::VectorXd unit_positions = rest;
  for (std::size_t k = 0; k < free_dofs.size(); ++k)
    unit_positions(free_dofs[k]) += reduced_displacement(static_cast<Eigen::Index>(k));
  const double load_scale = 6.0 / -testing::mean_z_displacement_at(mesh, unit_positions, 10.0);
  const Eigen::VectorXd linear_positions = rest + load_scale * (unit_positions - rest);
  const double linear_tip = -testing::mean_z_displacement_at(mesh, linear_positions, 10.0);
  const double gravity = load_scale * unit_gravity;

  // Corotational, the same load in 20 increments.
  FemState state = make_rest_state(mesh);
  const auto integrator = make_integrator("quasi-static");
  for (int increment = 1; increment <= 20; ++increment) {
    FemSystemOptions step_options = options;
    step_options.stiffness_mode = StiffnessMode::exact_tangent;
    step_options.loads.gravity = Vec3(0, 0, -gravity * increment / 20.0);
    const auto system = testing::make_clamped_system(mesh, step_options);
    const StepReport report = integrator->step(*system, state, 1.0);
    ASSERT_TRUE(report.converged) << "increment " << increment;
  }
  const double corotational_tip = -testing::mean_z_displacement_at(mesh, state.positions, 10.0);
  EXPECT_GT(corotational_tip, 1.0);  // a large deflection: the test exercises large rotations
  EXPECT_LT(corotational_tip, linear_tip);  // the bent beam shortens its lever arm

  const double linear_ratio = deformed_volume(mesh, linear_positions) / rest_volume;
  const double corotational_ratio = deformed_volume(mesh, state.positions) / rest_volume;
  std::printf("volume ratio: linear %.4f, corotational %.4f (tips %.3f, %.3f m)\n", linear_ratio,
              corotational_ratio, linear_tip, corotational_tip);
  EXPECT_GT(linear_ratio, 1.2);                         // visibly inflated
  EXPECT_NEAR(corotational_ratio, 1.0, 0.01);           // kept to 1% (nu = 0.3 allows small changes)
  EXPECT_LT(std::abs(corotational_ratio - 1.0), 0.25 * (linear_ratio - 1.0));
}

}  // namespace
}  // namespace softcut::fem
