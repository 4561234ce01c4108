// Where one linearised backward Euler step spends its time, per linear solver (issue 3), on the
// same cantilever beams as fem_benchmark.cpp's backward_euler_step (make_beam_mesh(n), E = 1e4,
// nu = 0.45, rho = 1000, dt = 0.01, the x = 0 end fixed, gravity, PCG tolerance 1e-6, assembly on
// two threads).
//
// The step is the timed region (wall clock). Its parts, as counters in ms per step:
//   setup_ms     LinearSolver::setup (factorisation or preconditioner build)
//   solve_ms     LinearSolver::solve (triangular solves or PCG iterations, true residual)
//   assembly_ms  forces, W = (h beta + h^2) K and W v at the step's positions, as the step assembles
//                them (CorotationalAssembler::assemble_weighted_tangent; timed in a separate call
//                outside the timed region)
//   other_ms     the rest: adding the mass to A = (1 + h alpha) M + (h beta + h^2) K, the
//                right-hand side, Dirichlet rows, state update (step - setup - solve - assembly)
// setup and solve are timed inside the real step by a wrapper solver registered under
// "timed-<name>", which forwards to the named solver and adds up its wall times.
//
// Both give the solver the system matrix stored as the step does: its lower triangle for a solver
// that accepts it (LinearSolver::accepts), else in full.
//
// linear_solve/<solver>/n:N/threads:T: setup() + solve() alone, from zero, alternating the
// matrices of two consecutive steps (so that cholmod refactorises every time and pcg-ic keeps its
// factor as in a run), with LinearSolverOptions::num_threads = T and no row threshold (threads at
// every size, to show where they start to pay). With T = 1 the work is single-threaded and its
// CPU time (thread CPU) is its cost even when other processes share the cores and inflate the
// wall time; with T = 2 the CPU column is the calling thread's share only.
//
// Run: OPENBLAS_NUM_THREADS=1 ./benchmarks/step_breakdown_benchmarks --benchmark_repetitions=3
//        --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <string>

#include "softcut/fem/corotational_assembler.h"
#include "softcut/fem/dirichlet_constraints.h"
#include "softcut/fem/fem_state.h"
#include "softcut/fem/fem_system.h"
#include "softcut/fem/integrator.h"
#include "softcut/fem/linear_solver.h"
#include "softcut/fem/mesh_generators.h"
#include "issue_beam_setup.h"

namespace softcut::fem {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Wall time spent in setup() and solve() of the wrapped solver since the last reset.
struct SolverTimes {
  double setup_seconds = 0.0;
  double solve_seconds = 0.0;
};

class TimedLinearSolver final : public LinearSolver {
 public:
  TimedLinearSolver(std::unique_ptr<LinearSolver> inner, SolverTimes& times)
      : inner_(std::move(inner)), times_(times) {}

  std::string_view name() const override { return inner_->name(); }
  bool accepts(SymmetricStorage storage) const override { return inner_->accepts(storage); }
  void setup(const SparseMatrix& matrix) override {
    const Clock::time_point start = Clock::now();
    inner_->setup(matrix);
    times_.setup_seconds += seconds_since(start);
  }
  void setup_lower_triangle(const SparseMatrix& lower) override {
    const Clock::time_point start = Clock::now();
    inner_->setup_lower_triangle(lower);
    times_.setup_seconds += seconds_since(start);
  }
  LinearSolveReport solve(const Eigen::VectorXd& rhs, Eigen::VectorXd& solution) override {
    const Clock::time_point start = Clock::now();
    const LinearSolveReport report = inner_->solve(rhs, solution);
    times_.solve_seconds += seconds_since(start);
    return report;
  }
  void set_default_num_threads(int num_threads) override { inner_->set_default_num_threads(num_threads); }
  void notify_topology_change(bool pattern_changed) override { inner_->notify_topology_change(pattern_changed); }
  void notify_topology_change(const LinearSystemChange& change) override { inner_->notify_topology_change(change); }

