// Speed against accuracy (issue 5, item 3), one knob at a time: the scene as shipped (default
// scenes/kidney-hybrid-cut.json: a cut while the organ sags) run with one setting changed, its
// time per step against its error relative to a reference run.
//
// Reference: the scene with dt / 4, backward Euler, CHOLMOD (a direct solve: no tolerance), the
// scene's variant. Error: the RMS over the original nodes (ids below the uncut mesh's node count,
// which every variant keeps: nodes are append-only; orphaned nodes skipped) of |x - x_ref| at the
// end of the run, divided by the RMS reference displacement |x_ref - X| over the same nodes.
// Knobs (--set overrides on the scene, as `softcut run` takes them): integrator, linear solver and
// tolerance, dt, cutting variant. Not covered: mesh resolution (there is one kidney mesh) and the
// snap threshold (snapping, built for mes and hybrid since, is not swept yet).
//
// Output in --out DIR: speed_accuracy.csv (one row per run, with the Pareto flag: no other run is
// both faster and more accurate), speed_accuracy.dat and pareto_front.dat (for gnuplot), tables.md.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "experiment_output.h"
#include "softcut/coupling/simulation.h"
#include "softcut/scenes/scene.h"
#include "softcut/scenes/scene_builder.h"

namespace softcut::experiments {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Options {
  std::filesystem::path scene = "scenes/kidney-hybrid-cut.json";
  std::filesystem::path out = "benchmarks/results/speed-accuracy";
  double duration = 0.0;  // 0: the scene's
  // Integrators besides the base backward Euler. sundials-arkode is left to --integrators: its
  // adaptive implicit steps cost minutes on this scene.
  std::vector<std::string> integrators{"backward-euler-newton", "symplectic-euler", "central-difference"};
};

struct Knob {
  std::string knob;   // integrator, solver, dt, variant
  std::string value;  // what the row shows
  std::vector<std::string> overrides;
};

struct RunResult {
  Knob knob;
  std::string status = "ok";
  long long steps = 0;
  double ms_per_step = kNaN;      // wall clock (StepMetrics::step_ms)
  double cpu_ms_per_step = kNaN;  // process CPU time: what other jobs on a shared machine do not
                                  // inflate (one thread: OPENBLAS / OMP_NUM_THREADS=1); the Pareto
                                  // front uses it
  double cut_ms_per_step = kNaN;
  double tets_growth = kNaN;  // final / initial tets
  double relative_error = kNaN;
  bool pareto = false;
  std::vector<fem::Vec3> final_positions;
  std::size_t original_nodes = 0;
  std::vector<bool> used;  // original node still used by a tet at the end
  std::string message;
};

RunResult run_scene(const Options& options, const Knob& knob, const std::vector<std::string>& extra = {}) {
  RunResult result;
  result.knob = knob;
  std::vector<std::string> overrides = knob.overrides;
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  // Frames and pictures are the CLI's business; the probes cost time the knobs do not.
  overrides.push_back("probes.energy=false");
  overrides.push_back("probes.quality=false");
  overrides.push_back("probes.inverted=false");
  try {
    scenes::Scene scene = scenes::load_scene(options.scene, overrides);
    if (options.duration > 0.0) scene.time.duration = options.duration;
    const auto simulation = scenes::build_simulation(scene);
    result.original_nodes = simulation->mesh().num_nodes();
    const std::size_t initial_tets = simulation->mesh().num_tets();
    double step_ms = 0.0, cut_ms = 0.0;
    const long long steps = scene.num_steps();
    const std::clock_t cpu_start = std::clock();
    for (long long i = 0; i < steps; ++i) {
      const coupling::StepMetrics metrics = simulation->step();
      step_ms += metrics.step_ms;
      cut_ms += metrics.cut_ms + metrics.update_ms;
      ++result.steps;
    }
    result.ms_per_step = step_ms / static_cast<double>(steps);
    result.cpu_ms_per_step =
        1000.0 * static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC / static_cast<double>(steps);
    result.cut_ms_per_step = cut_ms / static_cast<double>(steps);
    result.tets_growth = static_cast<double>(simulation->mesh().num_tets()) / static_cast<double>(initial_tets);
    result.final_positions = simulation->positions();
    result.used.resize(result.original_nodes);
    for (std::size_t node = 0; node < result.original_nodes; ++node)
      result.used[node] = !simulation->mesh().tets_of_node(static_cast<fem::NodeId>(node)).empty();
  } catch (const std::exception& error) {
    result.status = "failed";
    result.message = error.what();
  }
  return result;
}

// RMS |x - x_ref| / RMS |x_ref - X| over original nodes both runs still use.
double relative_error(const RunResult& run, const RunResult& reference, const fem::TetMesh& rest) {
  if (run.final_positions.empty() || reference.final_positions.empty()) return kNaN;
  double difference = 0.0, displacement = 0.0;
  for (std::size_t node = 0; node < reference.original_nodes; ++node) {
    if (!run.used[node] || !reference.used[node]) continue;
    difference += (run.final_positions[node] - reference.final_positions[node]).squaredNorm();
    displacement += (reference.final_positions[node] - rest.rest_position(static_cast<fem::NodeId>(node))).squaredNorm();
  }
  return displacement > 0.0 ? std::sqrt(difference / displacement) : kNaN;
}

std::vector<Knob> knobs(const scenes::Scene& scene, const Options& options) {
  std::vector<Knob> list;
  const double dt = scene.time.dt;
  list.push_back({"baseline", "backward-euler, cholmod", {}});
  for (const std::string& integrator : options.integrators) {
    // The explicit integrators refuse stiffness-proportional damping (it would need a solve), so
    // they run without it: that knob then changes the damping too, and the row says so.
    const bool explicit_integrator = integrator == "symplectic-euler" || integrator == "central-difference";
    Knob knob{"integrator", integrator, {"integrator.type=" + integrator}};
    if (explicit_integrator && scene.damping && (*scene.damping)[1] != 0.0) {
      knob.value += " (no stiffness damping)";
      knob.overrides.push_back("damping.stiffness=0");
    }
    list.push_back(knob);
  }
  for (const char* solver : {"eigen-ldlt", "pcg-factor"})
    list.push_back({"solver", solver, {std::string("solver.type=") + solver, "solver.tolerance=1e-6"}});
  for (const char* solver : {"pcg-jacobi", "pcg-ic"})
    for (const char* tolerance : {"1e-2", "1e-4", "1e-6", "1e-8"})
      list.push_back({"solver", std::string(solver) + " tol " + tolerance,
                      {std::string("solver.type=") + solver, std::string("solver.tolerance=") + tolerance}});
  for (double factor : {0.5, 2.0, 4.0}) {
    const std::string value = csv_number(dt * factor);
    list.push_back({"dt", "dt " + value, {"time.dt=" + value}});
  }
  for (const std::string& variant : coupling::cutter_variants())
    list.push_back({"variant", variant, {"cutter.variant=" + variant}});
  return list;
}

Options parse_options(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--scene") options.scene = option_value(argc, argv, i, arg);
    else if (arg == "--out") options.out = option_value(argc, argv, i, arg);
    else if (arg == "--duration") options.duration = parse_number(option_value(argc, argv, i, arg), arg);
    else if (arg == "--integrators") options.integrators = split_list(option_value(argc, argv, i, arg));
    else if (arg == "--help" || arg == "-h") {
      std::cout << "usage: speed_accuracy [--scene FILE] [--out DIR] [--duration SECONDS] [--integrators a,b,...]\n"
                   "  default integrators: backward-euler-newton, symplectic-euler, central-difference\n";
      std::exit(0);
    } else {
      throw std::invalid_argument("unknown option '" + arg + "' (see --help)");
    }
  }
  return options;
}

