// The linear solvers by name: accuracy on an FEM system matrix, reuse of the symbolic analysis,
// warm start, the iteration cap, and clear errors for matrices that are not positive definite.

#include <gtest/gtest.h>

#include <dlfcn.h>

#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "softcut/fem/corotational_assembler.h"
#include "softcut/fem/fem_state.h"
#include "softcut/fem/linear_solver.h"
#include "softcut/fem/mass_matrix.h"
#include "softcut/fem/mesh_generators.h"

namespace softcut::fem {
namespace {

struct SystemMatrix {
  TetMesh mesh = make_box_mesh(BoxMeshSpec{.max_corner = Vec3(1.0, 0.4, 0.3), .cells = {6, 3, 2}});
  ElasticBody body{mesh, Material{.youngs_modulus = 1e5, .poisson_ratio = 0.45, .density = 1000}};
  CorotationalAssembler assembler{body};
  SparseMatrix stiffness = assembler.pattern().make_matrix();
  SparseMatrix matrix = assembler.pattern().make_matrix();

  // A = M + h^2 K (lumped M, warped K at rest), the backward Euler matrix: SPD.
  explicit SystemMatrix(double h = 0.01) { assemble(h); }
  explicit SystemMatrix(TetMesh on, double h = 0.01) : mesh(std::move(on)) { assemble(h); }