 private:
  std::unique_ptr<LinearSolver> inner_;
  SolverTimes& times_;
};

SolverTimes& solver_times() {
  static SolverTimes times;
  return times;
}


void step_breakdown(benchmark::State& state, const std::string& solver) {
  register_linear_solver("timed-" + solver, [solver](const LinearSolverOptions& options) {
    return std::make_unique<TimedLinearSolver>(make_linear_solver(solver, options), solver_times());
  });
  const TetMesh mesh = make_beam_mesh(static_cast<int>(state.range(0)));
  FemSystem system(mesh, benchmarks::issue_system_options());
  benchmarks::fix_beam_end(system, mesh);
  auto integrator = make_integrator("backward-euler", benchmarks::issue_integrator_options("timed-" + solver));
  const FemState rest_state = make_rest_state(mesh);
  FemState fem_state = rest_state;
  integrator->step(system, fem_state, 0.01);  // symbolic analysis, first preconditioner
  int steps_in_fall = 1;

  // Stored as the step stores it: the lower triangle for a solver that accepts it.
  const SymmetricStorage storage = make_linear_solver(solver)->accepts(SymmetricStorage::lower_triangle)
                                       ? SymmetricStorage::lower_triangle
                                       : SymmetricStorage::full;
  SparseMatrix stiffness = system.assembler().pattern().make_matrix(storage);
  Eigen::VectorXd stiffness_times_velocity;
  ElasticForces forces;
  const double h = 0.01;
  const double stiffness_weight = h * system.damping().stiffness_coefficient + h * h;
  double step_seconds = 0.0, assembly_seconds = 0.0;
  int linear_iterations = 0;
  solver_times() = {};
  for (auto _ : state) {
    if (steps_in_fall == benchmarks::kStepsPerFall) {  // not timed
      fem_state = rest_state;
      steps_in_fall = 0;
    }
    const Clock::time_point start = Clock::now();
    linear_iterations += integrator->step(system, fem_state, 0.01).linear_iterations;
    ++steps_in_fall;
    const double step = seconds_since(start);
    state.SetIterationTime(step);
    step_seconds += step;
    // The assembly the next step will do (same positions, except before a restart from rest),
    // outside the timed region.
    const Clock::time_point assembly_start = Clock::now();
    system.assembler().assemble_weighted_tangent(fem_state.positions, fem_state.velocities, system.stiffness_mode(),
                                                 stiffness_weight, forces, storage, stiffness,
                                                 stiffness_times_velocity);
    assembly_seconds += seconds_since(assembly_start);
    benchmark::DoNotOptimize(stiffness.valuePtr());
  }
  const auto per_step_ms = [](double seconds) {
    return benchmark::Counter(1e3 * seconds, benchmark::Counter::kAvgIterations);
  };
  const SolverTimes times = solver_times();
  state.counters["setup_ms"] = per_step_ms(times.setup_seconds);
  state.counters["solve_ms"] = per_step_ms(times.solve_seconds);
  state.counters["assembly_ms"] = per_step_ms(assembly_seconds);
  state.counters["other_ms"] =
      per_step_ms(step_seconds - times.setup_seconds - times.solve_seconds - assembly_seconds);
  state.counters["linear_iterations"] = benchmark::Counter(linear_iterations, benchmark::Counter::kAvgIterations);
  state.counters["tets"] = static_cast<double>(mesh.num_tets());
}

// The right-hand side of the solves: smooth, as the loads of a step are.
Eigen::VectorXd smooth_rhs(Eigen::Index size) {
  Eigen::VectorXd b(size);
  for (Eigen::Index i = 0; i < size; ++i) b(i) = std::sin(0.001 * static_cast<double>(i)) + 0.1;
  return b;
}

void linear_solve(benchmark::State& state, const std::string& solver_name) {
  const TetMesh mesh = make_beam_mesh(static_cast<int>(state.range(0)));
  FemSystem system(mesh, benchmarks::issue_system_options());
  benchmarks::fix_beam_end(system, mesh);
  IntegratorOptions integrator_options;
  integrator_options.linear_solver = "pcg-jacobi";  // only its matrices are used
  auto integrator = make_integrator("backward-euler", integrator_options);
  FemState fem_state = make_rest_state(mesh);
  SparseMatrix matrices[2];
  for (SparseMatrix& matrix : matrices) {
    integrator->step(system, fem_state, 0.01);
    matrix = *integrator->last_system_matrix();
  }
  const Eigen::VectorXd b = smooth_rhs(matrices[0].rows());
  LinearSolverOptions options{.relative_tolerance = 1e-6};
  options.num_threads = static_cast<int>(state.range(1));
  options.parallel_min_rows = 0;  // threads at every size: where do they start to pay?
  auto solver = make_linear_solver(solver_name, options);
  // Stored as the step gives it: the lower triangle for a solver that accepts it.
  const bool lower = solver->accepts(SymmetricStorage::lower_triangle);
  if (lower)
    for (SparseMatrix& matrix : matrices) matrix = SparseMatrix(matrix.triangularView<Eigen::Lower>());
  const auto set_up = [&](const SparseMatrix& matrix) {
    if (lower)
      solver->setup_lower_triangle(matrix);
    else
      solver->setup(matrix);
  };
  set_up(matrices[1]);  // symbolic analysis, first preconditioner
  Eigen::VectorXd x;
  int iterations = 0, k = 0;
  for (auto _ : state) {
    set_up(matrices[k++ % 2]);
    x.setZero(b.size());
    iterations += solver->solve(b, x).iterations;
  }
  state.counters["linear_iterations"] = benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
}

BENCHMARK_CAPTURE(linear_solve, cholmod, std::string("cholmod"))
    ->ArgsProduct({{4, 8, 12}, {1, 2}})->ArgNames({"n", "threads"})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(linear_solve, pcg_jacobi, std::string("pcg-jacobi"))
    ->ArgsProduct({{4, 8, 12}, {1, 2}})->ArgNames({"n", "threads"})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(linear_solve, pcg_ic, std::string("pcg-ic"))
    ->ArgsProduct({{4, 8, 12}, {1, 2}})->ArgNames({"n", "threads"})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(linear_solve, pcg_factor, std::string("pcg-factor"))
    ->ArgsProduct({{4, 8, 12}, {1, 2}})->ArgNames({"n", "threads"})->Unit(benchmark::kMillisecond);

BENCHMARK_CAPTURE(step_breakdown, cholmod, std::string("cholmod"))
    ->Arg(4)->Arg(8)->Arg(12)->ArgName("n")->Unit(benchmark::kMillisecond)->UseManualTime();
BENCHMARK_CAPTURE(step_breakdown, eigen_ldlt, std::string("eigen-ldlt"))
    ->Arg(4)->Arg(8)->Arg(12)->ArgName("n")->Unit(benchmark::kMillisecond)->UseManualTime();
BENCHMARK_CAPTURE(step_breakdown, pcg_jacobi, std::string("pcg-jacobi"))
    ->Arg(4)->Arg(8)->Arg(12)->ArgName("n")->Unit(benchmark::kMillisecond)->UseManualTime();
BENCHMARK_CAPTURE(step_breakdown, pcg_ic, std::string("pcg-ic"))
    ->Arg(4)->Arg(8)->Arg(12)->ArgName("n")->Unit(benchmark::kMillisecond)->UseManualTime();
BENCHMARK_CAPTURE(step_breakdown, pcg_factor, std::string("pcg-factor"))
    ->Arg(4)->Arg(8)->Arg(12)->ArgName("n")->Unit(benchmark::kMillisecond)->UseManualTime();

}  // namespace
}  // namespace softcut::fem

BENCHMARK_MAIN();
