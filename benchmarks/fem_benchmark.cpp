// FEM benchmarks (issue 3): element kernel ns/tet, global assembly ms, one backward Euler step
// per linear solver, and Newton and ARKODE steps; and (issue 4) the local update after a cut step against a rebuild,
// and the linear solver's factor after a cut step, modified in place or refactorised (see the
// last two sections). Issue 3's are on make_beam_mesh(n) cantilevers: n = 4, 8, 12 give 3840, 30720 and
// 103680 tets (the issue's ~3.4k / 25k / 100k). Setup as in the issue: E = 1e4 Pa, nu = 0.45,
// rho = 1000 kg/m^3, dt = 0.01 s, the x = 0 end fixed, gravity, PCG tolerance 1e-6.
//
// Times are wall-clock (UseRealTime: the assembly runs on two threads). Counters: `time_per_tet`
// is the wall time of one call divided by the tets (printed in s with an SI prefix: 250n = 250 ns). Steps are measured after a first
// step outside the timing, so the symbolic analysis of the direct solvers is already done (it is
// reused while the pattern stays the same, as in a run).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <memory>
#include <random>
#include <string>

#include "softcut/fem/edge_bisection.h"
#include "softcut/fem/corotational_assembler.h"
#include "softcut/fem/corotational_tet.h"
#include "softcut/fem/corotational_tet_batch.h"
#include "softcut/fem/fem_state.h"
#include "softcut/fem/fem_system.h"
#include "softcut/fem/integrator.h"
#include "softcut/fem/linear_solver.h"
#include "softcut/fem/mesh_generators.h"
#include "issue_beam_setup.h"

