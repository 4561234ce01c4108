// Scaling (issue 5, item 4): the time of one FEM step and of one cut step against mesh size, from
// about 1k to 200k tets, with the exponent p of time ~ tets^p fitted by least squares on log-log.
//
// Meshes: boxes of 10 x 5 x 5 cm (kidney-sized) split into 2m x m x m cubes of six tets
// (12 m^3 tets; m = 4 .. 26 gives 768 .. 210 912 tets). Physics as issue 3's benchmark: E = 1e4 Pa,
// nu = 0.45, rho = 1000 kg/m^3, the x = 0 face fixed, gravity, dt = 0.01 s, two assembly threads.
//
// FEM step: one linearised backward Euler step, per linear solver (cholmod; pcg-jacobi and pcg-ic
// at relative tolerance 1e-6 as issue 3), after one untimed step (symbolic analysis, first
// preconditioner); the median of the timed steps.
// Cut step: a straight blade through the whole height of the box, in a tilted plane that meets no
// grid vertex, advancing along y at hand speed (0.1 m/s at a 60 Hz haptic-visual loop: 1.67 mm per
// step) whatever the mesh size, for every cutter variant coupling::cutter_variants() lists. Its cost
// is the cutter's step plus the FEM's local update (FemSystem::apply_topology_change); the medians
// are over the steps after the blade entered the box. A cut step should follow the tets the blade
// touches (about (blade area / h^2), i.e. tets^(2/3) at a fixed blade), not the whole mesh.
//
// Times: wall clock and process CPU time (std::clock, all threads); on a shared machine the CPU
// time is the one other jobs do not inflate (scaling.sh plots it); fits.csv fits both.
// Output in --out DIR: scaling.csv (one row per size and series), fits.csv (exponent per series).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "experiment_output.h"
#include "softcut/coupling/simulation.h"
#include "softcut/cutting/cutter_variant.h"
#include "softcut/cutting/topology_change.h"
#include "softcut/fem/dirichlet_constraints.h"
#include "softcut/fem/fem_system.h"
#include "softcut/fem/integrator.h"
#include "softcut/fem/mesh_generators.h"