int run_experiment(const Options& options) {
  std::filesystem::create_directories(options.out);
  const scenes::Scene scene = scenes::load_scene(options.scene);
  const fem::TetMesh rest = scenes::build_scene_mesh(scene);
  const std::string reference_dt = csv_number(scene.time.dt / 4.0);
  std::cerr << "speed_accuracy: reference (dt " << reference_dt << ", backward-euler, cholmod)\n";
  const RunResult reference = run_scene(
      options, {"reference", "dt " + reference_dt + ", backward-euler, cholmod",
                {"time.dt=" + reference_dt, "integrator.type=backward-euler", "solver.type=cholmod"}});
  if (reference.status != "ok") throw std::runtime_error("the reference run failed: " + reference.message);

  std::vector<RunResult> runs;
  for (const Knob& knob : knobs(scene, options)) {
    // Every knob starts from the reference's integrator and solver at the scene's dt.
    std::vector<std::string> base;
    if (knob.knob != "integrator") base.push_back("integrator.type=backward-euler");
    if (knob.knob != "solver") base.push_back("solver.type=cholmod");
    Knob full = knob;
    full.overrides.insert(full.overrides.begin(), base.begin(), base.end());
    runs.push_back(run_scene(options, full));
    RunResult& run = runs.back();
    run.knob = knob;
    run.relative_error = relative_error(run, reference, rest);
    // A run that ends with non-finite or overflowing positions (an explicit integrator above its
    // critical step) has diverged even if no step threw.
    if (run.status == "ok" && !std::isfinite(run.relative_error)) run.status = "diverged";
    std::cerr << "speed_accuracy: " << knob.knob << " " << knob.value << ": " << run.status << ", "
              << run.ms_per_step << " ms/step, error " << run.relative_error << ' ' << run.message << '\n';
  }
  for (RunResult& run : runs) {
    if (run.status != "ok") continue;
    run.pareto = std::none_of(runs.begin(), runs.end(), [&](const RunResult& other) {
      return other.status == "ok" && &other != &run && other.cpu_ms_per_step <= run.cpu_ms_per_step &&
             other.relative_error <= run.relative_error &&
             (other.cpu_ms_per_step < run.cpu_ms_per_step || other.relative_error < run.relative_error);
    });
  }

  std::ofstream csv(options.out / "speed_accuracy.csv");
  csv << "knob,value,status,steps,ms_per_step,cpu_ms_per_step,cut_ms_per_step,tets_growth,relative_error,pareto,"
         "message\n";
  csv << "reference,\"" << reference.knob.value << "\",ok," << reference.steps << ','
      << csv_number(reference.ms_per_step) << ',' << csv_number(reference.cpu_ms_per_step) << ','
      << csv_number(reference.cut_ms_per_step) << ','
      << csv_number(reference.tets_growth) << ",0,0,\"\"\n";
  for (const RunResult& run : runs) {
    std::string message = run.message;
    std::replace(message.begin(), message.end(), '"', '\'');
    csv << run.knob.knob << ",\"" << run.knob.value << "\"," << run.status << ',' << run.steps << ','
        << csv_number(run.ms_per_step) << ',' << csv_number(run.cpu_ms_per_step) << ','
        << csv_number(run.cut_ms_per_step) << ','
        << csv_number(run.tets_growth) << ',' << csv_number(run.relative_error) << ',' << (run.pareto ? 1 : 0)
        << ",\"" << message << "\"\n";
  }

  // For gnuplot: one block per knob (separated by two blank lines, `index` picks one), the
  // label quoted; failed runs left out.
  std::ofstream dat(options.out / "speed_accuracy.dat");
  std::vector<std::string> knob_names;
  for (const RunResult& run : runs)
    if (std::find(knob_names.begin(), knob_names.end(), run.knob.knob) == knob_names.end())
      knob_names.push_back(run.knob.knob);
  for (const std::string& name : knob_names) {
    dat << "# " << name << "\n";
    for (const RunResult& run : runs)
      if (run.knob.knob == name && run.status == "ok")
        dat << csv_number(run.cpu_ms_per_step) << ' ' << csv_number(run.relative_error) << " \"" << run.knob.value
            << "\" " << (run.pareto ? 1 : 0) << '\n';
    dat << "\n\n";
  }
  std::ofstream front(options.out / "pareto_front.dat");
  std::vector<const RunResult*> pareto;
  for (const RunResult& run : runs)
    if (run.pareto) pareto.push_back(&run);
  std::sort(pareto.begin(), pareto.end(), [](auto* a, auto* b) { return a->cpu_ms_per_step < b->cpu_ms_per_step; });
  for (const RunResult* run : pareto) front << csv_number(run->cpu_ms_per_step) << ' ' << csv_number(run->relative_error) << '\n';

  std::ofstream table(options.out / "tables.md");
  table << "| knob | setting | status | CPU ms / step | wall ms / step | cut + update wall ms / step | tets after / before | "
           "error vs reference | Pareto |\n"
        << "|---|---|---|---|---|---|---|---|---|\n";
  table << "| reference | " << reference.knob.value << " | ok | " << cell(reference.cpu_ms_per_step) << " | "
        << cell(reference.ms_per_step) << " | "
        << cell(reference.cut_ms_per_step) << " | " << cell(reference.tets_growth) << " | 0 | |\n";
  for (const RunResult& run : runs) {
    std::string status = run.status;
    if (run.status == "failed") status = "failed at step " + std::to_string(run.steps + 1) + ": " + run.message.substr(0, 120);
    table << "| " << run.knob.knob << " | " << run.knob.value << " | " << status << " | " << cell(run.cpu_ms_per_step)
          << " | " << cell(run.ms_per_step)
          << " | " << cell(run.cut_ms_per_step) << " | " << cell(run.tets_growth) << " | "
          << cell(run.relative_error) << " | " << (run.pareto ? "**yes**" : "") << " |\n";
  }
  return 0;
}

}  // namespace
}  // namespace softcut::experiments

int main(int argc, char** argv) {
  try {
    return softcut::experiments::run_experiment(softcut::experiments::parse_options(argc, argv));
  } catch (const std::exception& error) {
    std::cerr << "speed_accuracy: " << error.what() << '\n';
    return 1;
  }
}
