// Global assembly: pattern, patch test, serial vs threaded, mass, and the assembled tangent
// against finite differences on whole meshes.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <utility>

#include "softcut/fem/corotational_assembler.h"
#include "softcut/fem/corotational_tet_batch.h"
#include "softcut/fem/fem_state.h"
#include "softcut/fem/fem_system.h"
#include "softcut/fem/integrator.h"
#include "softcut/fem/mass_matrix.h"
#include "softcut/fem/mesh_generators.h"
#include "softcut/fem/tet_coloring.h"

namespace softcut::fem {
namespace {

const Material kMaterial{.youngs_modulus = 1e4, .poisson_ratio = 0.45, .density = 1000};

TetMesh small_box() {
  return make_box_mesh(BoxMeshSpec{.min_corner = Vec3(0, 0, 0), .max_corner = Vec3(1.0, 0.7, 0.5),
                                   .cells = {4, 3, 3}});
}

Eigen::VectorXd randomly_deformed(const TetMesh& mesh, unsigned seed, double noise) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(0.8, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  Eigen::VectorXd x = make_rest_state(mesh).positions;
  for (Eigen::Index node = 0; node < x.size() / 3; ++node) {
    const Vec3 p = x.segment<3>(3 * node);
    x.segment<3>(3 * node) = rotation * Vec3(1.2 * p.x(), p.y() + 0.3 * p.x() * p.x(), 0.9 * p.z()) +
                             noise * Vec3(uniform(rng), uniform(rng), uniform(rng));
  }
  return x;
}

TEST(StiffnessPattern, IsSymmetricWithDiagonalsAndTetEntriesPointingAtTheirOwnRowAndColumn) {
  const TetMesh mesh = small_box();
  const StiffnessPattern pattern(mesh);
  const auto& rows = pattern.row_offsets();
  const auto& columns = pattern.column_indices();
  ASSERT_EQ(pattern.num_dofs(), static_cast<int>(3 * mesh.num_nodes()));
  std::vector<int> row_of_entry(columns.size());
  for (int row = 0; row < pattern.num_dofs(); ++row) {
    for (int e = rows[row]; e < rows[row + 1]; ++e) row_of_entry[e] = row;
    EXPECT_EQ(columns[pattern.diagonal_entry(row)], row);
  }
  for (int e = 0; e < pattern.num_entries(); ++e) {
    const int t = pattern.transposed_entry(e);
    EXPECT_EQ(row_of_entry[t], columns[e]);
    EXPECT_EQ(columns[t], row_of_entry[e]);
  }
  mesh.for_each_tet([&](TetId tet, const TetNodes& nodes) {
    const auto& entries = pattern.tet_entries(tet);
    for (int c = 0; c < 12; ++c)
      for (int r = 0; r < 12; ++r) {
        const int e = entries[c * 12 + r];
        ASSERT_EQ(row_of_entry[e], 3 * nodes[r / 3] + r % 3);
        ASSERT_EQ(columns[e], 3 * nodes[c / 3] + c % 3);
      }
  });
}

TEST(TetColoring, NoTwoTetsOfAColourShareANode) {
  const TetMesh mesh = small_box();
  const TetColoring coloring = color_tets(mesh);
  std::size_t colored = 0;
  for (const auto& tets : coloring.tets_of_color) {
    std::set<NodeId> used;
    for (TetId tet : tets)
      for (NodeId node : mesh.tet(tet)) EXPECT_TRUE(used.insert(node).second);
    colored += tets.size();
  }
  EXPECT_EQ(colored, mesh.num_tets());
}

// Patch test: an affine deformation x = A X + b gives every tet the same F, hence the same
// stress, and the assembled elastic force vanishes at every interior node (the element forces
// of a constant stress field cancel). Tolerance 1e-10 of the force scale: rounding only.
TEST(CorotationalAssembler, PatchTestAffineDeformationGivesConstantStressAndBalancedInterior) {
  const TetMesh mesh = small_box();
  const ElasticBody body(mesh, kMaterial);
  const CorotationalAssembler assembler(body);
  Eigen::Matrix3d affine;
  affine << 1.05, 0.02, -0.01, 0.03, 0.97, 0.04, 0.0, -0.02, 1.02;
  const Vec3 offset(0.3, -0.1, 2.0);
  Eigen::VectorXd x = make_rest_state(mesh).positions;
  for (Eigen::Index node = 0; node < x.size() / 3; ++node)
    x.segment<3>(3 * node) = affine * x.segment<3>(3 * node) + offset;

  ElasticForces forces;
  assembler.assemble_forces(x, forces);
  const double force_scale = forces.forces.cwiseAbs().maxCoeff();
  ASSERT_GT(force_scale, 0.0);

  const Eigen::Matrix3d expected_f = affine;
  double energy_density = -1.0;
  mesh.for_each_tet([&](TetId tet, const TetNodes& nodes) {
    const TetRestData& rest = body.rest_data(tet);
    EXPECT_LT((deformation_gradient(rest, gather_tet_positions(nodes, x)) - expected_f).norm(), 1e-12);
    const double density = forces.tet_energies[tet] / rest.volume;
    if (energy_density < 0) energy_density = density;
    EXPECT_NEAR(density, energy_density, 1e-10 * energy_density);
  });
  const std::vector<bool> surface = mesh.surface_node_flags();
  int interior = 0;
  for (std::size_t node = 0; node < mesh.num_nodes(); ++node) {
    if (surface[node]) continue;
    ++interior;
    EXPECT_LT(forces.forces.segment<3>(3 * static_cast<Eigen::Index>(node)).norm(), 1e-10 * force_scale);
  }
  EXPECT_GT(interior, 0);
  EXPECT_LT(forces.forces.reshaped(3, forces.forces.size() / 3).rowwise().sum().norm(), 1e-10 * force_scale);

  // Small strain: the corotational stress equals Hooke's law on the symmetric strain to first order.
  const TetMesh single = make_box_mesh(BoxMeshSpec{.cells = {1, 1, 1}});
  const double t = 1e-7;
  Eigen::Matrix3d gradient;
  gradient << 0.3, 0.1, -0.2, 0.1, -0.4, 0.25, -0.2, 0.25, 0.5;  // symmetric displacement gradient
  const TetRestData rest = compute_tet_rest_data(
      {single.rest_position(0), single.rest_position(1), single.rest_position(3), single.rest_position(4)},
      body.lame());
  TetPositions deformed;
  const std::array<NodeId, 4> nodes{0, 1, 3, 4};
  for (int a = 0; a < 4; ++a) {
    const Vec3 p = single.rest_position(nodes[a]);
    deformed.col(a) = p + t * gradient * p;
  }
  const Vector12 force = corotational_tet_forces(rest, deformed).forces;
  const Eigen::Matrix3d cauchy = 2 * body.lame().mu * t * gradient +
                                 body.lame().lambda * t * gradient.trace() * Eigen::Matrix3d::Identity();
  for (int a = 0; a < 4; ++a) {
    const Vec3 expected = -rest.volume * cauchy * rest.shape_gradients().row(a).transpose();
    EXPECT_LT((force.segment<3>(3 * a) - expected).norm(), 1e-6 * expected.norm() + 1e-18);
  }
}

class AssemblyModes : public ::testing::TestWithParam<StiffnessMode> {};

TEST_P(AssemblyModes, ThreadedAssemblyGivesBitwiseTheSerialResult) {
  const TetMesh mesh = small_box();
  const ElasticBody body(mesh, kMaterial);
  CorotationalAssembler assembler(body);
  const Eigen::VectorXd x = randomly_deformed(mesh, 1, 0.03);
  ElasticForces serial_forces;
  SparseMatrix serial = assembler.pattern().make_matrix();
  assembler.assemble_tangent(x, GetParam(), serial_forces, serial);
  EXPECT_GT(serial.norm(), 0.0);
  for (int threads : {2, 3}) {
    assembler.set_num_threads(threads);
    ElasticForces threaded_forces;
    SparseMatrix threaded = assembler.pattern().make_matrix();
    assembler.assemble_tangent(x, GetParam(), threaded_forces, threaded);
    EXPECT_EQ(serial_forces.forces, threaded_forces.forces) << threads << " threads";
    EXPECT_EQ(serial_forces.elastic_energy, threaded_forces.elastic_energy) << threads << " threads";
    EXPECT_EQ(serial_forces.tet_energies, threaded_forces.tet_energies) << threads << " threads";
    for (int e = 0; e < serial.nonZeros(); ++e)
      ASSERT_EQ(serial.valuePtr()[e], threaded.valuePtr()[e]) << threads << " threads, entry " << e;
    ElasticForces forces_only;
    assembler.assemble_forces(x, forces_only);
    EXPECT_EQ(serial_forces.forces, forces_only.forces) << threads << " threads";
  }
  EXPECT_THROW(assembler.set_num_threads(0), std::invalid_argument);
}

// A beam of 16896 tets, above the size at which two threads cut the work into 8 chunks, plus a
// node no tet uses. The outputs start as NaN: every entry must be written (rows are cleared by
// the first tet of their node, an idle node's rows and force by the call), and the result must
// be the serial one bitwise for any number of threads and chunks.
TEST_P(AssemblyModes, ManyChunksOverwriteStaleValuesAndGiveBitwiseTheSerialResult) {
  TetMesh mesh = make_box_mesh(BoxMeshSpec{.min_corner = Vec3(0, 0, 0), .max_corner = Vec3(2.0, 1.0, 0.7),
                                           .cells = {16, 16, 11}});
  const NodeId idle = mesh.add_node(Vec3(3.0, 0.0, 0.0));
  const ElasticBody body(mesh, kMaterial);
  CorotationalAssembler assembler(body);
  const Eigen::VectorXd x = randomly_deformed(mesh, 3, 0.01);
  const auto stale_matrix = [&] {
    SparseMatrix matrix = assembler.pattern().make_matrix();
    std::fill(matrix.valuePtr(), matrix.valuePtr() + matrix.nonZeros(), std::numeric_limits<double>::quiet_NaN());
    return matrix;
  };
  ElasticForces serial_forces;
  serial_forces.forces = Eigen::VectorXd::Constant(x.size(), std::numeric_limits<double>::quiet_NaN());
  SparseMatrix serial = stale_matrix();
  ASSERT_EQ(assembler.num_chunks(), 1);
  assembler.assemble_tangent(x, GetParam(), serial_forces, serial);
  for (int e = 0; e < serial.nonZeros(); ++e) ASSERT_TRUE(std::isfinite(serial.valuePtr()[e])) << "entry " << e;
  ASSERT_TRUE(serial_forces.forces.allFinite());
  EXPECT_EQ(serial_forces.forces.segment<3>(3 * idle), Vec3::Zero());
  const int idle_diagonal = assembler.pattern().diagonal_entry(3 * idle);
  EXPECT_EQ(serial.valuePtr()[idle_diagonal], 0.0);
  for (const auto& [threads, chunks] : {std::pair{2, 8}, std::pair{3, 3}}) {
    assembler.set_num_threads(threads);
    EXPECT_EQ(assembler.num_chunks(), chunks) << threads << " threads";
    for (int call = 0; call < 2; ++call) {  // the second call reuses the team's threads
      ElasticForces threaded_forces;
      threaded_forces.forces = Eigen::VectorXd::Constant(x.size(), std::numeric_limits<double>::quiet_NaN());
      SparseMatrix threaded = stale_matrix();
      assembler.assemble_tangent(x, GetParam(), threaded_forces, threaded);
      EXPECT_EQ(serial_forces.forces, threaded_forces.forces) << threads << " threads";
      EXPECT_EQ(serial_forces.elastic_energy, threaded_forces.elastic_energy) << threads << " threads";
      EXPECT_EQ(serial_forces.inverted_tets, threaded_forces.inverted_tets) << threads << " threads";
      for (int e = 0; e < serial.nonZeros(); ++e)
        ASSERT_EQ(serial.valuePtr()[e], threaded.valuePtr()[e]) << threads << " threads, entry " << e;
    }
  }
}

// The step's form of the tangent: W = w K and W v from the same pass. Tolerances: an entry of W
// summed from w K_e (w entering through the element volume) differs from w (sum K_e) by a few
// roundings of the entry's terms (~20 tets per node), far below 1e-14 of the largest entry; W v
// summed per element differs from the row products by rounding of the same order, 1e-12 of
// |W| |v| leaves a wide margin. The forces and energy are those of assemble_tangent, bitwise.
TEST_P(AssemblyModes, WeightedTangentIsWeightTimesKAndGivesKTimesVelocity) {
  const TetMesh mesh = small_box();
  const ElasticBody body(mesh, kMaterial);
  CorotationalAssembler assembler(body);
  const Eigen::VectorXd x = randomly_deformed(mesh, 4, 0.03);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::VectorXd v(x.size());
  for (Eigen::Index i = 0; i < v.size(); ++i) v(i) = uniform(rng);
  ElasticForces forces;
  SparseMatrix stiffness = assembler.pattern().make_matrix();
  assembler.assemble_tangent(x, GetParam(), forces, stiffness);
  const double weight = 0.01 * 0.1 + 0.01 * 0.01;  // h beta + h^2
  const Eigen::VectorXd expected_product = weight * (stiffness * v);
  const double largest = stiffness.coeffs().cwiseAbs().maxCoeff();

  ElasticForces serial_forces;
  SparseMatrix serial = assembler.pattern().make_matrix();
  Eigen::VectorXd serial_product;
  assembler.assemble_weighted_tangent(x, v, GetParam(), weight, serial_forces, serial, serial_product);
  EXPECT_EQ(serial_forces.forces, forces.forces);
  EXPECT_EQ(serial_forces.elastic_energy, forces.elastic_energy);
  for (int e = 0; e < serial.nonZeros(); ++e)
    ASSERT_NEAR(serial.valuePtr()[e], weight * stiffness.valuePtr()[e], 1e-14 * weight * largest) << "entry " << e;
  ASSERT_EQ(serial_product.size(), v.size());
  EXPECT_LT((serial_product - expected_product).norm(), 1e-12 * weight * largest * v.norm());
  EXPECT_GT(expected_product.norm(), 1e-3 * weight * largest * v.norm());  // not a comparison of zeros

  for (int threads : {2, 3}) {
    assembler.set_num_threads(threads);
    ElasticForces threaded_forces;
    SparseMatrix threaded = assembler.pattern().make_matrix();
    Eigen::VectorXd threaded_product;
    assembler.assemble_weighted_tangent(x, v, GetParam(), weight, threaded_forces, threaded, threaded_product);
    EXPECT_EQ(serial_product, threaded_product) << threads << " threads";
    EXPECT_EQ(serial_forces.forces, threaded_forces.forces) << threads << " threads";
    for (int e = 0; e < serial.nonZeros(); ++e)
      ASSERT_EQ(serial.valuePtr()[e], threaded.valuePtr()[e]) << threads << " threads, entry " << e;
  }
  Eigen::VectorXd product;
  EXPECT_THROW(assembler.assemble_weighted_tangent(x, v.head(v.size() - 3), GetParam(), weight, forces, serial, product),
               std::invalid_argument);
  SparseMatrix wrong(3, 3);
  EXPECT_THROW(assembler.assemble_weighted_tangent(x, v, GetParam(), weight, forces, wrong, product),
               std::invalid_argument);
}

// The batch kernel's weighted stiffness W = w K and W v, on lanes computed in the batch and on an
// inverted tet (which the scalar kernel computes): the weighted entries are the unweighted ones
// times the weight to a few units in the last place (w enters through the element volume, a
// product in another place: 1e-15 of |W|); W v equals the lane's W times its velocities to
// rounding (12 terms: 1e-13 of |W| |v|).
TEST(CorotationalTetBatch, WeightedStiffnessAndStiffnessTimesVelocity) {
  const TetMesh mesh = small_box();
  const ElasticBody body(mesh, kMaterial);
  const Eigen::VectorXd x = randomly_deformed(mesh, 6, 0.03);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  TetBatchInput input;
  input.size = kTetBatchWidth;
  for (int lane = 0; lane < kTetBatchWidth; ++lane) {
    const TetId tet = static_cast<TetId>(5 * lane);
    input.rest[static_cast<std::size_t>(lane)] = &body.rest_data(tet);
    input.positions[static_cast<std::size_t>(lane)] = gather_tet_positions(mesh.tet(tet), x);
    for (int r = 0; r < 12; ++r) input.velocities[static_cast<std::size_t>(lane)](r) = uniform(rng);
  }
  // Lane 3 inverted: its first node mirrored through the opposite face's plane.
  TetPositions& inverted = input.positions[3];
  const Vec3 normal = (inverted.col(2) - inverted.col(1)).cross(inverted.col(3) - inverted.col(1)).normalized();
  inverted.col(0) -= 2.0 * normal.dot(inverted.col(0) - inverted.col(1)) * normal;
  for (StiffnessMode mode : {StiffnessMode::warped, StiffnessMode::exact_tangent}) {
    CorotationalTetBatch plain, weighted;
    corotational_tet_tangent_batch(input, mode, ElementModel::corotational, plain);
    ASSERT_TRUE(plain.used_scalar_kernel[3]);
    ASSERT_FALSE(plain.used_scalar_kernel[0]);
    TetBatchInput with_weight = input;
    with_weight.stiffness_weight = 0.37;
    with_weight.with_velocities = true;
    corotational_tet_tangent_batch(with_weight, mode, ElementModel::corotational, weighted);
    for (int lane = 0; lane < kTetBatchWidth; ++lane) {
      const Matrix12 stiffness = weighted.lane(lane).stiffness;
      for (int e = 0; e < 144; ++e)
        ASSERT_NEAR(weighted.stiffness[e][lane], plain.stiffness[e][lane] * 0.37, 1e-15 * stiffness.norm())
            << "lane " << lane << ", entry " << e;
      Vector12 product;
      for (int r = 0; r < 12; ++r) product(r) = weighted.stiffness_times_velocity[r][lane];
      const Vector12 expected = stiffness * input.velocities[static_cast<std::size_t>(lane)];
      EXPECT_LT((product - expected).norm(), 1e-13 * stiffness.norm() * input.velocities[static_cast<std::size_t>(lane)].norm())
          << "lane " << lane;
      EXPECT_EQ(weighted.lane(lane).forces, plain.lane(lane).forces) << "lane " << lane;
    }
  }
}

// The linearised backward Euler step, which forms its system from assemble_weighted_tangent, against
// the step written out from assemble_tangent (Baraff & Witkin 1998 with Rayleigh damping):
//   ((1 + h alpha) M + (h beta + h^2) K) dv = h (f + f_ext - alpha M v - (beta + h) K v),
// with both damping coefficients non-zero (so the weighted product's beta term is exercised), the
// consistent mass too, no constraints (M makes the matrix positive definite), solved with CHOLMOD
// in the step and Eigen's LDL^T here. Tolerance 1e-9 of |dv|: two direct solves of a system with
// condition ~1e4 agree to ~1e-12; a wrong term (e.g. K v weighted by h^2 only) moves dv by
// h beta / (h beta + h^2) = 10% of that term, far above.
TEST(CorotationalAssembler, WeightedTangentGivesTheBackwardEulerStepWrittenOut) {
  const TetMesh mesh = small_box();
  for (MassModel mass_model : {MassModel::lumped, MassModel::consistent}) {
    FemSystemOptions options;
    options.material = kMaterial;
    options.mass_model = mass_model;
    options.stiffness_mode = StiffnessMode::exact_tangent;
    options.damping = {.mass_coefficient = 0.7, .stiffness_coefficient = 0.1};
    options.loads.gravity = Vec3(0, 0, -9.81);
    options.num_threads = 2;
    const FemSystem system(mesh, options);
    FemState state = make_rest_state(mesh);
    state.positions = randomly_deformed(mesh, 8, 0.02);
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> uniform(-0.5, 0.5);
    for (Eigen::Index i = 0; i < state.velocities.size(); ++i) state.velocities(i) = uniform(rng);
    const double h = 0.01, alpha = 0.7, beta = 0.1;

    ElasticForces forces;
    SparseMatrix stiffness = system.assembler().pattern().make_matrix();
    system.assembler().assemble_tangent(state.positions, StiffnessMode::exact_tangent, forces, stiffness);
    const Eigen::VectorXd& v = state.velocities;
    const Eigen::VectorXd mv = system.mass().apply(v);
    SparseMatrix a = (h * beta + h * h) * stiffness;
    if (mass_model == MassModel::lumped) {
      for (int dof = 0; dof < a.rows(); ++dof) a.coeffRef(dof, dof) += (1.0 + h * alpha) * system.mass().lumped()(dof);
    } else {
      a += (1.0 + h * alpha) * system.mass().consistent();
    }
    const Eigen::VectorXd rhs =
        h * (forces.forces + system.external_forces() - alpha * mv - (beta + h) * (stiffness * v));
    const Eigen::SimplicialLDLT<SparseMatrix> solver(a);
    ASSERT_EQ(solver.info(), Eigen::Success);
    const Eigen::VectorXd expected_dv = solver.solve(rhs);

    FemState stepped = state;
    IntegratorOptions integrator_options;
    integrator_options.linear_solver = "cholmod";
    make_integrator("backward-euler", integrator_options)->step(system, stepped, h);
    const Eigen::VectorXd dv = stepped.velocities - state.velocities;
    EXPECT_LT((dv - expected_dv).norm(), 1e-9 * expected_dv.norm()) << "mass model " << static_cast<int>(mass_model);
    EXPECT_LT((stepped.positions - (state.positions + h * stepped.velocities)).norm(), 1e-14 * state.positions.norm());
  }
}

TEST_P(AssemblyModes, AssembledStiffnessIsSymmetricAndAnnihilatesRigidModesAtRest) {
  const TetMesh mesh = small_box();
  const ElasticBody body(mesh, kMaterial);
  const CorotationalAssembler assembler(body);
  const Eigen::VectorXd rest = make_rest_state(mesh).positions;
  ElasticForces forces;
  SparseMatrix stiffness = assembler.pattern().make_matrix();
  assembler.assemble_tangent(rest, GetParam(), forces, stiffness);
  EXPECT_LT((SparseMatrix(stiffness.transpose()) - stiffness).norm(), 1e-12 * stiffness.norm());
  for (int k = 0; k < 3; ++k) {
    Eigen::VectorXd translation = Eigen::VectorXd::Zero(rest.size());
    Eigen::VectorXd rotation = Eigen::VectorXd::Zero(rest.size());
    for (Eigen::Index node = 0; node < rest.size() / 3; ++node) {
      translation(3 * node + k) = 1.0;
      rotation.segment<3>(3 * node) = Vec3::Unit(k).cross(Vec3(rest.segment<3>(3 * node)));
    }
    EXPECT_LT((stiffness * translation).norm(), 1e-10 * stiffness.norm() * translation.norm());
    EXPECT_LT((stiffness * rotation).norm(), 1e-10 * stiffness.norm() * rotation.norm());
  }
}

INSTANTIATE_TEST_SUITE_P(BothModes, AssemblyModes,
                         ::testing::Values(StiffnessMode::warped, StiffnessMode::exact_tangent));

// Directional finite differences on the whole mesh: f(x + h d) - f(x - h d) = -2 h K d and
// E(x + h d) - E(x - h d) = -2 h f . d, with random directions d. Same step/tolerance reasoning
// as the element test.
TEST(CorotationalAssembler, GlobalForceAndExactTangentMatchFiniteDifferences) {
  const TetMesh mesh = small_box();
  const ElasticBody body(mesh, kMaterial);
  const CorotationalAssembler assembler(body);
  const Eigen::VectorXd x = randomly_deformed(mesh, 2, 0.02);
  ElasticForces at_x, plus, minus;
  SparseMatrix stiffness = assembler.pattern().make_matrix();
  assembler.assemble_tangent(x, StiffnessMode::exact_tangent, at_x, stiffness);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const double h = 1e-6 * 0.1;  // cells are ~0.2 m
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd direction(x.size());
    for (Eigen::Index i = 0; i < x.size(); ++i) direction(i) = uniform(rng);
    assembler.assemble_forces(x + h * direction, plus);
    assembler.assemble_forces(x - h * direction, minus);
    const Eigen::VectorXd force_difference = -(plus.forces - minus.forces) / (2 * h);
    const Eigen::VectorXd tangent_action = stiffness * direction;
    EXPECT_LT((force_difference - tangent_action).norm() / tangent_action.norm(), 1e-6);
    const double energy_difference = -(plus.elastic_energy - minus.elastic_energy) / (2 * h);
    EXPECT_NEAR(energy_difference, at_x.forces.dot(direction), 1e-6 * std::abs(at_x.forces.dot(direction)));
  }
}

TEST(MassMatrix, LumpedAndConsistentAgreeOnTotalsAndRowSums) {
  const TetMesh mesh = small_box();
  const ElasticBody body(mesh, kMaterial);
  const StiffnessPattern pattern(mesh);
  const MassMatrix lumped(body, pattern, MassModel::lumped);
  const MassMatrix consistent(body, pattern, MassModel::consistent);
  const double expected_mass = kMaterial.density * 1.0 * 0.7 * 0.5;
  EXPECT_NEAR(lumped.total_mass(), expected_mass, 1e-12 * expected_mass);
  // Row sums of the consistent matrix are the lumped masses, so a uniform velocity has the same
  // momentum and kinetic energy in both.
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(body.num_dofs()));
  EXPECT_LT((consistent.consistent() * ones - lumped.lumped()).norm(), 1e-12 * lumped.lumped().norm());
  EXPECT_NEAR(consistent.kinetic_energy(ones), 1.5 * expected_mass, 1e-12 * expected_mass);
  EXPECT_THROW(lumped.consistent(), std::logic_error);
}

}  // namespace
}  // namespace softcut::fem