namespace softcut::experiments {
namespace {

constexpr double kLength = 0.10, kWidth = 0.05, kHeight = 0.05;  // [m]
constexpr double kDt = 0.01;
constexpr double kBladeAdvance = 0.1 / 60.0;  // [m per step]: 0.1 m/s at 60 Hz
constexpr double kBladePhase = 0.4321;         // of the blade's positions against the advance
const fem::Material kMaterial{.youngs_modulus = 1e4, .poisson_ratio = 0.45, .density = 1000};

struct Options {
  std::filesystem::path out = "benchmarks/results/scaling";
  std::vector<int> cells{4, 6, 9, 13, 19, 26};  // m: 2m x m x m cubes
  int fem_steps = 3;
  int cut_steps = 12;
  std::vector<std::string> solvers{"cholmod", "pcg-jacobi", "pcg-ic"};
};

struct Sample {
  int cells = 0;
  std::size_t tets = 0;
  std::size_t nodes = 0;
  std::string series;  // fem-step/<solver>, cut/<variant>, update/<variant>, cut+update/<variant>
  double median_ms = 0.0;      // wall clock
  double median_cpu_ms = 0.0;  // CPU time of the process (all its threads): what other jobs on a
                               // shared machine do not inflate
  double extra = 0.0;  // linear iterations per step (FEM) or tets added per step (cut)
  std::string error;
};

Sample sample_of(int cells, const fem::TetMesh& mesh, std::string series) {
  Sample sample;
  sample.cells = cells;
  sample.tets = mesh.num_tets();
  sample.nodes = mesh.num_nodes();
  sample.series = std::move(series);
  return sample;
}

double median(std::vector<double> values) {
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// Wall clock and process CPU time, read together.
struct Clock {
  std::chrono::steady_clock::time_point wall = std::chrono::steady_clock::now();
  std::clock_t cpu = std::clock();
};
struct Elapsed {
  double wall_ms = 0.0;
  double cpu_ms = 0.0;
};
Elapsed since(const Clock& start) {
  const Clock now;
  return {std::chrono::duration<double, std::milli>(now.wall - start.wall).count(),
          1000.0 * static_cast<double>(now.cpu - start.cpu) / CLOCKS_PER_SEC};
}

fem::TetMesh box(int m) {
  return fem::make_box_mesh(fem::BoxMeshSpec{fem::Vec3::Zero(), fem::Vec3(kLength, kWidth, kHeight), {2 * m, m, m}});
}

Sample fem_step(const fem::TetMesh& mesh, int m, const std::string& solver, int steps) {
  Sample sample = sample_of(m, mesh, "fem-step/" + solver);
  try {
    fem::FemSystemOptions options;
    options.material = kMaterial;
    options.loads.gravity = fem::Vec3(0, 0, -9.81);
    options.num_threads = 2;
    fem::FemSystem system(mesh, options);
    system.constraints().fix(mesh, fem::nodes_in_box(mesh, fem::Vec3(-1, -1, -1), fem::Vec3(1e-9, 1, 1)));
    fem::IntegratorOptions integrator_options;
    integrator_options.linear_solver = solver;
    integrator_options.linear_solver_options.relative_tolerance = 1e-6;
    const auto integrator = fem::make_integrator("backward-euler", integrator_options);
    fem::FemState state = fem::make_rest_state(mesh);
    integrator->step(system, state, kDt);  // symbolic analysis, first preconditioner: untimed
    std::vector<double> wall, cpu;
    double iterations = 0;
    for (int i = 0; i < steps; ++i) {
      const Clock start;
      iterations += integrator->step(system, state, kDt).linear_iterations;
      const Elapsed elapsed = since(start);
      wall.push_back(elapsed.wall_ms);
      cpu.push_back(elapsed.cpu_ms);
    }
    sample.median_ms = median(wall);
    sample.median_cpu_ms = median(cpu);
    sample.extra = iterations / steps;
  } catch (const std::exception& error) {
    sample.error = error.what();
  }
  return sample;
}

// The blade's cutting edge at travel y: a segment through the whole height, in the plane
// x = x0 + 0.1 y + 0.05 z (tilted so that it meets no grid vertex, edge or face exactly).
cutting::BladePose blade_at(double cell_size, double y) {
  const double x0 = 0.5 * kLength + 0.37 * cell_size;
  const auto on_plane = [&](double z) { return cutting::Vec3(x0 + 0.1 * y + 0.05 * z, y, z); };
  return cutting::BladePose{{on_plane(-0.5 * cell_size), on_plane(kHeight + 0.6 * cell_size)}};
}

std::vector<Sample> cut_steps(const fem::TetMesh& original, int m, const std::string& variant, int steps) {
  Sample cut = sample_of(m, original, "cut/" + variant), update = sample_of(m, original, "update/" + variant),
         total = sample_of(m, original, "cut+update/" + variant);
  try {
    fem::TetMesh mesh = original;
    fem::FemSystemOptions options;
    options.material = kMaterial;
    options.num_threads = 2;
    fem::FemSystem system(mesh, options);
    cutting::Cutter cutter(cutting::parse_cutter_variant(variant), mesh);
    const double cell_size = kWidth / m;
    // The first step enters the box. The phase keeps every step's end off the grid planes
    // y = j h (h / advance = 30 / m is rational: a phase of 0.5 would land on them).
    double y = (kBladePhase - 1.0) * kBladeAdvance;
    // wall and CPU milliseconds per step: [0] cutter, [1] FEM update, [2] both
    std::vector<double> wall[3], cpu[3];
    double added = 0;
    for (int i = 0; i < steps; ++i, y += kBladeAdvance) {
      const Clock start;
      const cutting::CutStepReport report = cutter.step(blade_at(cell_size, y), blade_at(cell_size, y + kBladeAdvance));
      const Elapsed cutter_time = since(start);
      const Clock update_start;
      system.apply_topology_change(cutting::to_fem_change(report.change, mesh));
      const Elapsed update_time = since(update_start);
      if (i == 0) continue;  // the entry step cuts a partial strip
      wall[0].push_back(cutter_time.wall_ms);
      wall[1].push_back(update_time.wall_ms);
      wall[2].push_back(cutter_time.wall_ms + update_time.wall_ms);
      cpu[0].push_back(cutter_time.cpu_ms);
      cpu[1].push_back(update_time.cpu_ms);
      cpu[2].push_back(cutter_time.cpu_ms + update_time.cpu_ms);
      added += report.counters.tets_added;
    }
    Sample* parts[3] = {&cut, &update, &total};
    for (int k = 0; k < 3; ++k) {
      parts[k]->median_ms = median(wall[k]);
      parts[k]->median_cpu_ms = median(cpu[k]);
    }
    cut.extra = total.extra = added / std::max<std::size_t>(1, wall[0].size());
  } catch (const std::exception& error) {
    cut.error = update.error = total.error = error.what();
  }
  return {cut, update, total};
}

struct Fit {
  double exponent = std::nan("");
  double prefactor_ms = std::nan("");  // time = prefactor * (tets / 1000)^exponent
  int points = 0;
};

// Least squares line through (log tets, log time), time = sample.*member.
Fit fit_power_law(const std::vector<const Sample*>& samples, double Sample::*member) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (const Sample* s : samples) {
    if (!s->error.empty() || !(s->*member > 0.0)) continue;
    const double x = std::log(static_cast<double>(s->tets) / 1000.0), y = std::log(s->*member);
    sx += x, sy += y, sxx += x * x, sxy += x * y, ++n;
  }
  Fit fit;
  fit.points = n;
  if (n < 2) return fit;
  fit.exponent = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  fit.prefactor_ms = std::exp((sy - fit.exponent * sx) / n);
  return fit;
}

Options parse_options(int argc, char** argv) {
  Options options;
  bool full = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--out") {
      options.out = option_value(argc, argv, i, arg);
    } else if (arg == "--full") {
      full = true;
    } else if (arg == "--cells") {
      options.cells.clear();
      for (const std::string& item : split_list(option_value(argc, argv, i, arg))) {
        const double m = parse_number(item, arg);
        if (m < 1 || m != std::floor(m)) throw std::invalid_argument("--cells: '" + item + "' is not a positive integer");
        options.cells.push_back(static_cast<int>(m));
      }
    } else if (arg == "--solvers") {
      options.solvers = split_list(option_value(argc, argv, i, arg));
    } else if (arg == "--help" || arg == "-h") {
      std::cout << "usage: scaling_experiment [--out DIR] [--full] [--cells m1,m2,...] [--solvers a,b]\n"
                   "  boxes of 2m x m x m cubes (12 m^3 tets); default m = 4,6,9,13,19,26 (768 .. 210912 tets),\n"
                   "  3 timed FEM steps and 12 cut steps; --full: 10 FEM steps, 24 cut steps\n";
      std::exit(0);
    } else {
      throw std::invalid_argument("unknown option '" + arg + "' (see --help)");
    }
  }
  if (full) {
    options.fem_steps = 10;
    options.cut_steps = 24;
  }
  if (options.cells.empty()) throw std::invalid_argument("--cells needs at least one size");
  return options;
}