 private:
  void assemble(double h) {
    ElasticForces forces;
    assembler.assemble_tangent(make_rest_state(mesh).positions, StiffnessMode::warped, forces, stiffness);
    const MassMatrix mass(body, assembler.pattern(), MassModel::lumped);
    for (int e = 0; e < matrix.nonZeros(); ++e) matrix.valuePtr()[e] = h * h * stiffness.valuePtr()[e];
    for (int dof = 0; dof < assembler.pattern().num_dofs(); ++dof)
      matrix.valuePtr()[assembler.pattern().diagonal_entry(dof)] += mass.lumped()(dof);
  }
};

Eigen::VectorXd test_rhs(Eigen::Index size) {
  Eigen::VectorXd b(size);
  for (Eigen::Index i = 0; i < size; ++i) b(i) = std::sin(0.37 * static_cast<double>(i)) + 0.1;
  return b;
}

class EveryLinearSolver : public ::testing::TestWithParam<std::string> {};

// Direct solvers are exact to rounding (1e-10 relative residual for cond ~1e3 is loose); PCG
// stops at its tolerance 1e-10, and its reported residual is the true |b - A x| / |b|.
TEST_P(EveryLinearSolver, SolvesTheSystemAndReportsAnHonestResidual) {
  SystemMatrix system;
  auto solver = make_linear_solver(GetParam(), LinearSolverOptions{.relative_tolerance = 1e-10});
  EXPECT_EQ(solver->name(), GetParam());
  solver->setup(system.matrix);
  const Eigen::VectorXd b = test_rhs(system.matrix.rows());
  Eigen::VectorXd x;
  const LinearSolveReport report = solver->solve(b, x);
  EXPECT_TRUE(report.converged);
  EXPECT_GE(report.iterations, 1);
  const double true_residual = (b - system.matrix * x).norm() / b.norm();
  EXPECT_LT(true_residual, 1e-9);
  EXPECT_NEAR(report.relative_residual, true_residual, 1e-12);
}

// Same pattern, new values: the symbolic analysis is done once, the numeric step every time.
TEST_P(EveryLinearSolver, ReusesTheSymbolicAnalysisWhileThePatternIsUnchanged) {
  SystemMatrix system;
  auto solver = make_linear_solver(GetParam());
  const Eigen::VectorXd b = test_rhs(system.matrix.rows());
  Eigen::VectorXd x;
  for (int k = 0; k < 3; ++k) {
    for (int e = 0; e < system.matrix.nonZeros(); ++e) system.matrix.valuePtr()[e] *= 1.1;
    solver->setup(system.matrix);
    solver->solve(b, x);
  }
  EXPECT_EQ(solver->counters().symbolic_analyses, 1);
  // pcg-factor keeps the factor of the first matrix as its (constant) preconditioner; pcg-ic
  // keeps its incomplete factor while the iterations do not grow (a scaled matrix takes as many).
  const bool keeps_preconditioner = GetParam() == "pcg-factor" || GetParam() == "pcg-ic";
  EXPECT_EQ(solver->counters().numeric_factorizations, keeps_preconditioner ? 1 : 3);
  EXPECT_EQ(solver->counters().preconditioner_reuses, GetParam() == "pcg-ic" ? 2 : 0);
  EXPECT_EQ(solver->counters().solves, 3);
  // A different pattern (another mesh) is analysed again.
  const TetMesh other_mesh = make_box_mesh(BoxMeshSpec{.cells = {2, 2, 2}});
  ElasticBody body(other_mesh, Material{});
  CorotationalAssembler assembler(body);
  SparseMatrix different = assembler.pattern().make_matrix();
  for (int dof = 0; dof < different.rows(); ++dof) different.valuePtr()[assembler.pattern().diagonal_entry(dof)] = 1.0;
  solver->setup(different);
  EXPECT_EQ(solver->counters().symbolic_analyses, 2);
}

// An indefinite matrix (A - 2 lambda_typical I) is a LinearSolverError that says "not positive
// definite", never a NaN solution.
TEST_P(EveryLinearSolver, RejectsAMatrixThatIsNotPositiveDefinite) {
  SystemMatrix system;
  for (int e = 0; e < system.matrix.nonZeros(); ++e) system.matrix.valuePtr()[e] *= -1.0;
  auto solver = make_linear_solver(GetParam());
  const Eigen::VectorXd b = test_rhs(system.matrix.rows());
  Eigen::VectorXd x;
  try {
    solver->setup(system.matrix);
    solver->solve(b, x);
    FAIL() << "expected LinearSolverError";
  } catch (const LinearSolverError& error) {
    EXPECT_NE(std::string(error.what()).find("not positive definite"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find(GetParam()), std::string::npos) << error.what();
  }
}

TEST_P(EveryLinearSolver, RejectsANonFiniteRightHandSide) {
  SystemMatrix system;
  auto solver = make_linear_solver(GetParam());
  solver->setup(system.matrix);
  Eigen::VectorXd b = test_rhs(system.matrix.rows());
  b(4) = std::nan("");
  Eigen::VectorXd x;
  EXPECT_THROW(solver->solve(b, x), LinearSolverError);
}

INSTANTIATE_TEST_SUITE_P(ByName, EveryLinearSolver,
                         ::testing::Values("cholmod", "eigen-ldlt", "pcg-jacobi", "pcg-ic", "pcg-factor"),
                         [](const auto& info) {
                           std::string name = info.param;
                           for (char& c : name)
                             if (c == '-') c = '_';
                           return name;
                         });

TEST(LinearSolverRegistry, UnknownNameListsTheKnownSolvers) {
  try {
    make_linear_solver("superlu");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("superlu"), std::string::npos);
    EXPECT_NE(std::string(error.what()).find("cholmod"), std::string::npos);
    EXPECT_NE(std::string(error.what()).find("pcg-jacobi"), std::string::npos);
  }
}

// cholmod and pcg-factor keep the matrix's own order unless it costs more than 1.25x the flops
// or the entries of L of CHOLMOD's fill-reducing order (cholmod_factor_update.cpp). The beam,
// numbered slice by slice along its length, is banded (its band: 1.15x AMD's flops and 1.16x its
// entries, factorised in 0.7x the time); a cube numbered x fastest is not (its band costs
// several times the flops of a nested dissection). Either way the solve is exact to rounding.
TEST(CholmodSolver, KeepsTheOrderOfABandedMatrixAndOnlyThen) {
  const SystemMatrix beam(make_beam_mesh(4));
  const SystemMatrix cube(make_box_mesh(BoxMeshSpec{.max_corner = Vec3(1.0, 1.0, 1.0), .cells = {8, 8, 8}}));
  for (const std::string name : {"cholmod", "pcg-factor"}) {
    SCOPED_TRACE(name);
    for (const SystemMatrix* system : {&beam, &cube}) {
      const bool banded = system == &beam;
      auto solver = make_linear_solver(name, LinearSolverOptions{.relative_tolerance = 1e-12});
      solver->setup(system->matrix);
      const Eigen::VectorXd b = test_rhs(system->matrix.rows());
      Eigen::VectorXd x;
      const LinearSolveReport report = solver->solve(b, x);
      EXPECT_TRUE(report.converged) << (banded ? "beam" : "cube");
      EXPECT_LT((b - system->matrix * x).norm(), 1e-12 * b.norm()) << (banded ? "beam" : "cube");
      EXPECT_EQ(solver->counters().symbolic_analyses, 1);
      EXPECT_EQ(solver->counters().natural_orderings, banded ? 1 : 0) << (banded ? "beam" : "cube");
    }
  }
}

TEST(CholmodSolver, ReportsAReciprocalConditionEstimateThatFallsWithTheStiffness) {
  auto solver = make_linear_solver("cholmod");
  EXPECT_FALSE(solver->reciprocal_condition_estimate().has_value());
  SystemMatrix soft(1e-3), stiff(1.0);
  solver->setup(soft.matrix);
  const double soft_rcond = *solver->reciprocal_condition_estimate();
  solver->setup(stiff.matrix);
  const double stiff_rcond = *solver->reciprocal_condition_estimate();
  EXPECT_GT(soft_rcond, 0.0);
  EXPECT_LE(soft_rcond, 1.0);
  EXPECT_LT(stiff_rcond, soft_rcond);
}

// The cholmod solver runs CHOLMOD's own OpenMP loops serially (its compile-time 4 threads
// oversubscribe small machines; cholmod_factor_update.cpp) by making OpenMP regions inactive
// during its calls, and must give the process its setting back afterwards, here a setting of 3
// active levels chosen by the "application". Skipped if the process has no OpenMP runtime.
TEST(CholmodSolver, GivesTheOpenMpSettingOfTheProcessBack) {
  using SetLevels = void (*)(int);
  using GetLevels = int (*)();
  const auto set_levels = reinterpret_cast<SetLevels>(dlsym(RTLD_DEFAULT, "omp_set_max_active_levels"));
  const auto get_levels = reinterpret_cast<GetLevels>(dlsym(RTLD_DEFAULT, "omp_get_max_active_levels"));
  if (set_levels == nullptr || get_levels == nullptr) GTEST_SKIP() << "no OpenMP runtime in the process";
  const int original = get_levels();
  set_levels(3);
  ASSERT_EQ(get_levels(), 3);
  {
    SystemMatrix system;
    auto solver = make_linear_solver("cholmod");
    solver->setup(system.matrix);
    Eigen::VectorXd x;
    const Eigen::VectorXd b = test_rhs(system.matrix.rows());
    EXPECT_LT(solver->solve(b, x).relative_residual, 1e-10);
    EXPECT_EQ(get_levels(), 3);
    // An error inside CHOLMOD (not positive definite) restores it too.
    for (int e = 0; e < system.matrix.nonZeros(); ++e) system.matrix.valuePtr()[e] *= -1.0;
    EXPECT_THROW(solver->setup(system.matrix), LinearSolverError);
    EXPECT_EQ(get_levels(), 3);
  }
  set_levels(original);
}

// Warm start: starting from the previous solution of a slightly changed system takes far fewer
// PCG iterations than starting from zero; a cap below the need gives converged = false.
TEST(PcgSolver, WarmStartSavesIterationsAndTheCapIsReported) {
  SystemMatrix system(0.1);
  const Eigen::VectorXd b = test_rhs(system.matrix.rows());
  auto solver = make_linear_solver("pcg-jacobi", LinearSolverOptions{.relative_tolerance = 1e-8});
  solver->setup(system.matrix);
  Eigen::VectorXd x;
  const LinearSolveReport cold = solver->solve(b, x);
  ASSERT_TRUE(cold.converged);
  // A change of 1e-5: the warm start begins 5 orders of magnitude closer than a cold one.
  const Eigen::VectorXd b_changed = b * (1.0 + 1e-5);
  Eigen::VectorXd zero_start;
  const LinearSolveReport from_zero = solver->solve(b_changed, zero_start);
  const LinearSolveReport warm = solver->solve(b_changed, x);
  EXPECT_TRUE(warm.converged);
 EXPECT_LT(warm.iterations, 0.75 * from_zero.iterations) << "warm " << warm.iterations << ", cold " << from_zero.iterations;

  auto capped = make_linear_solver("pcg-jacobi", LinearSolverOptions{.relative_tolerance = 1e-12, .max_iterations = 3});
  capped->setup(system.matrix);
  Eigen::VectorXd y;
  const LinearSolveReport report = capped->solve(b, y);
  EXPECT_FALSE(report.converged);
  EXPECT_EQ(report.iterations, 3);
  EXPECT_GT(report.relative_residual, 1e-12);
  EXPECT_TRUE(y.allFinite());
}

// A warm start worse than zero (here the solution of b, for the right-hand side 1e-20 b, as for a
// body come to rest whose right-hand side is roundoff) is dropped: the solve converges as a cold
// one does, to the scaled solution (1e-6 relative: PCG's tolerance 1e-8 times the condition
// number ~1e2 of the system), instead of chasing a target below the rounding of A x0.
TEST(PcgSolver, AWarmStartWorseThanZeroIsDropped) {
  SystemMatrix system(0.1);
  const Eigen::VectorXd b = test_rhs(system.matrix.rows());
  for (const char* name : {"pcg-jacobi", "pcg-ic"}) {
    auto solver = make_linear_solver(name, LinearSolverOptions{.relative_tolerance = 1e-8});
    solver->setup(system.matrix);
    Eigen::VectorXd x;
    const LinearSolveReport cold = solver->solve(b, x);
    ASSERT_TRUE(cold.converged) << name;
    const Eigen::VectorXd expected = 1e-20 * x;
    const LinearSolveReport tiny = solver->solve(1e-20 * b, x);  // warm start: the old x
    EXPECT_TRUE(tiny.converged) << name;
    EXPECT_LE(tiny.iterations, cold.iterations + 1) << name;
    EXPECT_LT(tiny.relative_residual, 1e-8) << name;
    EXPECT_LT((x - expected).norm(), 1e-6 * expected.norm()) << name;
  }
}

// PCG's products read the lower triangle of the matrix only (pcg_solver.cpp); an uncompressed
// copy of the same matrix goes through Eigen's product of the full matrix instead. Five capped
// iterations from zero must give the same iterate from both: the products agree to rounding
// (1e-16 relative), which five iterations amplify to well below the 1e-12 asked here.
TEST(PcgSolver, TheLowerTriangleProductMatchesTheFullOne) {
  SystemMatrix system(0.1);
  SparseMatrix uncompressed = system.matrix;
  uncompressed.uncompress();
  const Eigen::VectorXd b = test_rhs(system.matrix.rows());
  Eigen::VectorXd iterates[2];
  int k = 0;
  for (const SparseMatrix* matrix : {&system.matrix, &uncompressed}) {
    auto solver = make_linear_solver("pcg-jacobi", LinearSolverOptions{.relative_tolerance = 1e-14, .max_iterations = 5});
    solver->setup(*matrix);
    const LinearSolveReport report = solver->solve(b, iterates[k++]);
    EXPECT_EQ(report.iterations, 5);
  }
  EXPECT_GT(iterates[0].norm(), 0.0);
  EXPECT_LT((iterates[0] - iterates[1]).norm(), 1e-12 * iterates[1].norm());
}

// A right-hand side of the wrong size is bad input, never an out-of-bounds product.
TEST(PcgSolver, RejectsARightHandSideOfTheWrongSize) {
  SystemMatrix system;
  for (const char* name : {"pcg-jacobi", "pcg-ic", "pcg-factor"}) {
    auto solver = make_linear_solver(name);
    solver->setup(system.matrix);
    Eigen::VectorXd x;
    EXPECT_THROW(solver->solve(test_rhs(system.matrix.rows() - 3), x), std::invalid_argument) << name;
  }
}

// A drifting sequence of systems A_k = A + 0.02 k diag(A) (a step's matrix changes a little):
// pcg-ic keeps the factor of A_0 and still solves every A_k to its tolerance, so its solutions
// match those of a direct solver as closely as a factor rebuilt at every setup does (tolerance
// 1e-10 times a condition number ~1e2: 1e-7 relative error allowed).
TEST(PcgSolver, AKeptIncompleteCholeskyFactorSolvesTheLaterSystemsToTheTolerance) {
  SystemMatrix system(0.1);
  const Eigen::VectorXd b = test_rhs(system.matrix.rows());
  const Eigen::VectorXd diagonal = system.matrix.diagonal();
  auto kept = make_linear_solver("pcg-ic", LinearSolverOptions{.relative_tolerance = 1e-10});
  auto rebuilt = make_linear_solver(
      "pcg-ic", LinearSolverOptions{.relative_tolerance = 1e-10, .preconditioner_refresh_growth = 0.0});
  auto direct = make_linear_solver("eigen-ldlt");
  Eigen::VectorXd x_kept, x_rebuilt, x_direct;
  for (int k = 0; k < 4; ++k) {
    SparseMatrix a = system.matrix;
    for (int row = 0; row < a.rows(); ++row) a.coeffRef(row, row) += 0.02 * k * diagonal(row);
    for (LinearSolver* solver : {kept.get(), rebuilt.get(), direct.get()}) solver->setup(a);
    const LinearSolveReport kept_report = kept->solve(b, x_kept);
    const LinearSolveReport rebuilt_report = rebuilt->solve(b, x_rebuilt);
    direct->solve(b, x_direct);
    EXPECT_TRUE(kept_report.converged) << k;
    EXPECT_LT(kept_report.relative_residual, 1e-10) << k;
    EXPECT_LT((x_kept - x_direct).norm(), 1e-7 * x_direct.norm()) << k;
    EXPECT_LT((x_rebuilt - x_direct).norm(), 1e-7 * x_direct.norm()) << k;
    // Within the refresh rule (at most 1.5 x the first count + 1) of the rebuilt factor's count.
    EXPECT_LE(kept_report.iterations, 1.5 * rebuilt_report.iterations + 2) << k;
  }
  EXPECT_EQ(kept->counters().numeric_factorizations, 1);
  EXPECT_EQ(kept->counters().preconditioner_reuses, 3);
  EXPECT_EQ(rebuilt->counters().numeric_factorizations, 4);
  EXPECT_EQ(rebuilt->counters().preconditioner_reuses, 0);
}

// The kept factor is rebuilt once it stops working: the factor of diag(A) (off-diagonal entries
// stored as zeros, same pattern) solves its own system in one iteration; the real A then takes
// as many iterations as Jacobi (more than 1.5 x 1 + 1), so the next setup rebuilds the factor,
// which solves A in fewer iterations. A topology change also rebuilds it.
TEST(PcgSolver, TheIncompleteCholeskyFactorIsRebuiltWhenTheIterationsGrow) {
  SystemMatrix system(0.1);
  const Eigen::VectorXd b = test_rhs(system.matrix.rows());
  SparseMatrix diagonal_only = system.matrix;
  for (int row = 0; row < diagonal_only.outerSize(); ++row)
    for (SparseMatrix::InnerIterator it(diagonal_only, row); it; ++it)
      if (it.col() != row) it.valueRef() = 0.0;
  auto solver = make_linear_solver("pcg-ic", LinearSolverOptions{.relative_tolerance = 1e-8});
  Eigen::VectorXd x;
  solver->setup(diagonal_only);
  EXPECT_EQ(solver->solve(b, x).iterations, 1);
  solver->setup(system.matrix);  // kept: the factor of diag(A)
  EXPECT_EQ(solver->counters().preconditioner_reuses, 1);
  x.setZero();
  const LinearSolveReport with_old_factor = solver->solve(b, x);
  solver->setup(system.matrix);  // rebuilt
  EXPECT_EQ(solver->counters().numeric_factorizations, 2);
  x.setZero();
  const LinearSolveReport with_new_factor = solver->solve(b, x);
  EXPECT_TRUE(with_old_factor.converged);
  EXPECT_TRUE(with_new_factor.converged);
  EXPECT_LT(with_new_factor.iterations, with_old_factor.iterations);

  solver->notify_topology_change(false);
  solver->setup(system.matrix);
  EXPECT_EQ(solver->counters().numeric_factorizations, 3);
}

TEST(LinearSolverRegistry, RejectsABadPreconditionerRefreshGrowth) {
  for (double growth : {-1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    try {
      make_linear_solver("pcg-ic", LinearSolverOptions{.preconditioner_refresh_growth = growth});
      FAIL() << growth;
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find("preconditioner_refresh_growth"), std::string::npos) << error.what();
    }
  }
}

// Incomplete Cholesky is a much better preconditioner than Jacobi on the stiffness-dominated system.
TEST(PcgSolver, IncompleteCholeskyNeedsFewerIterationsThanJacobi) {
  SystemMatrix system(0.1);
  const Eigen::VectorXd b = test_rhs(system.matrix.rows());
  int iterations[2];
  int k = 0;
  for (const char* name : {"pcg-jacobi", "pcg-ic"}) {
    auto solver = make_linear_solver(name, LinearSolverOptions{.relative_tolerance = 1e-8});
    solver->setup(system.matrix);
    Eigen::VectorXd x;
    iterations[k++] = solver->solve(b, x).iterations;
  }
  EXPECT_LT(iterations[1], iterations[0]);
}

}  // namespace
}  // namespace softcut::fem

