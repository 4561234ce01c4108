// Solver stability per cutting variant (issue 5, item 2): after the same cut of the same mesh,
// which variant keeps which solver stable, and where in the (E, nu, dt) range.
//
// The cut: the scene's mesh and blade (default scenes/kidney-hybrid-cut.json), cut on the rest
// shape by every variant coupling::cutter_variants() lists (so a new variant appears by itself;
// those that snap (all but the baselines) also with 5 % and 15 % snapping, named "variant:0.05" and
// "variant:0.15"),
// stepping the blade over the scene's keyframes at the scene's dt exactly as Simulation does,
// then withdrawing it; "uncut" is the reference. A cut through the whole organ leaves two halves,
// so both end caps along the longest axis are held (the scene holds one), and each half hangs
// from its own pole under gravity, without damping (numerical dissipation is what is measured).
//
// Per variant, on the cut rest mesh: min dihedral angle and slivers (tets whose min dihedral is
// below 5 / 10 / 20 degrees). Per variant and (E, nu): lambda_max(M^-1 K) by power iteration
// and the explicit critical step 2 / sqrt(lambda_max). Per variant and (E, nu, dt), from rest:
//   backward Euler + CHOLMOD, N steps: CHOLMOD's condition estimate 1 / rcond of the first
//     system matrix M + h^2 K, energy drift, inverted tets;
//   backward Euler + pcg-jacobi and + pcg-ic at relative tolerance 1e-8, min(N, 10) steps:
//     iterations per step, converged or not (cap = number of unknowns), IC breakdown;
//   symplectic Euler, N steps: energy drift, inverted tets, divergence.
// Variants whose cut leaves exactly the same mesh as an earlier one (the same rest positions and
// tets in the same slots: on the rest shape progressive SS, its shortcut and the unsnapped hybrid
// end identical) share its results: every run is deterministic, so running them again would
// only repeat the same numbers; meshes.csv and tables.md say which.
// Energy drift = (E_total(t) - E_total(0)) / E_scale with E_scale = max over the backward Euler
// run of (kinetic + elastic energy): the energy of the motion itself, the same for both
// integrators of one cell (E_total includes gravity, so its own value depends on the origin).
//
// Output in --out DIR: stability.csv (one row per variant and (E, nu, dt)), meshes.csv,
// summary.csv (per variant, the cells where each solver stayed stable), tables.md (the tables
// of report.md). benchmarks/experiments/solver_stability.sh runs this and draws the plots.

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <tuple>
#include <string>
#include <vector>

#include "experiment_output.h"
#include "stability_results.h"
#include "softcut/cutting/blade_trajectory.h"
#include "softcut/coupling/simulation.h"
#include "softcut/cutting/cutter_variant.h"
#include "softcut/fem/dirichlet_constraints.h"
#include "softcut/fem/linear_solver.h"
#include "softcut/fem/mesh_quality.h"
#include "softcut/fem/stability_probes.h"
#include "softcut/scenes/scene.h"
#include "softcut/scenes/scene_builder.h"

