// The system matrix stored as its lower triangle (SymmetricStorage::lower_triangle): the pattern's
// lower-triangle layout, the assembly into it, and the implicit integrators (linearised and
// Newton backward Euler, quasi-static, ARKODE) that use it with every solver that accepts it,
// against the full-storage path.

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <ostream>
#include <random>
#include <string>

#include "softcut/fem/corotational_assembler.h"
#include "softcut/fem/dirichlet_constraints.h"
#include "softcut/fem/edge_bisection.h"
#include "softcut/fem/fem_state.h"
#include "softcut/fem/fem_system.h"
#include "softcut/fem/integrator.h"
#include "softcut/fem/linear_solver.h"
#include "softcut/fem/mesh_generators.h"
#include "softcut/fem/mesh_keys.h"
#include "softcut/fem/topology_change.h"

namespace softcut::fem {
namespace {

const Material kMaterial{.youngs_modulus = 1e4, .poisson_ratio = 0.45, .density = 1000};

Eigen::VectorXd randomly_deformed(const TetMesh& mesh, unsigned seed, double noise) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(0.6, Vec3(1, -2, 3).normalized()).toRotationMatrix();
  Eigen::VectorXd x = make_rest_state(mesh).positions;
  for (Eigen::Index node = 0; node < x.size() / 3; ++node) {
    const Vec3 p = x.segment<3>(3 * node);
    x.segment<3>(3 * node) = rotation * Vec3(1.1 * p.x(), p.y() + 0.2 * p.x() * p.x(), 0.95 * p.z()) +
                             noise * Vec3(uniform(rng), uniform(rng), uniform(rng));
  }
  return x;
}

// Row r of the lower triangle is the prefix of full row r up to its diagonal, which comes last;
// the entry count is (full + diagonal) / 2 as the pattern is symmetric; expand_lower_triangle
// gives back a symmetric matrix equal to the full one in its lower triangle.
TEST(SymmetricStorage, LowerTriangleLayoutIsThePrefixOfEveryFullRow) {
  TetMesh mesh = make_box_mesh(BoxMeshSpec{.min_corner = Vec3(0, 0, 0), .max_corner = Vec3(1.0, 0.7, 0.5),
                                           .cells = {4, 3, 3}});
  mesh.add_node(Vec3(2.0, 0.0, 0.0));  // no tet: a row with its diagonal only
  const StiffnessPattern pattern(mesh);
  const SparseMatrix full = pattern.make_matrix();
  const SparseMatrix lower = pattern.make_matrix(SymmetricStorage::lower_triangle);
  ASSERT_EQ(lower.rows(), full.rows());
  EXPECT_EQ(2 * lower.nonZeros(), full.nonZeros() + full.rows());
  EXPECT_EQ(lower.nonZeros(), pattern.num_entries(SymmetricStorage::lower_triangle));
  for (int row = 0; row < pattern.num_dofs(); ++row) {
    const int begin = full.outerIndexPtr()[row];
    const int lower_begin = lower.outerIndexPtr()[row];
    const int lower_end = lower.outerIndexPtr()[row + 1];
    ASSERT_EQ(lower_end - lower_begin, pattern.diagonal_entry(row) - begin + 1) << "row " << row;
    for (int k = 0; k < lower_end - lower_begin; ++k)
      ASSERT_EQ(lower.innerIndexPtr()[lower_begin + k], full.innerIndexPtr()[begin + k]) << "row " << row;
    EXPECT_EQ(lower.innerIndexPtr()[lower_end - 1], row);
    EXPECT_EQ(pattern.lower_diagonal_entry(row), lower_end - 1);
    EXPECT_EQ(pattern.lower_triangle_entry(row, pattern.diagonal_entry(row)), lower_end - 1);
  }
  SparseMatrix values = lower;
  for (int e = 0; e < values.nonZeros(); ++e) values.valuePtr()[e] = 1.0 + e;
  SparseMatrix expanded = pattern.make_matrix();
  pattern.expand_lower_triangle(values, expanded);
  const Eigen::MatrixXd dense = Eigen::MatrixXd(expanded);
  EXPECT_EQ(dense, dense.transpose());
  EXPECT_EQ(Eigen::MatrixXd(dense.triangularView<Eigen::Lower>()), Eigen::MatrixXd(values));
  SparseMatrix wrong(3, 3);
  EXPECT_THROW(pattern.expand_lower_triangle(wrong, expanded), std::invalid_argument);
}

class LowerTriangleAssembly : public ::testing::TestWithParam<StiffnessMode> {};

// The lower triangle assembled directly is bitwise the lower triangle of the full assembly (each
// entry sums the same element values in the same tet order), for the plain and the weighted
// tangent, with W v and the forces bitwise those of the full call, on 1, 2 (8 chunks) and 3
// threads; the matrix starts as NaN and a node no tet uses has its rows set to zero.
TEST_P(LowerTriangleAssembly, IsBitwiseTheLowerTriangleOfTheFullOneOnAnyThreadCount) {
  TetMesh mesh = make_box_mesh(BoxMeshSpec{.min_corner = Vec3(0, 0, 0), .max_corner = Vec3(2.0, 1.0, 0.7),
                                           .cells = {16, 16, 11}});
  const NodeId idle = mesh.add_node(Vec3(3.0, 0.0, 0.0));
  const ElasticBody body(mesh, kMaterial);
  CorotationalAssembler assembler(body);
  const StiffnessPattern& pattern = assembler.pattern();
  const Eigen::VectorXd x = randomly_deformed(mesh, 11, 0.01);
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::VectorXd v(x.size());
  for (Eigen::Index i = 0; i < v.size(); ++i) v(i) = uniform(rng);
  const double weight = 0.01 * 0.1 + 0.01 * 0.01;

  ElasticForces full_forces;
  SparseMatrix full = pattern.make_matrix();
  Eigen::VectorXd full_product;
  assembler.assemble_weighted_tangent(x, v, GetParam(), weight, full_forces, full, full_product);
  SparseMatrix full_tangent = pattern.make_matrix();
  ElasticForces tangent_forces;
  assembler.assemble_tangent(x, GetParam(), tangent_forces, full_tangent);

  const auto expect_lower_triangle_of = [&](const SparseMatrix& whole, const SparseMatrix& lower, int threads) {
    for (int row = 0; row < pattern.num_dofs(); ++row)
      for (int e = pattern.row_offsets()[static_cast<std::size_t>(row)]; e <= pattern.diagonal_entry(row); ++e)
        ASSERT_EQ(lower.valuePtr()[pattern.lower_triangle_entry(row, e)], whole.valuePtr()[e])
            << threads << " threads, row " << row << ", column " << pattern.column_indices()[static_cast<std::size_t>(e)];
  };
  for (int threads : {1, 2, 3}) {
    assembler.set_num_threads(threads);
    if (threads == 2) {
      EXPECT_EQ(assembler.num_chunks(), 8);
    }
    SparseMatrix lower = pattern.make_matrix(SymmetricStorage::lower_triangle);
    std::fill(lower.valuePtr(), lower.valuePtr() + lower.nonZeros(), std::numeric_limits<double>::quiet_NaN());
    ElasticForces forces;
    Eigen::VectorXd product;
    assembler.assemble_weighted_tangent(x, v, GetParam(), weight, forces, SymmetricStorage::lower_triangle, lower,
                                        product);
    expect_lower_triangle_of(full, lower, threads);
    EXPECT_EQ(product, full_product) << threads << " threads";
    EXPECT_EQ(forces.forces, full_forces.forces) << threads << " threads";
    EXPECT_EQ(forces.elastic_energy, full_forces.elastic_energy) << threads << " threads";
    for (int k = 0; k < 3; ++k) EXPECT_EQ(lower.valuePtr()[pattern.lower_diagonal_entry(3 * idle + k)], 0.0);

    SparseMatrix lower_tangent = pattern.make_matrix(SymmetricStorage::lower_triangle);
    std::fill(lower_tangent.valuePtr(), lower_tangent.valuePtr() + lower_tangent.nonZeros(),
              std::numeric_limits<double>::quiet_NaN());
    assembler.assemble_tangent(x, GetParam(), forces, SymmetricStorage::lower_triangle, lower_tangent);
    expect_lower_triangle_of(full_tangent, lower_tangent, threads);
  }
  // A full-sized matrix is not a lower triangle.
  ElasticForces forces;
  Eigen::VectorXd product;
  EXPECT_THROW(assembler.assemble_weighted_tangent(x, v, GetParam(), weight, forces, SymmetricStorage::lower_triangle,
                                                   full, product),
               std::invalid_argument);
  EXPECT_THROW(assembler.assemble_tangent(x, GetParam(), forces, SymmetricStorage::lower_triangle, full_tangent),
               std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(BothModes, LowerTriangleAssembly,
                         ::testing::Values(StiffnessMode::warped, StiffnessMode::exact_tangent));

// What a wrapper below was set up with, since cleared: the first and the latest matrix.
struct GivenMatrices {
  SparseMatrix first, last;
  void record(const SparseMatrix& matrix) {
    if (first.rows() == 0) first = matrix;
    last = matrix;
  }
};
GivenMatrices given;

// Wrappers of a built-in solver that record the matrices they are set up with (and keep the
// inner solver's counters, which last_system_matrix() reads).
// A user's solver that reads whole rows: it does not override accepts(), so it must be given the
// full matrix; it calls the built-in solver's full-storage setup().
class FullRowsSolver final : public LinearSolver {
 public:
  explicit FullRowsSolver(const std::string& inner, const LinearSolverOptions& options)
      : inner_(make_linear_solver(inner, options)) {}
  std::string_view name() const override { return "full-rows"; }
  void setup(const SparseMatrix& matrix) override {
    given.record(matrix);
    inner_->setup(matrix);
    counters_ = inner_->counters();
  }
  LinearSolveReport solve(const Eigen::VectorXd& rhs, Eigen::VectorXd& solution) override {
    return inner_->solve(rhs, solution);
  }
  void set_default_num_threads(int num_threads) override { inner_->set_default_num_threads(num_threads); }

 private:
  std::unique_ptr<LinearSolver> inner_;
};

// One that says it takes the lower triangle, and passes it on (setup() must not be called).
class LowerTriangleSolver final : public LinearSolver {
 public:
  explicit LowerTriangleSolver(const std::string& inner, const LinearSolverOptions& options)
      : inner_(make_linear_solver(inner, options)) {}
  std::string_view name() const override { return "lower-triangle"; }
  bool accepts(SymmetricStorage) const override { return true; }
  void setup(const SparseMatrix&) override { ADD_FAILURE() << "given full storage"; }
  void setup_lower_triangle(const SparseMatrix& lower) override {
    given.record(lower);
    inner_->setup_lower_triangle(lower);
    counters_ = inner_->counters();
  }
  LinearSolveReport solve(const Eigen::VectorXd& rhs, Eigen::VectorXd& solution) override {
    return inner_->solve(rhs, solution);
  }
  void set_default_num_threads(int num_threads) override { inner_->set_default_num_threads(num_threads); }

 private:
  std::unique_ptr<LinearSolver> inner_;
};

// Every built-in solver takes both storages; a user's solver that does not override accepts()
// takes full storage only, and its setup_lower_triangle() throws.
TEST(SymmetricStorage, OnlySolversThatSayYesTakeTheLowerTriangle) {
  for (const char* name : {"cholmod", "eigen-ldlt", "pcg-jacobi", "pcg-ic", "pcg-factor"}) {
    EXPECT_TRUE(make_linear_solver(name)->accepts(SymmetricStorage::lower_triangle)) << name;
    EXPECT_TRUE(make_linear_solver(name)->accepts(SymmetricStorage::full)) << name;
  }
  FullRowsSolver user("cholmod", {});
  EXPECT_FALSE(user.accepts(SymmetricStorage::lower_triangle));
  EXPECT_TRUE(user.accepts(SymmetricStorage::full));
  const SparseMatrix lower = StiffnessPattern(make_beam_mesh(1)).make_matrix(SymmetricStorage::lower_triangle);
  EXPECT_THROW(user.setup_lower_triangle(lower), std::logic_error);
}

// A system built to exercise every part of the step matrix: a beam clamped at x = 0, its x = 1
// end moved (prescribed motion: the Dirichlet columns go to the rhs), a node no tet uses
// (pinned), Rayleigh damping (K_n in Newton's Hessian, beta K v in ARKODE's rhs), exact tangent,
// and the consistent mass (off-diagonal mass entries) unless `mass_model` says lumped (ARKODE
// needs it).
std::unique_ptr<FemSystem> make_constrained_beam(TetMesh& mesh, int threads, MassModel mass_model) {
  FemSystemOptions options;
  options.material = kMaterial;
  options.mass_model = mass_model;
  options.stiffness_mode = StiffnessMode::exact_tangent;
  options.damping = RayleighDamping{.mass_coefficient = 0.3, .stiffness_coefficient = 0.02};
  options.loads.gravity = Vec3(0, 0, -9.81);
  options.num_threads = threads;
  auto system = std::make_unique<FemSystem>(mesh, options);
  system->constraints().fix(mesh, nodes_in_box(mesh, Vec3(-1e30, -1e30, -1e30), Vec3(1e-9, 1e30, 1e30)));
  system->constraints().prescribe(mesh, nodes_in_box(mesh, Vec3(1.0 - 1e-9, -1e30, -1e30), Vec3(1e30, 1e30, 1e30)),
                                  [](const Vec3& rest, double time) { return Vec3(rest + time * Vec3(0.05, 0.02, 0.1)); });
  return system;
}

struct StepRun {
  FemState rest, state;
  SparseMatrix first_given;        // the wrapper's first setup (empty for a built-in solver)
  SparseMatrix last_given_step_0;  // its last setup in the first step
  SparseMatrix system_matrix;      // last_system_matrix() after the first step
};

// `steps` steps of 0.01 s of `integrator` with `solver` on make_constrained_beam.
StepRun run_steps(const std::string& integrator_name, const std::string& solver, int threads, int steps) {
  TetMesh mesh = make_box_mesh(BoxMeshSpec{.min_corner = Vec3(0, 0, 0), .max_corner = Vec3(1.0, 0.25, 0.25),
                                           .cells = {12, 3, 3}});
  mesh.add_node(Vec3(0.5, 2.0, 0.0));  // neither clamped nor moved: pinned
  const auto system = make_constrained_beam(
      mesh, threads, integrator_name == "sundials-arkode" ? MassModel::lumped : MassModel::consistent);
  IntegratorOptions options;
  options.linear_solver = solver;
  // PCG: tight, so that both storages reach the same solution to far below the compared
  // tolerance; parallel_min_rows 0 runs the chunked products on this small system too.
  options.linear_solver_options = LinearSolverOptions{.relative_tolerance = 1e-12, .parallel_min_rows = 0};
  const auto integrator = make_integrator(integrator_name, options);
  given = GivenMatrices();
  StepRun run;
  run.rest = make_rest_state(mesh);
  run.state = run.rest;
  for (int step = 0; step < steps; ++step) {
    const StepReport report = integrator->step(*system, run.state, 0.01);
    EXPECT_TRUE(report.converged) << solver << ", step " << step;
    if (step > 0) continue;
    run.first_given = given.first;
    run.last_given_step_0 = given.last;
    run.system_matrix = *integrator->last_system_matrix();
  }
  return run;
}

// The matrix a solver was given in full: every entry of the pattern `reference` has (checked
// against an expanded lower triangle, whose layout is the pattern's), symmetric to rounding, with
// an upper triangle that is not zero.
void expect_whole_symmetric_rows(const SparseMatrix& given_full, const SparseMatrix& reference) {
  ASSERT_EQ(given_full.rows(), reference.rows());
  ASSERT_EQ(given_full.nonZeros(), reference.nonZeros());
  ASSERT_TRUE(std::equal(given_full.outerIndexPtr(), given_full.outerIndexPtr() + given_full.rows() + 1,
                         reference.outerIndexPtr()));
  ASSERT_TRUE(std::equal(given_full.innerIndexPtr(), given_full.innerIndexPtr() + given_full.nonZeros(),
                         reference.innerIndexPtr()));
  const double largest_upper =
      SparseMatrix(given_full.triangularView<Eigen::StrictlyUpper>()).coeffs().cwiseAbs().maxCoeff();
  EXPECT_GT(largest_upper, 0.0);
  // The full assembly sums each upper entry itself, in another order: equal to rounding of the
  // off-diagonal entries (1e-15 of them measured).
  EXPECT_LT(SparseMatrix(SparseMatrix(given_full.transpose()) - given_full).coeffs().cwiseAbs().maxCoeff(),
            1e-13 * largest_upper);
}

Eigen::VectorXd lower_triangle_values(const SparseMatrix& full) {
  return SparseMatrix(full.triangularView<Eigen::Lower>()).coeffs();
}

// An implicit integrator and the relative tolerances of the comparison of the two storages after
// three steps, for the direct solvers (cholmod, eigen-ldlt) and for PCG (1e-12 residual).
struct StorageCase {
  std::string integrator;
  int steps;
  double direct_tolerance, pcg_tolerance;
};

void PrintTo(const StorageCase& storage_case, std::ostream* out) { *out << storage_case.integrator; }

class ImplicitIntegratorStorage : public ::testing::TestWithParam<StorageCase> {};

// Steps with each solver that takes the lower triangle (through LowerTriangleSolver, which must
// never get full storage) give the states of the same solver given the full matrix (through
// FullRowsSolver, which the integrator must give whole rows). The first system matrices (same
// state) agree bitwise in the lower triangle: same assembly, mass, damping and Dirichlet
// operations on the same entries. last_system_matrix() is the full symmetric matrix in the full
// pattern, and its lower triangle is what the solver was last given. The built-in solver, which
// accepts the lower triangle, gives the wrapper's steps bitwise.
//
// Where the states may differ: the linearised step's rhs reads A_rc for the prescribed columns
// below the diagonal where the full path reads A_cr (equal to rounding); Newton's damping term
// is a product with the lower triangle (selfadjointView) instead of whole rows; PCG's products on
// two threads sum the residuals in another order. Measured: bitwise equal on one thread for every
// integrator and solver; PCG on two threads, relative 2-norm differences up to 1.5e-15
// (backward-euler), 2.7e-15 (backward-euler-newton), 1.2e-16 (quasi-static) after 3 steps and
// 1.2e-9 (sundials-arkode) after 1 step, as ARKODE's Newton stops at its own nonlinear tolerance
// (a fraction of the ODE tolerance) and its error control reacts to the rounding. Tolerances
// (StorageCase): 1e-12 direct and 1e-10 PCG, but for ARKODE 1e-10 direct and 1e-6 PCG, the
// relative ODE tolerance, the accuracy ARKODE itself promises.
TEST_P(ImplicitIntegratorStorage, EverySolverGivesTheFullStorageStates) {
  const StorageCase& storage_case = GetParam();
  for (const std::string solver : {"cholmod", "eigen-ldlt", "pcg-jacobi", "pcg-ic", "pcg-factor"}) {
    const bool iterative = solver.rfind("pcg", 0) == 0;
    // Two threads for PCG's chunked products; the assembly is bitwise the same on any number
    // (LowerTriangleAssembly) and the direct solvers do not use the option.
    for (int threads = 1; threads <= (iterative ? 2 : 1); ++threads) {
      SCOPED_TRACE(storage_case.integrator + ", " + solver + ", " + std::to_string(threads) + " threads");
      const std::string full_name = "full-rows-" + solver, lower_name = "lower-triangle-" + solver;
      register_linear_solver(full_name, [solver](const LinearSolverOptions& options) {
        return std::make_unique<FullRowsSolver>(solver, options);
      });
      register_linear_solver(lower_name, [solver](const LinearSolverOptions& options) {
        return std::make_unique<LowerTriangleSolver>(solver, options);
      });
      const StepRun lower = run_steps(storage_case.integrator, lower_name, threads, storage_case.steps);
      const StepRun full = run_steps(storage_case.integrator, full_name, threads, storage_case.steps);
      const StepRun built_in = run_steps(storage_case.integrator, solver, threads, storage_case.steps);
      EXPECT_EQ(built_in.state.positions, lower.state.positions);
      EXPECT_EQ(built_in.state.velocities, lower.state.velocities);

      // The lower-triangle solver was given lower triangles: the first is that of the full
      // path's first matrix, bitwise; the last of step 0 is last_system_matrix()'s.
      ASSERT_EQ(2 * lower.first_given.nonZeros(), full.first_given.nonZeros() + full.first_given.rows());
      EXPECT_EQ(Eigen::VectorXd(lower.first_given.coeffs()), lower_triangle_values(full.first_given));
      EXPECT_EQ(Eigen::VectorXd(lower.last_given_step_0.coeffs()), lower_triangle_values(lower.system_matrix));
      // last_system_matrix() of the lower path: expanded into the full pattern, bitwise symmetric.
      expect_whole_symmetric_rows(lower.system_matrix, full.system_matrix);
      EXPECT_EQ(Eigen::MatrixXd(lower.system_matrix), Eigen::MatrixXd(SparseMatrix(lower.system_matrix.transpose())));
      // The user's solver got whole rows, and last_system_matrix() is what it was given.
      expect_whole_symmetric_rows(full.first_given, full.system_matrix);
      EXPECT_EQ(Eigen::VectorXd(full.last_given_step_0.coeffs()), Eigen::VectorXd(full.system_matrix.coeffs()));

      const double tolerance = iterative ? storage_case.pcg_tolerance : storage_case.direct_tolerance;
      // Not a comparison of states at rest: the prescribed end moves 0.11 m/s.
      EXPECT_GT((full.state.positions - full.rest.positions).norm(), 1e-3);
      EXPECT_LT((lower.state.positions - full.state.positions).norm(),
                tolerance * (full.state.positions - full.rest.positions).norm());
      const Eigen::VectorXd& v = full.state.velocities;
      EXPECT_LE((lower.state.velocities - v).norm(), tolerance * v.norm());  // quasi-static: both 0
      EXPECT_EQ(lower.state.velocities.tail<3>(), Vec3::Zero());  // the pinned node
      EXPECT_EQ(lower.state.positions.tail<3>(), full.rest.positions.tail<3>());
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    ImplicitIntegrators, ImplicitIntegratorStorage,
    ::testing::Values(StorageCase{"backward-euler", 3, 1e-12, 1e-10}, StorageCase{"backward-euler-newton", 3, 1e-12, 1e-10},
                      StorageCase{"quasi-static", 3, 1e-12, 1e-10}, StorageCase{"sundials-arkode", 1, 1e-10, 1e-6}),
    [](const ::testing::TestParamInfo<StorageCase>& info) {
      std::string name = info.param.integrator;
      std::replace(name.begin(), name.end(), '-', '_');
      return name;
    });

// last_system_matrix() is in the pattern of the last step (and a lower triangle is expanded by
// it): once the system's pattern has changed (a cut), it is null after notify_topology_change()
// and the new pattern's full matrix after the next step; asked without the notification (the
// pattern is no longer the matrix's), it throws, in either storage, rather than give a matrix of
// the old layout.
TEST(SymmetricStorage, LastSystemMatrixFollowsThePatternOfTheLastStep) {
  register_linear_solver("full-rows-cholmod", [](const LinearSolverOptions& options) {
    return std::make_unique<FullRowsSolver>("cholmod", options);
  });
  for (const std::string integrator_name : {"backward-euler", "backward-euler-newton", "sundials-arkode"}) {
    for (const std::string solver : {"cholmod", "full-rows-cholmod"}) {
      SCOPED_TRACE(integrator_name + ", " + solver);
      TetMesh mesh = make_box_mesh(BoxMeshSpec{.min_corner = Vec3(0, 0, 0), .max_corner = Vec3(1.0, 0.25, 0.25),
                                               .cells = {6, 2, 2}});
      const auto system = make_constrained_beam(mesh, 1, MassModel::lumped);
      IntegratorOptions options;
      options.linear_solver = solver;
      const auto integrator = make_integrator(integrator_name, options);
      FemState state = make_rest_state(mesh);
      integrator->step(*system, state, 0.01);
      ASSERT_NE(integrator->last_system_matrix(), nullptr);
      EXPECT_EQ(integrator->last_system_matrix()->nonZeros(), system->assembler().pattern().num_entries());

      const TopologyChange change = bisect_edge(mesh, edge_key_of(mesh.tet(0), 0), 0.5);
      const TopologyUpdateReport report = system->apply_topology_change(change);
      ASSERT_TRUE(report.pattern_changed);
      EXPECT_THROW(integrator->last_system_matrix(), std::logic_error);
      integrator->notify_topology_change(report.pattern_changed);
      EXPECT_EQ(integrator->last_system_matrix(), nullptr);

      carry_node_vector(change, state.positions);
      carry_node_vector(change, state.velocities);
      integrator->step(*system, state, 0.01);
      ASSERT_NE(integrator->last_system_matrix(), nullptr);
      EXPECT_EQ(integrator->last_system_matrix()->rows(), static_cast<Eigen::Index>(3 * mesh.num_nodes()));
      EXPECT_EQ(integrator->last_system_matrix()->nonZeros(), system->assembler().pattern().num_entries());
    }
  }
}

}  // namespace
}  // namespace softcut::fem