int run_experiment(const Options& options) {
  std::filesystem::create_directories(options.out);
  std::vector<Sample> samples;
  for (int m : options.cells) {
    const fem::TetMesh mesh = box(m);
    std::cerr << "scaling: " << mesh.num_tets() << " tets\n";
    for (const std::string& solver : options.solvers) {
      samples.push_back(fem_step(mesh, m, solver, options.fem_steps));
      std::cerr << "  " << samples.back().series << ": " << samples.back().median_ms << " ms " << samples.back().error << '\n';
    }
    for (const std::string& variant : coupling::cutter_variants())
      for (Sample& sample : cut_steps(mesh, m, variant, options.cut_steps)) {
        std::cerr << "  " << sample.series << ": " << sample.median_ms << " ms " << sample.error << '\n';
        samples.push_back(std::move(sample));
      }
  }

  std::ofstream csv(options.out / "scaling.csv");
  csv << "series,cells,tets,nodes,median_ms,median_cpu_ms,per_step,error\n";
  std::map<std::string, std::vector<const Sample*>> by_series;
  for (const Sample& s : samples) {
    csv << s.series << ',' << s.cells << ',' << s.tets << ',' << s.nodes << ',' << csv_number(s.median_ms) << ','
        << csv_number(s.median_cpu_ms) << ',' << csv_number(s.extra) << ",\"" << s.error << "\"\n";
    by_series[s.series].push_back(&s);
  }
  std::ofstream fits(options.out / "fits.csv");
  fits << "series,exponent,prefactor_ms_at_1k_tets,points,cpu_exponent,cpu_prefactor_ms_at_1k_tets\n";
  for (const auto& [series, list] : by_series) {
    const Fit wall = fit_power_law(list, &Sample::median_ms), cpu = fit_power_law(list, &Sample::median_cpu_ms);
    fits << series << ',' << csv_number(wall.exponent) << ',' << csv_number(wall.prefactor_ms) << ',' << wall.points
         << ',' << csv_number(cpu.exponent) << ',' << csv_number(cpu.prefactor_ms) << '\n';
  }
  return 0;
}

}  // namespace
}  // namespace softcut::experiments

int main(int argc, char** argv) {
  try {
    return softcut::experiments::run_experiment(softcut::experiments::parse_options(argc, argv));
  } catch (const std::exception& error) {
    std::cerr << "scaling_experiment: " << error.what() << '\n';
    return 1;
  }
}
