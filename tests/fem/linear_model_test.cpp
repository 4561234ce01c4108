// ElementModel::linear: plain linear elasticity (R = I). Its stiffness is the constant K0, so the
// backward Euler system matrix is constant between cuts: the cholmod solver reuses its factor
// and modifies it in place after a cut (the FEM issue's "direct factor in the linear-stiffness
// mode").
#include <gtest/gtest.h>

#include <random>

#include "softcut/fem/corotational_tet.h"
#include "softcut/fem/dirichlet_constraints.h"
#include "softcut/fem/edge_bisection.h"
#include "softcut/fem/fem_state.h"
#include "softcut/fem/fem_system.h"
#include "softcut/fem/integrator.h"
#include "softcut/fem/mesh_generators.h"
#include "softcut/fem/tet_rest_data.h"

namespace softcut::fem {
namespace {

const LameParameters kLame =
    lame_parameters(Material{.youngs_modulus = 1e4, .poisson_ratio = 0.45, .density = 1000});

TEST(LinearElementModel, ForcesAreMinusK0TimesTheDisplacementAndTheTangentIsK0) {
  const std::array<Vec3, 4> rest_corners{Vec3(0, 0, 0), Vec3(1, 0.1, 0), Vec3(0.2, 1, 0.1), Vec3(0.1, 0.2, 1)};
  const TetRestData rest = compute_tet_rest_data(rest_corners, kLame);
  const Matrix12 k0 = rest_stiffness_matrix(rest);
  TetPositions x0;
  for (int a = 0; a < 4; ++a) x0.col(a) = rest_corners[static_cast<std::size_t>(a)];
  // A large rotation plus a stretch: corotational forces would see only the stretch.
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(0.8, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  TetPositions x = rotation * x0 * 1.05;
  x.colwise() += Vec3(0.3, -0.2, 0.1);
  const Vector12 u = Eigen::Map<const Vector12>(TetPositions(x - x0).data());
  const CorotationalTetTangent linear =
      corotational_tet_tangent(rest, x, StiffnessMode::exact_tangent, ElementModel::linear);
  // Linear elasticity: f = -K0 u exactly up to rounding (entries ~1e4, |u| ~1: 1e-9 relative).
  EXPECT_LT((linear.forces + k0 * u).norm(), 1e-9 * (k0 * u).norm());
  EXPECT_LT((linear.stiffness - k0).norm(), 1e-12 * k0.norm());
  EXPECT_LT((corotational_tet_forces(rest, x, ElementModel::linear).forces - linear.forces).norm(),
            1e-12 * linear.forces.norm());
  // Not rotation-invariant: a pure rotation has elastic energy (the corotational model has none).
  TetPositions rotated = rotation * x0;
  EXPECT_GT(corotational_tet_forces(rest, rotated, ElementModel::linear).elastic_energy, 1.0);
  EXPECT_LT(corotational_tet_forces(rest, rotated).elastic_energy, 1e-9);
}

TEST(LinearElementModel, TheDirectFactorIsReusedBetweenStepsAndModifiedInPlaceAtACut) {
  TetMesh mesh = make_box_mesh(BoxMeshSpec{.max_corner = Vec3(2.0, 1.0, 1.0), .cells = {8, 4, 4}});
  TetMesh reference_mesh = mesh;
  FemSystemOptions options;
  options.material = Material{.youngs_modulus = 2e4, .poisson_ratio = 0.4, .density = 1000.0};
  options.element_model = ElementModel::linear;
  options.loads.gravity = Vec3(0, 0, -9.81);
  const auto run = [&](TetMesh& m, const std::string& solver, double cost_ratio) {
    FemSystem system(m, options);
    system.constraints().fix(m, nodes_in_box(m, Vec3(-1, -1, -1), Vec3(1e-9, 2, 2)));
    IntegratorOptions integrator_options;
    integrator_options.linear_solver = solver;
    integrator_options.linear_solver_options.max_modification_cost_ratio = cost_ratio;
    auto integrator = make_integrator("backward-euler", integrator_options);
    FemState state = make_rest_state(m);
    for (int k = 0; k < 3; ++k) integrator->step(system, state, 0.01);
    // A cut-like edit: an edge of the tet nearest the middle bisected.
    TetId middle = kInvalidTet;
    double nearest = 1e30;
    m.for_each_tet([&](TetId t, const TetNodes& nodes) {
      Vec3 centroid = Vec3::Zero();
      for (NodeId n : nodes) centroid += m.rest_position(n) / 4.0;
      if ((centroid - Vec3(1.0, 0.5, 0.5)).norm() < nearest) nearest = (centroid - Vec3(1.0, 0.5, 0.5)).norm(), middle = t;
    });
    const TopologyChange change = bisect_edge(m, edge_key_of(m.tet(middle), 0), 0.4);
    const TopologyUpdateReport report = system.apply_topology_change(change);
    carry_node_vector(change, state.positions);
    carry_node_vector(change, state.velocities);
    integrator->notify_topology_change(report.pattern_changed);
    for (int k = 0; k < 3; ++k) integrator->step(system, state, 0.01);
    return std::pair{state, integrator->linear_solver()->counters()};
  };
  const auto [state, counters] = run(mesh, "cholmod", 1e9);
  EXPECT_EQ(counters.numeric_factorizations, 1);  // one factorisation for six steps and a cut
  EXPECT_GE(counters.unchanged_matrix_reuses, 4);
  EXPECT_EQ(counters.factor_modifications, 1);
  EXPECT_EQ(counters.full_refactorizations, 0);
  // The same run with a solver that factorises every matrix from scratch: equal to rounding
  // (cond ~1e3, 1e-9 relative is loose).
  const auto [reference, unused] = run(reference_mesh, "eigen-ldlt", 1e9);
  (void)unused;
  EXPECT_LT((state.positions - reference.positions).norm(), 1e-9 * reference.positions.norm());
}

}  // namespace
}  // namespace softcut::fem
