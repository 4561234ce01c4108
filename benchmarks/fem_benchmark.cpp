// FEM benchmarks (issue 3): element kernel ns/tet, global assembly ms, and one backward Euler
// step per linear solver, on make_beam_mesh(n) cantilevers: n = 4, 8, 12 give 3840, 30720 and
// 103680 tets (the issue's ~3.4k / 25k / 100k). Setup as in the issue: E = 1e4 Pa, nu = 0.45,
// rho = 1000 kg/m^3, dt = 0.01 s, the x = 0 end fixed, gravity, PCG tolerance 1e-6.
//
// Times are wall-clock (UseRealTime: the assembly runs on two threads). Counters: `time_per_tet`
// is the wall time of one call divided by the tets (printed in s with an SI prefix: 250n = 250 ns). Steps are measured after a first
// step outside the timing, so the symbolic analysis of the direct solvers is already done (it is
// reused while the pattern stays the same, as in a run).

#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <string>

#include "softcut/fem/corotational_assembler.h"
#include "softcut/fem/corotational_tet.h"
#include "softcut/fem/fem_state.h"
#include "softcut/fem/integrator.h"
#include "softcut/fem/mesh_generators.h"

namespace softcut::fem {
namespace {

const Material kMaterial{.youngs_modulus = 1e4, .poisson_ratio = 0.45, .density = 1000};

// A deformed state of the beam: a rotation of 0.3 rad about z and small noise, so that every
// element has a rotation to extract (a rest state would flatter the SVD).
Eigen::VectorXd deformed_positions(const TetMesh& mesh) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> noise(-0.01, 0.01);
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
  const Eigen::VectorXd x = deformed_positions(mesh);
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

// Forces + exact tangent assembled into the CSR matrix; args: cells across, threads.
void BM_AssembleForcesAndExactTangent(benchmark::State& state) {
  const TetMesh mesh = make_beam_mesh(static_cast<int>(state.range(0)));
  const ElasticBody body(mesh, kMaterial);
  CorotationalAssembler assembler(body);
  assembler.set_num_threads(static_cast<int>(state.range(1)));
  const Eigen::VectorXd x = deformed_positions(mesh);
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

// One linearised backward Euler step (assembly on 2 threads + one solve) per linear solver.
void backward_euler_step(benchmark::State& state, const std::string& solver) {
  const TetMesh mesh = make_beam_mesh(static_cast<int>(state.range(0)));
  FemSystemOptions options;
  options.material = kMaterial;
  options.loads.gravity = Vec3(0, 0, -9.81);
  options.num_threads = 2;
  FemSystem system(mesh, options);
  system.constraints().fix(mesh, nodes_in_box(mesh, Vec3(-1, -1, -1), Vec3(1e-9, 2, 2)));
  IntegratorOptions integrator_options;
  integrator_options.linear_solver = solver;
  integrator_options.linear_solver_options.relative_tolerance = 1e-6;
  auto integrator = make_integrator("backward-euler", integrator_options);
  FemState fem_state = make_rest_state(mesh);
  integrator->step(system, fem_state, 0.01);  // symbolic analysis, first preconditioner
  int linear_iterations = 0;
  for (auto _ : state) linear_iterations += integrator->step(system, fem_state, 0.01).linear_iterations;
  set_per_tet_counter(state, mesh.num_tets());
  state.counters["linear_iterations"] =
      benchmark::Counter(linear_iterations, benchmark::Counter::kAvgIterations);
}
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

}  // namespace
}  // namespace softcut::fem

BENCHMARK_MAIN();