namespace softcut::fem {
namespace {

LinearSolverOptions threaded_options(int num_threads, int parallel_min_rows, int max_iterations) {
  LinearSolverOptions options{.relative_tolerance = 1e-14, .max_iterations = max_iterations};
  options.num_threads = num_threads;
  options.parallel_min_rows = parallel_min_rows;
  return options;
}

// PCG on more than one thread (rows split in chunks, the threshold lowered to 0 so that this
// small system is split) against one thread. Eight capped iterations from zero: the threaded
// products read full rows where the serial ones read the lower triangle, and the sums are added
// in another order, so the iterates agree to rounding (1e-16 relative per operation, amplified
// by eight iterations of a system of condition ~1e2 to well below the 1e-12 asked). Two and
// three threads split the rows into the same chunks and add the same partial sums in the same
// order: their iterates are equal bit for bit, whichever thread ran which chunk.
TEST(PcgSolver, ThreadsGiveTheSerialResultToRounding) {
  SystemMatrix system(0.1);
  const Eigen::VectorXd b = test_rhs(system.matrix.rows());
  for (const char* name : {"pcg-jacobi", "pcg-ic", "pcg-factor"}) {
    Eigen::VectorXd iterates[3];
    for (int threads = 1; threads <= 3; ++threads) {
      auto solver = make_linear_solver(name, threaded_options(threads, 0, 8));
      solver->setup(system.matrix);
      const LinearSolveReport report = solver->solve(b, iterates[threads - 1]);
      EXPECT_EQ(solver->counters().parallel_solves, threads > 1 ? 1 : 0) << name << ", " << threads << " threads";
      EXPECT_GE(report.iterations, 1) << name;
      EXPECT_LT(report.relative_residual, 1.0) << name;
    }
    ASSERT_GT(iterates[0].norm(), 0.0) << name;
    EXPECT_LT((iterates[1] - iterates[0]).norm(), 1e-12 * iterates[0].norm()) << name;
    EXPECT_TRUE(iterates[2] == iterates[1]) << name << ": 3 threads differ from 2 by "
                                            << (iterates[2] - iterates[1]).norm();
  }
}

// A threaded solve to the tolerance reports the true residual, as a serial one does (1e-12 of
// slack on the report: the residual is computed with the threaded product, |b| apart).
TEST(PcgSolver, AThreadedSolveReachesTheToleranceAndReportsTheTrueResidual) {
  SystemMatrix system(0.1);
  const Eigen::VectorXd b = test_rhs(system.matrix.rows());
  auto solver = make_linear_solver("pcg-jacobi", threaded_options(2, 0, 0));
  solver->setup(system.matrix);
  Eigen::VectorXd x;
  const LinearSolveReport report = solver->solve(b, x);
  EXPECT_TRUE(report.converged);
  const double true_residual = (b - system.matrix * x).norm() / b.norm();
  EXPECT_LT(true_residual, 1e-13);
  EXPECT_NEAR(report.relative_residual, true_residual, 1e-12);
  EXPECT_EQ(solver->counters().parallel_solves, 1);
}

// Threads are used for systems of at least parallel_min_rows rows only, and with num_threads = 0
// only once a default count above one is given (the integrators pass their system's).
TEST(PcgSolver, ThreadsAreUsedFromTheRowThresholdAndWhenAsked) {
  SystemMatrix system(0.1);
  const int rows = static_cast<int>(system.matrix.rows());
  const Eigen::VectorXd b = test_rhs(rows);
  const auto parallel_solves = [&](LinearSolverOptions options, int default_threads) {
    auto solver = make_linear_solver("pcg-jacobi", options);
    if (default_threads > 0) solver->set_default_num_threads(default_threads);
    solver->setup(system.matrix);
    Eigen::VectorXd x;
    solver->solve(b, x);
    return solver->counters().parallel_solves;
  };
  EXPECT_EQ(parallel_solves(threaded_options(2, rows + 1, 0), 0), 0);
  EXPECT_EQ(parallel_solves(threaded_options(2, rows, 0), 0), 1);
  EXPECT_EQ(parallel_solves(threaded_options(0, 0, 0), 0), 0);  // no default: one thread
  EXPECT_EQ(parallel_solves(threaded_options(0, 0, 0), 2), 1);
  EXPECT_EQ(parallel_solves(threaded_options(1, 0, 0), 2), 0);  // the option wins over the default
  // An uncompressed matrix is not split (its products are Eigen's).
  SparseMatrix uncompressed = system.matrix;
  uncompressed.uncompress();
  auto solver = make_linear_solver("pcg-jacobi", threaded_options(2, 0, 0));
  solver->setup(uncompressed);
  Eigen::VectorXd x;
  EXPECT_TRUE(solver->solve(b, x).converged);
  EXPECT_EQ(solver->counters().parallel_solves, 0);
}

TEST(PcgSolver, RejectsBadThreadCounts) {
  EXPECT_THROW(make_linear_solver("pcg-jacobi", threaded_options(-1, 0, 0)), std::invalid_argument);
  EXPECT_THROW(make_linear_solver("pcg-jacobi", threaded_options(2, -5, 0)), std::invalid_argument);
  auto solver = make_linear_solver("pcg-jacobi");
  EXPECT_THROW(solver->set_default_num_threads(0), std::invalid_argument);
}

// A non-positive-definite matrix is still reported as such on threads (p^T A p <= 0), and the
// team of threads survives it: the next solve with a good matrix works.
TEST(PcgSolver, AThreadedSolveRejectsAnIndefiniteMatrixAndRecovers) {
  SystemMatrix system(0.1);
  const Eigen::VectorXd b = test_rhs(system.matrix.rows());
  SparseMatrix indefinite = system.matrix;
  indefinite.coeffRef(5, 5) = -1e3 * std::abs(indefinite.coeff(5, 5));  // negative diagonal: Jacobi rejects it
  SparseMatrix shifted = system.matrix;
  for (int i = 0; i < shifted.rows(); ++i) shifted.coeffRef(i, i) *= 1e-6;  // diagonal tiny, off-diagonal kept
  auto solver = make_linear_solver("pcg-jacobi", threaded_options(2, 0, 0));
  EXPECT_THROW(solver->setup(indefinite), LinearSolverError);
  solver->setup(shifted);
  Eigen::VectorXd x;
  EXPECT_THROW(solver->solve(b, x), LinearSolverError);
  solver->setup(system.matrix);
  x.setZero(b.size());
  EXPECT_TRUE(solver->solve(b, x).converged);
}

}  // namespace
}  // namespace softcut::fem