namespace softcut::experiments {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPcgTolerance = 1e-8;
// An explicit run whose energy error exceeds this many times the motion's energy has blown up:
// stop it there (the exponential growth would reach Inf anyway, only later).
constexpr double kBlowUpDrift = 1e3;
// Energy drift bounds for the verdicts: a stable explicit run keeps its energy error below the
// motion's energy; backward Euler may only lose energy (its drift is <= 0 up to this tolerance).
constexpr double kExplicitBoundedDrift = 1.0;
constexpr double kImplicitGrowthTolerance = 0.01;

struct Options {
  std::filesystem::path scene = "scenes/kidney-hybrid-cut.json";
  std::filesystem::path out = "benchmarks/results/solver-stability";
  int steps = 50;
  int pcg_steps = 3;  // --full: 10
  double anchor_fraction = 0.09;  // end caps held: this fraction of the long extent at each end
  std::vector<double> youngs_moduli{1e3, 1e5, 1e7};
  std::vector<double> poisson_ratios{0.45, 0.49, 0.499};
  std::vector<double> time_steps{1e-4, 1e-3, 1e-2};
  std::vector<std::string> variants;  // empty: uncut + every coupling::cutter_variants() (+ snapping)
};

// The snap thresholds the default variant list adds to every variant that snaps (the paper's 5 %
// and 15 %, Figs. 7-10).
constexpr double kDefaultSnapThresholds[] = {0.05, 0.15};

// ---- the cut ----

cutting::BladeTrajectory scene_trajectory(const scenes::CutterSpec& spec) {
  std::vector<cutting::BladeKeyframe> keyframes;
  for (const scenes::BladeKeyframe& k : spec.trajectory)
    keyframes.push_back(cutting::BladeKeyframe{
        k.time, k.position,
        Eigen::Quaterniond(Eigen::AngleAxisd(k.rotation_degrees * std::numbers::pi / 180.0, k.rotation_axis))});
  return cutting::BladeTrajectory(spec.blade_points, keyframes);
}

// The scene's cut on the rest shape: the blade steps over [t, t + dt] as in Simulation::cut.
CutMesh cut_with(const std::string& variant, const fem::TetMesh& original, const scenes::Scene& scene) {
  CutMesh result;
  result.variant = variant;
  fem::TetMesh mesh = original;
  const auto start = std::chrono::steady_clock::now();
  try {
    if (variant != kUncut) {
      if (!scene.cutter) throw std::invalid_argument("the scene has no cutter");
      const cutting::BladeTrajectory trajectory = scene_trajectory(*scene.cutter);
      // "name:delta" runs the variant with a snap threshold (a variant that snaps).
      const auto colon = variant.find(':');
      const double snap = colon == std::string::npos
                              ? 0.0
                              : parse_number(variant.substr(colon + 1), "--variants (snap threshold of " + variant + ")");
      cutting::Cutter cutter(cutting::parse_cutter_variant(variant.substr(0, colon)), mesh, {}, snap);
      const double dt = scene.time.dt;
      for (long long step = 0;; ++step) {
        const double t0 = static_cast<double>(step) * dt, t1 = t0 + dt;
        if (const auto interval = trajectory.active_interval(t0, t1))
          cutter.step(trajectory.pose(interval->first), trajectory.pose(interval->second));
        if (t1 >= trajectory.end_time()) break;
      }
      cutter.withdraw();
    }
    result.quality = fem::measure_mesh_quality(mesh, mesh.rest_positions());
    for (std::size_t node = 0; node < mesh.num_nodes(); ++node)
      if (mesh.tets_of_node(static_cast<fem::NodeId>(node)).empty()) ++result.orphan_nodes;
    result.mesh = std::move(mesh);
  } catch (const std::exception& error) {
    result.error = error.what();
  }
  result.cut_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

// Whether two cuts left the same mesh: the same rest positions and the same live tets in the same
// slots (bit for bit: the runs on them would then repeat the same numbers).
bool same_mesh(const fem::TetMesh& a, const fem::TetMesh& b) {
  if (a.num_nodes() != b.num_nodes() || a.num_tets() != b.num_tets() || a.tet_slot_count() != b.tet_slot_count())
    return false;
  if (!std::equal(a.rest_positions().begin(), a.rest_positions().end(), b.rest_positions().begin())) return false;
  for (std::size_t slot = 0; slot < a.tet_slot_count(); ++slot) {
    const auto tet = static_cast<fem::TetId>(slot);
    if (a.is_live(tet) != b.is_live(tet) || (a.is_live(tet) && a.tet(tet) != b.tet(tet))) return false;
  }
  return true;
}

// Nodes of the two end caps along the mesh's longest axis (nodes that some tet uses).
std::vector<fem::NodeId> end_cap_nodes(const fem::TetMesh& mesh, double fraction) {
  Eigen::AlignedBox3d bounds;
  for (std::size_t node = 0; node < mesh.num_nodes(); ++node)
    if (!mesh.tets_of_node(static_cast<fem::NodeId>(node)).empty())
      bounds.extend(mesh.rest_position(static_cast<fem::NodeId>(node)));
  Eigen::Index axis = 0;
  bounds.sizes().maxCoeff(&axis);
  fem::Vec3 normal = fem::Vec3::Zero();
  normal[axis] = 1.0;
  const double cap = fraction * bounds.sizes()[axis];
  std::vector<fem::NodeId> nodes = fem::nodes_in_half_space(mesh, bounds.min() + cap * normal, normal);
  const std::vector<fem::NodeId> upper = fem::nodes_in_half_space(mesh, bounds.max() - cap * normal, -normal);
  nodes.insert(nodes.end(), upper.begin(), upper.end());
  std::erase_if(nodes, [&](fem::NodeId node) { return mesh.tets_of_node(node).empty(); });
  return nodes;
}

// ---- the runs ----

coupling::SimulationSetup make_setup(const scenes::Scene& scene, const CellConfig& config,
                                     const std::vector<fem::NodeId>& anchors, const std::string& integrator,
                                     const std::string& solver) {
  coupling::SimulationSetup setup;
  setup.system.material = fem::Material{config.youngs_modulus, config.poisson_ratio, scene.material.density};
  setup.system.stiffness_mode = scene.stiffness;
  setup.system.mass_model = fem::MassModel::lumped;
  setup.system.loads.gravity = scene.gravity;
  setup.constraints.push_back(coupling::ConstraintSet{anchors, std::nullopt});
  setup.integrator = integrator;
  setup.integrator_options.linear_solver = solver;
  setup.integrator_options.linear_solver_options.relative_tolerance = kPcgTolerance;
  setup.dt = config.dt;
  setup.probe_condition = solver == "cholmod";
  setup.probe_every = std::numeric_limits<int>::max();  // probes only where step(true) asks
  return setup;
}

// Runs `steps` steps from rest and records energies, inverted tets, iterations. `energy_scale`
// (if finite) normalises the drift; otherwise the run's own max (kinetic + elastic) does.
RunOutcome run(const fem::TetMesh& mesh, const coupling::SimulationSetup& setup, int steps, double energy_scale,
               bool stop_on_blow_up) {
  RunOutcome outcome;
  std::vector<double> total_energy;
  double iterations = 0.0, step_ms = 0.0;
  outcome.max_iterations = 0.0;
  outcome.max_energy_of_motion = 0.0;
  try {
    coupling::Simulation simulation(mesh, setup);
    total_energy.push_back(simulation.system().energies(simulation.state()).total());
    for (int step = 0; step < steps; ++step) {
      const coupling::StepMetrics metrics = simulation.step(step == 0);
      if (step == 0) outcome.condition_estimate = metrics.condition_estimate;
      ++outcome.steps_done;
      iterations += metrics.solver_iterations;
      step_ms += metrics.solve_ms;
      outcome.max_iterations = std::max(outcome.max_iterations, metrics.solver_iterations);
      outcome.max_inverted = std::max(outcome.max_inverted, static_cast<int>(metrics.inverted));
      if (setup.integrator_options.linear_solver.starts_with("pcg") && !(metrics.residual <= kPcgTolerance * 1.000001)) {
        outcome.status = "not-converged";
        outcome.message = "step " + std::to_string(step + 1) + ": relative residual " + cell(metrics.residual);
      }
      const fem::SystemEnergies energies = simulation.system().energies(simulation.state());
      total_energy.push_back(energies.total());
      outcome.max_energy_of_motion = std::max(outcome.max_energy_of_motion, energies.kinetic + energies.elastic);
      const double scale = std::isfinite(energy_scale) ? energy_scale : outcome.max_energy_of_motion;
      if (stop_on_blow_up && std::abs(total_energy.back() - total_energy.front()) > kBlowUpDrift * scale) {
        outcome.status = "diverged";
        outcome.message = "energy error above " + cell(kBlowUpDrift) + " x the motion's energy at step " +
                          std::to_string(step + 1);
        break;
      }
    }
  } catch (const fem::SimulationDiverged& error) {
    outcome.status = "diverged";
    outcome.message = error.what();
  } catch (const fem::LinearSolverError& error) {
    outcome.status = "breakdown";
    outcome.message = error.what();
  } catch (const std::exception& error) {
    outcome.status = "error";
    outcome.message = error.what();
  }
  if (outcome.steps_done > 0) {
    outcome.mean_iterations = iterations / outcome.steps_done;
    outcome.mean_step_ms = step_ms / outcome.steps_done;
  }
  const double scale = std::isfinite(energy_scale) ? energy_scale : outcome.max_energy_of_motion;
  if (total_energy.size() > 1 && scale > 0.0) {
    outcome.max_abs_drift = 0.0;
    for (double e : total_energy) outcome.max_abs_drift = std::max(outcome.max_abs_drift, std::abs(e - total_energy.front()) / scale);
    outcome.final_drift = (total_energy.back() - total_energy.front()) / scale;
  }
  return outcome;
}

CellResult run_cell(const CutMesh& cut, const scenes::Scene& scene, const CellConfig& config,
                    const std::vector<fem::NodeId>& anchors, const Options& options,
                    const std::pair<double, double>& spectrum) {
  CellResult result;
  result.variant = cut.variant;
  result.config = config;
  result.lambda_max = spectrum.first;
  result.critical_dt = spectrum.second;
  const fem::TetMesh& mesh = *cut.mesh;

  result.backward_euler = run(mesh, make_setup(scene, config, anchors, "backward-euler", "cholmod"), options.steps,
                              kNaN, false);
  RunOutcome& be = result.backward_euler;
  if (be.status.empty())
    be.status = be.final_drift > kImplicitGrowthTolerance ? "energy-growth" : "ok";
  const double scale = be.max_energy_of_motion > 0.0 ? be.max_energy_of_motion : kNaN;

  for (auto [solver, outcome] : {std::pair{"pcg-jacobi", &result.pcg_jacobi}, std::pair{"pcg-ic", &result.pcg_ic}}) {
    *outcome = run(mesh, make_setup(scene, config, anchors, "backward-euler", solver),
                   std::min(options.steps, options.pcg_steps), scale, false);
    if (outcome->status.empty()) outcome->status = "ok";
  }

  result.explicit_run = run(mesh, make_setup(scene, config, anchors, "symplectic-euler", "cholmod"), options.steps,
                            scale, true);
  RunOutcome& ex = result.explicit_run;
  if (ex.status.empty()) ex.status = ex.max_abs_drift < kExplicitBoundedDrift ? "bounded" : "unstable";
  return result;
}

// lambda_max(M^-1 K) at rest and 2 / sqrt(lambda_max), through Simulation's probe.
std::pair<double, double> spectrum_of(const fem::TetMesh& mesh, const scenes::Scene& scene, const CellConfig& config,
                                      const std::vector<fem::NodeId>& anchors) {
  coupling::SimulationSetup setup = make_setup(scene, config, anchors, "symplectic-euler", "cholmod");
  setup.probe_lambda_max = true;
  coupling::Simulation simulation(mesh, setup);
  const coupling::StepMetrics metrics = simulation.initial_metrics();
  return {metrics.lambda_max, metrics.critical_dt};
}

Options parse_options(int argc, char** argv) {
  Options options;
  bool full = false, quick = false;
  std::optional<int> steps;
  std::optional<std::vector<double>> youngs_moduli, poisson_ratios, time_steps;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--scene") options.scene = option_value(argc, argv, i, arg);
    else if (arg == "--out") options.out = option_value(argc, argv, i, arg);
    else if (arg == "--steps") steps = static_cast<int>(parse_number(option_value(argc, argv, i, arg), arg));
    else if (arg == "--full") full = true;
    else if (arg == "--quick") quick = true;
    else if (arg == "--variants") options.variants = split_list(option_value(argc, argv, i, arg));
    else if (arg == "--anchor-fraction") options.anchor_fraction = parse_number(option_value(argc, argv, i, arg), arg);
    else if (arg == "--youngs-moduli") youngs_moduli = parse_numbers(option_value(argc, argv, i, arg), arg);
    else if (arg == "--poisson-ratios") poisson_ratios = parse_numbers(option_value(argc, argv, i, arg), arg);
    else if (arg == "--time-steps") time_steps = parse_numbers(option_value(argc, argv, i, arg), arg);
    else if (arg == "--help" || arg == "-h") {
      std::cout << "usage: solver_stability [--scene FILE] [--out DIR] [--steps N] [--full | --quick] [--variants a,b,...]\n"
                   "                        [--anchor-fraction F] [--youngs-moduli E,...] [--poisson-ratios nu,...]\n"
                   "                        [--time-steps dt,...]\n"
                   "  default 50 steps per run (3 for the PCG runs) over the 27-point (E, nu, dt) grid\n"
                   "  (E 1e3,1e5,1e7 Pa; nu 0.45,0.49,0.499; dt 1e-4,1e-3,1e-2 s);\n"
                   "  --full: 500 steps (10 for PCG); --quick: the 8 corners of the grid, 20 steps;\n"
                   "  --youngs-moduli / --poisson-ratios / --time-steps replace one axis of the grid;\n"
                   "  variants: uncut, a cutter variant, or variant:threshold (a variant that snaps);\n"
                   "  default: uncut, every variant, and those that snap with 5 % and 15 % snapping\n";
      std::exit(0);
    } else {
      throw std::invalid_argument("unknown option '" + arg + "' (see --help)");
    }
  }
  if (quick && full) throw std::invalid_argument("--quick and --full exclude each other");
  if (quick) {  // the corners of the grid: 8 cells, 20 steps
    options.youngs_moduli = {1e3, 1e7};
    options.poisson_ratios = {0.45, 0.499};
    options.time_steps = {1e-4, 1e-2};
  }
  if (youngs_moduli) options.youngs_moduli = *youngs_moduli;
  if (poisson_ratios) options.poisson_ratios = *poisson_ratios;
  if (time_steps) options.time_steps = *time_steps;
  for (double e : options.youngs_moduli)
    if (!(e > 0.0)) throw std::invalid_argument("--youngs-moduli: " + cell(e) + " is not > 0");
  for (double nu : options.poisson_ratios)
    if (!(nu > -1.0 && nu < 0.5)) throw std::invalid_argument("--poisson-ratios: " + cell(nu) + " is not in (-1, 0.5)");
  for (double dt : options.time_steps)
    if (!(dt > 0.0)) throw std::invalid_argument("--time-steps: " + cell(dt) + " is not > 0");
  options.steps = steps.value_or(full ? 500 : quick ? 20 : 50);
  if (full) options.pcg_steps = 10;
  if (options.steps < 1) throw std::invalid_argument("--steps must be >= 1");
  if (!(options.anchor_fraction > 0.0 && options.anchor_fraction < 0.5))
    throw std::invalid_argument("--anchor-fraction must be in (0, 0.5)");
  if (options.variants.empty()) {
    options.variants.push_back(kUncut);
    for (const std::string& v : coupling::cutter_variants()) {
      options.variants.push_back(v);
      if (cutting::Cutter::snaps(cutting::parse_cutter_variant(v)))
        for (double threshold : kDefaultSnapThresholds) options.variants.push_back(v + ":" + csv_number(threshold));
    }
  }
  return options;
}

int run_experiment(const Options& options) {
  const scenes::Scene scene = scenes::load_scene(options.scene);
  const fem::TetMesh original = scenes::build_scene_mesh(scene);
  std::filesystem::create_directories(options.out);

  std::vector<CutMesh> cuts;
  for (const std::string& variant : options.variants) {
    cuts.push_back(cut_with(variant, original, scene));
    std::cerr << "solver_stability: cut " << variant << ": "
              << (cuts.back().mesh ? std::to_string(cuts.back().quality.tets) + " tets" : cuts.back().error) << '\n';
  }

  std::vector<CellResult> cells;
  for (auto cut_it = cuts.begin(); cut_it != cuts.end(); ++cut_it) {
    CutMesh& cut = *cut_it;
    if (!cut.mesh) continue;
    // An earlier variant (that ran its own cells) with the same mesh: reuse its results.
    const auto twin = std::find_if(cuts.begin(), cut_it, [&](const CutMesh& earlier) {
      return earlier.mesh && earlier.same_as.empty() && same_mesh(*earlier.mesh, *cut.mesh);
    });
    if (twin != cut_it) {
      cut.same_as = twin->variant;
      std::vector<CellResult> copies;
      for (const CellResult& c : cells)
        if (c.variant == twin->variant) copies.push_back(c);
      for (CellResult& c : copies) c.variant = cut.variant;
      cells.insert(cells.end(), copies.begin(), copies.end());
      std::cerr << "solver_stability: " << cut.variant << " left the same mesh as " << twin->variant
                << ": its results are reused\n";
      continue;
    }
    const std::vector<fem::NodeId> anchors = end_cap_nodes(*cut.mesh, options.anchor_fraction);
    for (double youngs_modulus : options.youngs_moduli)
      for (double poisson_ratio : options.poisson_ratios) {
        const auto spectrum = spectrum_of(*cut.mesh, scene, CellConfig{youngs_modulus, poisson_ratio, 1.0}, anchors);
        for (double dt : options.time_steps) {
          const CellConfig config{youngs_modulus, poisson_ratio, dt};
          cells.push_back(run_cell(cut, scene, config, anchors, options, spectrum));
          const CellResult& c = cells.back();
          std::cerr << "solver_stability: " << cut.variant << " E=" << youngs_modulus << " nu=" << poisson_ratio
                    << " dt=" << dt << ": BE " << c.backward_euler.status << ", jacobi " << c.pcg_jacobi.status
                    << ", ic " << c.pcg_ic.status << ", explicit " << c.explicit_run.status << '\n';
        }
      }
  }
  write_meshes_csv(options.out / "meshes.csv", cuts);
  write_stability_csv(options.out / "stability.csv", cells);
  write_summary_csv(options.out / "summary.csv", cuts, cells);
  write_stability_map(options.out / "stability_map.dat", cuts, cells);
  write_tables(options.out / "tables.md", cuts, cells, options.steps, options.pcg_steps);
  return 0;
}

}  // namespace
}  // namespace softcut::experiments

int main(int argc, char** argv) {
  try {
    return softcut::experiments::run_experiment(softcut::experiments::parse_options(argc, argv));
  } catch (const std::exception& error) {
    std::cerr << "solver_stability: " << error.what() << '\n';
    return 1;
  }
}