namespace softcut::fem {
namespace {

const Material kMaterial = benchmarks::kIssueMaterial;

// A deformed state of the beam, so that every element has a rotation to extract (a rest state
// would flatter the polar decomposition): the rest shape rotated by 0.3 rad about z, each node
// then moved by up to 4 % of the cell size (1 / cells_across on make_beam_mesh) in each
// coordinate. The strains, and so the polar decomposition's iterations, are the same at every
// resolution. (Before 2026-12-13 the move was up to 0.01 m at every size: 4 % of a cell at n = 4
// but 12 % at n = 12, where the Newton-Schulz iteration then took more steps per tet.)
Eigen::VectorXd deformed_positions(const TetMesh& mesh, int cells_across) {
  std::mt19937 rng(1);
  const double amplitude = 0.04 / cells_across;
  std::uniform_real_distribution<double> noise(-amplitude, amplitude);
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(0.3, Vec3::UnitZ()).toRotationMatrix();
  Eigen::VectorXd x = make_rest_state(mesh).positions;
  for (Eigen::Index i = 0; i < x.size() / 3; ++i)
    x.segment<3>(3 * i) = rotation * x.segment<3>(3 * i) + Vec3(noise(rng), noise(rng), noise(rng));
  return x;
}

void set_per_tet_counter(benchmark::State& state, std::size_t tets) {
  state.counters["tets"] = static_cast<double>(tets);
  state.counters["time_per_tet"] = benchmark::Counter(
      static_cast<double>(tets), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// The pure element kernel: rest data + 4 positions -> rotation, forces, 12 x 12 exact tangent.
void BM_ElementKernelExactTangent(benchmark::State& state) {
  const TetMesh mesh = make_beam_mesh(4);
  const ElasticBody body(mesh, kMaterial);
  const Eigen::VectorXd x = deformed_positions(mesh, 4);
  const std::vector<TetId> tets = mesh.live_tets();
  for (auto _ : state) {
    for (TetId tet : tets) {
      const CorotationalTetTangent result = corotational_tet_tangent(
          body.rest_data(tet), gather_tet_positions(mesh.tet(tet), x), StiffnessMode::exact_tangent);
      benchmark::DoNotOptimize(result.stiffness.data());
    }
  }
  set_per_tet_counter(state, tets.size());
}
BENCHMARK(BM_ElementKernelExactTangent)->Unit(benchmark::kMicrosecond);

// The batched kernel (what the assembler calls): the same tets, kTetBatchWidth at a time; arg:
// lanes per vector (8 needs AVX-512; 4 is the AVX2 path, also what the assembler runs on a CPU
// without AVX-512).
void BM_ElementKernelBatchedExactTangent(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0));
  if (width == 8 && tet_batch_vector_width() != 8) {
    state.SkipWithError("no AVX-512 on this CPU");
    return;
  }
  set_tet_batch_vector_width(width);
  const TetMesh mesh = make_beam_mesh(4);
  const ElasticBody body(mesh, kMaterial);
  const Eigen::VectorXd x = deformed_positions(mesh, 4);
  const std::vector<TetId> tets = mesh.live_tets();
  TetBatchInput input;
  CorotationalTetBatch batch;
  for (auto _ : state) {
    for (std::size_t first = 0; first < tets.size(); first += kTetBatchWidth) {
      input.size = static_cast<int>(std::min<std::size_t>(kTetBatchWidth, tets.size() - first));
      for (int lane = 0; lane < input.size; ++lane) {
        const TetId tet = tets[first + static_cast<std::size_t>(lane)];
        input.rest[static_cast<std::size_t>(lane)] = &body.rest_data(tet);
        input.positions[static_cast<std::size_t>(lane)] = gather_tet_positions(mesh.tet(tet), x);
      }
      corotational_tet_tangent_batch(input, StiffnessMode::exact_tangent, ElementModel::corotational, batch);
      benchmark::DoNotOptimize(batch.stiffness);
    }
  }
  set_tet_batch_vector_width(0);
  set_per_tet_counter(state, tets.size());
}
BENCHMARK(BM_ElementKernelBatchedExactTangent)->Arg(4)->Arg(8)->ArgName("lanes")->Unit(benchmark::kMicrosecond);

// Forces + exact tangent assembled into the CSR matrix; args: cells across, threads.
void BM_AssembleForcesAndExactTangent(benchmark::State& state) {
  const TetMesh mesh = make_beam_mesh(static_cast<int>(state.range(0)));
  const ElasticBody body(mesh, kMaterial);
  CorotationalAssembler assembler(body);
  assembler.set_num_threads(static_cast<int>(state.range(1)));
  const Eigen::VectorXd x = deformed_positions(mesh, static_cast<int>(state.range(0)));
  SparseMatrix stiffness = assembler.pattern().make_matrix();
  ElasticForces forces;
  for (auto _ : state) {
    assembler.assemble_tangent(x, StiffnessMode::exact_tangent, forces, stiffness);
    benchmark::DoNotOptimize(stiffness.valuePtr());
  }
  set_per_tet_counter(state, mesh.num_tets());
}
BENCHMARK(BM_AssembleForcesAndExactTangent)
    ->ArgsProduct({{4, 8, 12}, {1, 2}})
    ->ArgNames({"n", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// What the linearised backward Euler step assembles: forces, w K and K v in one pass
// (CorotationalAssembler::assemble_weighted_tangent); args: cells across, threads.
void BM_AssembleWeightedTangentAndKv(benchmark::State& state) {
  const TetMesh mesh = make_beam_mesh(static_cast<int>(state.range(0)));
  const ElasticBody body(mesh, kMaterial);
  CorotationalAssembler assembler(body);
  assembler.set_num_threads(static_cast<int>(state.range(1)));
  const Eigen::VectorXd x = deformed_positions(mesh, static_cast<int>(state.range(0)));
  const Eigen::VectorXd v = Eigen::VectorXd::Constant(x.size(), 0.01);
  SparseMatrix matrix = assembler.pattern().make_matrix();
  Eigen::VectorXd stiffness_times_velocity;
  ElasticForces forces;
  for (auto _ : state) {
    assembler.assemble_weighted_tangent(x, v, StiffnessMode::exact_tangent, 1e-4, forces, matrix,
                                        stiffness_times_velocity);
    benchmark::DoNotOptimize(matrix.valuePtr());
  }
  set_per_tet_counter(state, mesh.num_tets());
}
BENCHMARK(BM_AssembleWeightedTangentAndKv)
    ->ArgsProduct({{4, 8, 12}, {1, 2}})
    ->ArgNames({"n", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The same two assemblies into the lower triangle alone (SymmetricStorage::lower_triangle: 78 of
// 144 entries per tet, half the matrix), as the backward Euler step does for the solvers that
// accept it; args: cells across, threads.
void BM_AssembleForcesAndExactTangentLowerTriangle(benchmark::State& state) {
  const TetMesh mesh = make_beam_mesh(static_cast<int>(state.range(0)));
  const ElasticBody body(mesh, kMaterial);
  CorotationalAssembler assembler(body);
  assembler.set_num_threads(static_cast<int>(state.range(1)));
  const Eigen::VectorXd x = deformed_positions(mesh, static_cast<int>(state.range(0)));
  SparseMatrix stiffness = assembler.pattern().make_matrix(SymmetricStorage::lower_triangle);
  ElasticForces forces;
  for (auto _ : state) {
    assembler.assemble_tangent(x, StiffnessMode::exact_tangent, forces, SymmetricStorage::lower_triangle, stiffness);
    benchmark::DoNotOptimize(stiffness.valuePtr());
  }
  set_per_tet_counter(state, mesh.num_tets());
}
BENCHMARK(BM_AssembleForcesAndExactTangentLowerTriangle)
    ->ArgsProduct({{4, 8, 12}, {1, 2}})
    ->ArgNames({"n", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_AssembleWeightedTangentAndKvLowerTriangle(benchmark::State& state) {
  const TetMesh mesh = make_beam_mesh(static_cast<int>(state.range(0)));
  const ElasticBody body(mesh, kMaterial);
  CorotationalAssembler assembler(body);
  assembler.set_num_threads(static_cast<int>(state.range(1)));
  const Eigen::VectorXd x = deformed_positions(mesh, static_cast<int>(state.range(0)));
  const Eigen::VectorXd v = Eigen::VectorXd::Constant(x.size(), 0.01);
  SparseMatrix matrix = assembler.pattern().make_matrix(SymmetricStorage::lower_triangle);
  Eigen::VectorXd stiffness_times_velocity;
  ElasticForces forces;
  for (auto _ : state) {
    assembler.assemble_weighted_tangent(x, v, StiffnessMode::exact_tangent, 1e-4, forces,
                                        SymmetricStorage::lower_triangle, matrix, stiffness_times_velocity);
    benchmark::DoNotOptimize(matrix.valuePtr());
  }
  set_per_tet_counter(state, mesh.num_tets());
}
BENCHMARK(BM_AssembleWeightedTangentAndKvLowerTriangle)
    ->ArgsProduct({{4, 8, 12}, {1, 2}})
    ->ArgNames({"n", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// One step of an implicit integrator (assembly on 2 threads, its linear solves) per linear
// solver: `backward-euler` (linearised, one solve), `backward-euler-newton` (Newton to 1e-8, one
// solve per iteration) and `sundials-arkode` (ARKODE's adaptive DIRK from its defaults, one
// solve per Newton iteration of each internal step). The beam falls under gravity from rest, the
// same sequence of states in every build, restarted from rest every kStepsPerFall steps
// (issue_beam_setup.h; sundials-arkode re-initialises ARKODE in the first step after a restart,
// as it does whenever it is handed a state it did not produce: that step is timed, one in 50).
// Counters per step: linear_iterations (PCG), and newton_iterations (Newton, ARKODE); over the
// run: max_linear_residual, the largest relative residual |b - A x| / |b| of any solve.
void implicit_step(benchmark::State& state, const std::string& integrator_name, const std::string& solver,
                   double relative_tolerance = benchmarks::kIssuePcgTolerance) {
  const TetMesh mesh = make_beam_mesh(static_cast<int>(state.range(0)));
  FemSystem system(mesh, benchmarks::issue_system_options());
  benchmarks::fix_beam_end(system, mesh);
  IntegratorOptions integrator_options = benchmarks::issue_integrator_options(solver);
  integrator_options.linear_solver_options.relative_tolerance = relative_tolerance;
  auto integrator = make_integrator(integrator_name, integrator_options);
  const FemState rest_state = make_rest_state(mesh);
  FemState fem_state = rest_state;
  integrator->step(system, fem_state, 0.01);  // symbolic analysis, first preconditioner
  int linear_iterations = 0, newton_iterations = 0, steps_in_fall = 1;
  double max_linear_residual = 0.0;
  for (auto _ : state) {
    if (steps_in_fall == benchmarks::kStepsPerFall) {
      state.PauseTiming();
      fem_state = rest_state;
      steps_in_fall = 0;
      state.ResumeTiming();
    }
    const StepReport report = integrator->step(system, fem_state, 0.01);
    ++steps_in_fall;
    linear_iterations += report.linear_iterations;
    newton_iterations += report.newton_iterations;
    max_linear_residual = std::max(max_linear_residual, report.linear_residual);
  }
  set_per_tet_counter(state, mesh.num_tets());
  state.counters["max_linear_residual"] = max_linear_residual;
  state.counters["linear_iterations"] = benchmark::Counter(linear_iterations, benchmark::Counter::kAvgIterations);
  state.counters["newton_iterations"] = benchmark::Counter(newton_iterations, benchmark::Counter::kAvgIterations);
}
void backward_euler_step(benchmark::State& state, const std::string& solver) {
  implicit_step(state, "backward-euler", solver);
}
// The same step with the solver given the full matrix: a wrapper that, like a user's solver,
// does not say it accepts the lower triangle (LinearSolver::accepts), so the step assembles and
// passes both triangles, as before the lower-triangle storage. In the same binary as
// implicit_step, for an A/B of the storage on a busy machine (alternate the two).
class FullStorageSolver final : public LinearSolver {
 public:
  FullStorageSolver(const std::string& inner, const LinearSolverOptions& options)
      : inner_(make_linear_solver(inner, options)) {}
  std::string_view name() const override { return "full-storage"; }
  void setup(const SparseMatrix& matrix) override { inner_->setup(matrix); }
  LinearSolveReport solve(const Eigen::VectorXd& rhs, Eigen::VectorXd& solution) override {
    return inner_->solve(rhs, solution);
  }
  void set_default_num_threads(int num_threads) override { inner_->set_default_num_threads(num_threads); }

 private:
  std::unique_ptr<LinearSolver> inner_;
};

void implicit_step_full_storage(benchmark::State& state, const std::string& integrator_name,
                                const std::string& solver) {
  register_linear_solver("full-storage-" + solver, [solver](const LinearSolverOptions& options) {
    return std::make_unique<FullStorageSolver>(solver, options);
  });
  implicit_step(state, integrator_name, "full-storage-" + solver);
}
void backward_euler_step_full_storage(benchmark::State& state, const std::string& solver) {
  implicit_step_full_storage(state, "backward-euler", solver);
}
BENCHMARK_CAPTURE(backward_euler_step_full_storage, pcg_jacobi, std::string("pcg-jacobi"))
    ->Arg(4)->Arg(8)->Arg(12)->ArgName("n")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(backward_euler_step_full_storage, cholmod, std::string("cholmod"))
    ->Arg(4)->Arg(8)->Arg(12)->ArgName("n")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(backward_euler_step, cholmod, std::string("cholmod"))
    ->Arg(4)->Arg(8)->Arg(12)->ArgName("n")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(backward_euler_step, eigen_ldlt, std::string("eigen-ldlt"))
    ->Arg(4)->Arg(8)->Arg(12)->ArgName("n")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(backward_euler_step, pcg_jacobi, std::string("pcg-jacobi"))
    ->Arg(4)->Arg(8)->Arg(12)->ArgName("n")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(backward_euler_step, pcg_ic, std::string("pcg-ic"))
    ->Arg(4)->Arg(8)->Arg(12)->ArgName("n")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(backward_euler_step, pcg_factor, std::string("pcg-factor"))
    ->Arg(4)->Arg(8)->Arg(12)->ArgName("n")->Unit(benchmark::kMillisecond)->UseRealTime();
// The same step at the direct solver's accuracy: PCG to a relative residual of 1e-14, where
// cholmod's solves reach 4e-16 to 1e-15 (its max_linear_residual) and VegaFEM's direct solver is
// exact to rounding too. This is the comparison "at equal tolerance" with VegaFEM's direct step;
// a 50-step fall at this tolerance ends within 6e-16 of the cholmod fall, relative to the
// displacement (IntegratorsAndSolvers.PcgAtDirectAccuracyFollowsTheCholmodFall checks 1e-12 on the n = 4 beam).
void backward_euler_step_direct_accuracy(benchmark::State& state, const std::string& solver) {
  implicit_step(state, "backward-euler", solver, benchmarks::kDirectAccuracyTolerance);
}
BENCHMARK_CAPTURE(backward_euler_step_direct_accuracy, pcg_jacobi, std::string("pcg-jacobi"))
    ->Arg(4)->Arg(8)->Arg(12)->ArgName("n")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(backward_euler_step_direct_accuracy, pcg_ic, std::string("pcg-ic"))
    ->Arg(4)->Arg(8)->Arg(12)->ArgName("n")->Unit(benchmark::kMillisecond)->UseRealTime();
// Newton and ARKODE steps with the direct solver and Jacobi PCG, each also with full storage:
// implicit_step/<integrator>/<solver>/n:<n> and implicit_step_full_storage/... .
const bool kNewtonAndArkodeStepsRegistered = [] {
  for (const std::string integrator : {"backward-euler-newton", "sundials-arkode"})
    for (const std::string solver : {"cholmod", "pcg-jacobi"})
      for (const bool full_storage : {false, true}) {
        const std::string name = std::string(full_storage ? "implicit_step_full_storage/" : "implicit_step/") +
                                 integrator + "/" + solver;
        benchmark::RegisterBenchmark(name.c_str(),
                                     [=](benchmark::State& state) {
                                       if (full_storage)
                                         implicit_step_full_storage(state, integrator, solver);
                                       else
                                         implicit_step(state, integrator, solver);
                                     })
            ->Arg(8)->Arg(12)->ArgName("n")->Unit(benchmark::kMillisecond)->UseRealTime();
      }
  return true;
}();

// ---- Local update after a cut vs a rebuild (issue 4) ----
// Box meshes of about 10k, 50k and 200k tets (cells^2 x (cells + 1) cubes of 6 tets). The "cut
// step" is a local edit of the size a blade step makes: 16 conforming edge bisections near the
// centre, appended into one TopologyChange (new nodes, removed and added tets). The local update
// is FemSystem::apply_topology_change; the rebuild is a new FemSystem on the edited mesh (what
// coupling::Simulation did before). Neither includes the solver's re-analysis, which both need
// when the pattern changes. Compare the two rows at the same cells for the ratio.
TetMesh cut_benchmark_mesh(int cells) {
  BoxMeshSpec spec;
  spec.cells = {cells, cells, cells + 1};
  return make_box_mesh(spec);
}

FemSystemOptions cut_benchmark_options() { return benchmarks::issue_system_options(); }

// Splits, one after another, `count` edges of tets nearest the box centre (each at its middle,
// in every tet around it) and returns the combined change.
TopologyChange bisect_edges_near_centre(TetMesh& mesh, int count) {
  TopologyChange total;
  total.first_new_node = static_cast<NodeId>(mesh.num_nodes());
  std::mt19937 rng(3);
  for (int k = 0; k < count; ++k) {
    const Vec3 target = Vec3(0.5, 0.5, 0.5) + 0.05 * Vec3(std::uniform_real_distribution<double>(-1, 1)(rng),
                                                          std::uniform_real_distribution<double>(-1, 1)(rng),
                                                          std::uniform_real_distribution<double>(-1, 1)(rng));
    TetId nearest = kInvalidTet;
    double best = 1e300;
    mesh.for_each_tet([&](TetId tet, const TetNodes& nodes) {
      const double distance = (mesh.rest_position(nodes[0]) - target).squaredNorm();
      if (distance < best) {
        best = distance;
        nearest = tet;
      }
    });
    const EdgeKey edge = edge_key_of(mesh.tet(nearest), k % 6);
    const TopologyChange change = bisect_edge(mesh, edge, 0.5);
    total.append(change);
  }
  return total;
}

// Argument `earlier_cuts`: 0 times the first cut a system sees (its spare buffers are still
// to be faulted in), 1 a later cut (after one untimed cut, as in a running simulation).
void BM_LocalUpdateAfterCutStep(benchmark::State& state) {
  const TetMesh original = cut_benchmark_mesh(static_cast<int>(state.range(0)));
  TopologyUpdateReport report;
  for (auto _ : state) {
    state.PauseTiming();
    auto mesh = std::make_unique<TetMesh>(original);
    auto system = std::make_unique<FemSystem>(*mesh, cut_benchmark_options());
    if (state.range(1) > 0) system->apply_topology_change(bisect_edges_near_centre(*mesh, 16));
    const TopologyChange change = bisect_edges_near_centre(*mesh, 16);
    state.ResumeTiming();
    report = system->apply_topology_change(change);
    benchmark::DoNotOptimize(report);
    state.PauseTiming();
    system.reset();
    mesh.reset();
    state.ResumeTiming();
  }
  state.counters["tets"] = static_cast<double>(original.num_tets());
  state.counters["tets_recomputed"] = static_cast<double>(report.tets_recomputed);
  state.counters["tets_reindexed"] = static_cast<double>(report.tets_reindexed);
  state.counters["rows_patched"] = report.rows_patched;
}
BENCHMARK(BM_LocalUpdateAfterCutStep)->ArgsProduct({{12, 20, 32}, {0, 1}})->ArgNames({"cells", "earlier_cuts"})
    ->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);

void BM_RebuildAfterCutStep(benchmark::State& state) {
  TetMesh mesh = cut_benchmark_mesh(static_cast<int>(state.range(0)));
  bisect_edges_near_centre(mesh, 16);
  for (auto _ : state) {
    FemSystem system(mesh, cut_benchmark_options());
    benchmark::DoNotOptimize(system.external_forces().data());
  }
  state.counters["tets"] = static_cast<double>(mesh.num_tets());
}
BENCHMARK(BM_RebuildAfterCutStep)->Arg(12)->Arg(20)->Arg(32)->ArgName("cells")
    ->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);


// ---- The solver's factor after a cut step: in-place modification vs full refactorisation ----
// (issue 4). On the same box meshes as above (~11k, 50k and 203k tets), a cut step of
// `bisections` edge bisections near the centre (1: 27 changed rows; 16: about 130-190); the
// factor of the constant matrix A = M + h^2 K0 (lumped M, K at rest, h = 0.01 s) is set up
// before the cut (untimed); the timed part is notify_topology_change (with the changed rows the
// system reports) + setup() of the new A, what a simulation pays once per cut:
//   mode = 0  full factorisation (modify_factor_in_place = false): symbolic analysis, as the
//             pattern changed, and supernodal numeric factorisation;
//   mode = 1  the default: the cost model picks modification or full factorisation (counters
//             factor_modifications / full_refactorizations tell which);
//   mode = 2  modification forced (cholmod_rowdel / cholmod_rowadd of the changed rows; the
//             first one also converts the supernodal factor to simplicial LDL').
// `cholmod` is the direct solver with a matrix constant between cuts (what a linear-stiffness
// system would give it); `pcg_factor` is pcg-factor's preconditioner. lower = 1 hands the solver
// the matrices' lower triangles (setup_lower_triangle), as the integrators do for solvers that
// accept them; lower = 0 the full matrices. Counter solve_ms: one solve with the resulting factor
// (a modified factor is simplicial LDL').
SparseMatrix rest_system_matrix(const FemSystem& system, double h) {
  const StiffnessPattern& pattern = system.assembler().pattern();
  SparseMatrix stiffness = pattern.make_matrix(), matrix = pattern.make_matrix();
  ElasticForces forces;
  system.assembler().assemble_tangent(make_rest_state(system.mesh()).positions, StiffnessMode::warped, forces,
                                      stiffness);
  for (int e = 0; e < matrix.nonZeros(); ++e) matrix.valuePtr()[e] = h * h * stiffness.valuePtr()[e];
  for (int dof = 0; dof < pattern.num_dofs(); ++dof) {
    double& diagonal = matrix.valuePtr()[pattern.diagonal_entry(dof)];
    diagonal += system.mass().lumped()(dof);
    if (diagonal == 0.0) diagonal = 1.0;  // a node no tet uses any more
  }
  return matrix;
}

void factor_after_cut_step(benchmark::State& state, const std::string& solver_name) {
  const TetMesh original = cut_benchmark_mesh(static_cast<int>(state.range(0)));
  const int mode = static_cast<int>(state.range(2));
  const bool lower_triangle = state.range(3) != 0;
  // The matrix as the solver is given it, and its setup in that storage.
  const auto as_stored = [&](const SparseMatrix& full) {
    return lower_triangle ? SparseMatrix(full.triangularView<Eigen::Lower>()) : full;
  };
  const auto set_up = [&](LinearSolver& solver, const SparseMatrix& matrix) {
    if (lower_triangle)
      solver.setup_lower_triangle(matrix);
    else
      solver.setup(matrix);
  };
  LinearSolverCounters counters;
  std::size_t changed_rows = 0, rows = 0;
  double solve_seconds = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    auto mesh = std::make_unique<TetMesh>(original);
    auto system = std::make_unique<FemSystem>(*mesh, cut_benchmark_options());
    auto solver = make_linear_solver(solver_name, LinearSolverOptions{.relative_tolerance = 1e-6,
                                                                      .modify_factor_in_place = mode != 0,
                                                                      .max_modification_cost_ratio = mode == 2 ? 1e9 : 1.0});
    const SparseMatrix before = as_stored(rest_system_matrix(*system, 0.01));
    set_up(*solver, before);
    const std::uint64_t revision = system->topology_revision();
    const TopologyUpdateReport report =
        system->apply_topology_change(bisect_edges_near_centre(*mesh, static_cast<int>(state.range(1))));
    LinearSystemChange change;
    change.pattern_changed = report.pattern_changed;
    change.changed_rows = system->dofs_changed_since(revision);
    change.num_rows = static_cast<int>(system->num_dofs());
    const SparseMatrix after = as_stored(rest_system_matrix(*system, 0.01));
    changed_rows = change.changed_rows.size();
    rows = static_cast<std::size_t>(after.rows());
    state.ResumeTiming();
    solver->notify_topology_change(change);
    set_up(*solver, after);
    state.PauseTiming();
    const Eigen::VectorXd rhs = Eigen::VectorXd::Ones(after.rows());
    Eigen::VectorXd solution;
    const auto start = std::chrono::steady_clock::now();
    solver->solve(rhs, solution);
    solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    counters = solver->counters();
    solver.reset();
    system.reset();
    mesh.reset();
    state.ResumeTiming();
  }
  state.counters["tets"] = static_cast<double>(original.num_tets());
  state.counters["rows"] = static_cast<double>(rows);
  state.counters["changed_rows"] = static_cast<double>(changed_rows);
  state.counters["factor_modifications"] = counters.factor_modifications;
  state.counters["full_refactorizations"] = counters.full_refactorizations;
  state.counters["solve_ms"] = 1e3 * solve_seconds;
}
BENCHMARK_CAPTURE(factor_after_cut_step, cholmod, std::string("cholmod"))
    ->ArgsProduct({{12, 20, 32}, {1, 16}, {0, 1, 2}, {0, 1}})->ArgNames({"cells", "bisections", "mode", "lower"})
    ->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK_CAPTURE(factor_after_cut_step, pcg_factor, std::string("pcg-factor"))
    ->ArgsProduct({{12, 20, 32}, {1, 16}, {0, 1, 2}, {0, 1}})->ArgNames({"cells", "bisections", "mode", "lower"})
    ->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

}  // namespace
}  // namespace softcut::fem

BENCHMARK_MAIN();
