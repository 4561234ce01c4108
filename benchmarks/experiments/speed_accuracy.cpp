// Speed against accuracy (issue 5, item 3), one knob at a time: the scene as shipped (default
// scenes/kidney-hybrid-cut.json: a cut while the organ sags) run with one setting changed, its
// time per step against its error relative to a reference run.
//
// Knobs (--set overrides on the scene, as `softcut run` takes them): integrator, linear solver and
// tolerance, dt, cutting variant (those that do not snap), snap threshold (the variants that snap at 0, 5,
// 15 and 30 % of the edge length), and mesh resolution (--meshes: the scene's mesh at other
// resolutions, e.g. the gmsh source meshed coarser and finer; speed_accuracy.sh makes them).
//
// Two references and two errors, both measured at the same sample points: the rest positions of
// the scene mesh's original nodes (ids below its uncut node count; nodes are append-only, so every
// variant keeps them):
//   * same-mesh error: against the scene's mesh at dt / 4, backward Euler, CHOLMOD (a direct solve:
//     no tolerance), the scene's variant. It isolates what a knob costs in accuracy on the mesh the
//     scene runs; the mesh rows have none.
//   * error vs the finest: against the finest of --meshes at dt / 4, backward Euler, CHOLMOD: the
//     issue's reference (fine dt, direct solver, finest mesh), so it adds the discretisation error
//     of the scene's mesh to every other knob's own.
// Error = RMS over the sample points of |x - x_ref| at the end of the run, over the RMS reference
// displacement |x_ref - X|. On the scene's mesh x is the node's own position (orphaned nodes
// skipped); on another mesh it is that run's piecewise-linear FEM field evaluated at the point
// (barycentric interpolation in the tet whose rest shape contains it). Common points rather than a
// scalar observable such as the tip displacement: a scalar can hide errors of opposite sign
// elsewhere, and the points are the ones the same-mesh error already uses, so both errors read
// alike. The points near the incision compare the cuts themselves (each mesh cuts its own tets).
//
// For the cutter, per run: the median cut + FEM update time of the steps with a mesh edit, the
// incision lag behind the blade at the surface and in the core (StepMetrics::incision_lag_*, the
// paper's Fig. 12), and the element growth.
//
// Output in --out DIR: speed_accuracy.csv (one row per run, with the Pareto flags: no other run is
// both at least as fast in CPU time and at least as accurate), speed_accuracy.dat,
// pareto_front.dat, pareto_front_finest.dat and cutter.dat (for gnuplot), tables.md.

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "experiment_output.h"
#include "softcut/coupling/simulation.h"
#include "softcut/cutting/cutter_variant.h"
#include "softcut/scenes/scene.h"
#include "softcut/scenes/scene_builder.h"

namespace softcut::experiments {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Options {
  std::filesystem::path scene = "scenes/kidney-hybrid-cut.json";
  std::filesystem::path out = "benchmarks/results/speed-accuracy";
  double duration = 0.0;  // 0: the scene's
  // The cutter's stats come from runs this long (0: the scene's, the whole cut): the blade may
  // not have reached the core within `duration`.
  double cutter_duration = 0.0;
  // Integrators besides the base backward Euler. sundials-arkode is left to --integrators: its
  // adaptive implicit steps cost minutes on this scene.
  std::vector<std::string> integrators{"backward-euler-newton", "symplectic-euler", "central-difference"};
  // The scene's mesh at other resolutions; the one with the most tets is the finest reference.
  std::vector<std::filesystem::path> meshes;
  std::vector<double> snap_thresholds{0.0, 0.05, 0.15, 0.3};
};

struct Knob {
  std::string knob;   // baseline, integrator, solver, dt, variant, snap, mesh
  std::string value;  // what the row shows
  std::vector<std::string> overrides;
  std::filesystem::path mesh;  // empty: the scene's mesh
};

// Mean and max of the finite values (the lag is NaN while the blade is out of the tissue).
struct FiniteStats {
  double sum = 0.0, max = kNaN;
  int count = 0;
  void add(double value) {
    if (!std::isfinite(value)) return;
    sum += value;
    max = count == 0 ? value : std::max(max, value);
    ++count;
  }
  double mean() const { return count > 0 ? sum / count : kNaN; }
};

// The cutter over a run: steps with a mesh edit, the median of their cut + update wall time (the
// median, because on a shared machine a step's wall time now and then includes being preempted),
// the lag (m), the growth.
struct CutterStats {
  std::string status = "ok";
  double duration = kNaN;  // of the run they come from (s)
  int cutting_steps = 0;
  double cut_ms_per_cutting_step = kNaN;
  FiniteStats lag_surface, lag_core;
  double tets_growth = kNaN;      // final / initial tets
  double max_tets_growth = kNaN;  // most tets during the run / initial
};

struct RunResult {
  Knob knob;
  std::string status = "ok";
  long long steps = 0;
  std::size_t initial_tets = 0;
  double ms_per_step = kNaN;      // wall clock (StepMetrics::step_ms)
  double cpu_ms_per_step = kNaN;  // process CPU time: what other jobs on a shared machine do not
                                  // inflate (one thread: OPENBLAS / OMP_NUM_THREADS=1); the Pareto
                                  // fronts use it
  double cut_ms_per_step = kNaN;  // cut + FEM update, wall, over all steps
  double tets_growth = kNaN;      // final / initial tets
  CutterStats cutter;
  // Positions at the end at the sample points, and whether the run has a value there.
  std::vector<fem::Vec3> sampled;
  std::vector<bool> sampled_valid;
  double rms_displacement = kNaN;  // RMS |x - X| at the sample points
  // On the scene's mesh, the check of the lookup: RMS |field at the point - node's position| over
  // the RMS displacement (0 up to rounding but at the incision, where a point on the cut surface
  // lies in the tets of both sides and the lookup takes either).
  double lookup_check = kNaN;
  double relative_error = kNaN;  // against the same-mesh reference
  double error_vs_finest = kNaN;
  bool pareto = false, pareto_finest = false;
  std::string message;
};

// The current positions at `points` (rest coordinates) through the mesh's piecewise-linear field:
// barycentric interpolation in the live tet whose rest shape contains the point or, for a point
// just outside every tet (two meshes of a curved surface facet it differently), in the tet it is
// least outside of (the largest smallest barycentric coordinate): a linear extrapolation over a
// distance of the order of the facets' sag. Brute force over the tets: a few thousand points.
std::vector<fem::Vec3> sample_field(const fem::TetMesh& mesh, std::span<const fem::Vec3> positions,
                                    std::span<const fem::Vec3> points) {
  struct Frame {
    fem::TetNodes nodes;
    fem::Vec3 origin;
    Eigen::Matrix3d inverse;  // of [b - a, c - a, d - a] at rest
  };
  std::vector<Frame> frames;
  mesh.for_each_tet([&](fem::TetId, const fem::TetNodes& nodes) {
    const fem::Vec3 a = mesh.rest_position(nodes[0]);
    Eigen::Matrix3d edges;
    for (int k = 0; k < 3; ++k) edges.col(k) = mesh.rest_position(nodes[k + 1]) - a;
    frames.push_back({nodes, a, edges.inverse()});
  });
  std::vector<fem::Vec3> values;
  values.reserve(points.size());
  for (const fem::Vec3& point : points) {
    const Frame* best = nullptr;
    Eigen::Vector4d best_weights = Eigen::Vector4d::Zero();
    double best_min = -std::numeric_limits<double>::infinity();
    for (const Frame& frame : frames) {
      const fem::Vec3 local = frame.inverse * (point - frame.origin);
      const Eigen::Vector4d weights(1.0 - local.sum(), local.x(), local.y(), local.z());
      if (weights.minCoeff() > best_min) {
        best_min = weights.minCoeff();
        best = &frame;
        best_weights = weights;
        if (best_min >= 0.0) break;  // inside
      }
    }
    fem::Vec3 value = fem::Vec3::Constant(kNaN);
    if (best) {
      value.setZero();
      for (int k = 0; k < 4; ++k) value += best_weights[k] * positions[best->nodes[k]];
    }
    values.push_back(value);
  }
  return values;
}

double rms_displacement(const RunResult& run, std::span<const fem::Vec3> sample_points) {
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < sample_points.size() && i < run.sampled.size(); ++i)
    if (run.sampled_valid[i]) {
      sum += (run.sampled[i] - sample_points[i]).squaredNorm();
      ++count;
    }
  return count > 0 ? std::sqrt(sum / static_cast<double>(count)) : kNaN;
}

// Runs the scene with the knob's overrides for `duration` seconds (0: the scene's); samples the
// final positions at `sample_points` unless `sample` is false (a run only for the cutter's stats).
RunResult run_scene(const Options& options, const Knob& knob, std::span<const fem::Vec3> sample_points,
                    double duration, bool sample = true, bool check_lookup = false) {
  RunResult result;
  result.knob = knob;
  std::vector<std::string> overrides = knob.overrides;
  if (!knob.mesh.empty()) overrides.push_back("mesh.file=" + std::filesystem::absolute(knob.mesh).string());
  // Frames and pictures are the CLI's business; the probes cost time the knobs do not.
  overrides.push_back("probes.energy=false");
  overrides.push_back("probes.quality=false");
  overrides.push_back("probes.inverted=false");
  try {
    scenes::Scene scene = scenes::load_scene(options.scene, overrides);
    if (duration > 0.0) scene.time.duration = duration;
    result.cutter.duration = scene.time.duration;
    const auto simulation = scenes::build_simulation(scene);
    const std::size_t original_nodes = simulation->mesh().num_nodes();
    result.initial_tets = simulation->mesh().num_tets();
    std::size_t most_tets = result.initial_tets;
    double step_ms = 0.0, cut_ms = 0.0;
    std::vector<double> cutting_ms;
    const long long steps = scene.num_steps();
    const std::clock_t cpu_start = std::clock();
    for (long long i = 0; i < steps; ++i) {
      const coupling::StepMetrics metrics = simulation->step();
      step_ms += metrics.step_ms;
      cut_ms += metrics.cut_ms + metrics.update_ms;
      if (metrics.tets_added + metrics.tets_removed > 0.0) {
        ++result.cutter.cutting_steps;
        cutting_ms.push_back(metrics.cut_ms + metrics.update_ms);
      }
      result.cutter.lag_surface.add(metrics.incision_lag_surface);
      result.cutter.lag_core.add(metrics.incision_lag_core);
      most_tets = std::max(most_tets, simulation->mesh().num_tets());
      ++result.steps;
    }
    result.ms_per_step = step_ms / static_cast<double>(steps);
    result.cpu_ms_per_step =
        1000.0 * static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC / static_cast<double>(steps);
    result.cut_ms_per_step = cut_ms / static_cast<double>(steps);
    if (!cutting_ms.empty()) {
      const auto middle = cutting_ms.begin() + static_cast<std::ptrdiff_t>(cutting_ms.size() / 2);
      std::nth_element(cutting_ms.begin(), middle, cutting_ms.end());
      result.cutter.cut_ms_per_cutting_step = *middle;
    }
    const auto initial = static_cast<double>(result.initial_tets);
    result.tets_growth = static_cast<double>(simulation->mesh().num_tets()) / initial;
    result.cutter.tets_growth = result.tets_growth;
    result.cutter.max_tets_growth = static_cast<double>(most_tets) / initial;
    if (!sample) return result;

    const std::vector<fem::Vec3> positions = simulation->positions();
    const fem::TetMesh& mesh = simulation->mesh();
    if (knob.mesh.empty()) {  // the scene's mesh: the sample points are its original nodes
      if (original_nodes != sample_points.size())
        throw std::logic_error("the scene's mesh has " + std::to_string(original_nodes) + " nodes, expected " +
                               std::to_string(sample_points.size()));
      result.sampled.assign(positions.begin(), positions.begin() + static_cast<std::ptrdiff_t>(original_nodes));
      result.sampled_valid.resize(original_nodes);
      for (std::size_t node = 0; node < original_nodes; ++node)
        result.sampled_valid[node] = !mesh.tets_of_node(static_cast<fem::NodeId>(node)).empty();
      if (check_lookup) {
        const std::vector<fem::Vec3> looked_up = sample_field(mesh, positions, sample_points);
        double difference = 0.0, displacement = 0.0;
        for (std::size_t node = 0; node < original_nodes; ++node) {
          if (!result.sampled_valid[node]) continue;
          difference += (looked_up[node] - result.sampled[node]).squaredNorm();
          displacement += (result.sampled[node] - sample_points[node]).squaredNorm();
        }
        result.lookup_check = displacement > 0.0 ? std::sqrt(difference / displacement) : kNaN;
      }
    } else {
      result.sampled = sample_field(mesh, positions, sample_points);
      result.sampled_valid.assign(sample_points.size(), true);
    }
    result.rms_displacement = rms_displacement(result, sample_points);
  } catch (const std::exception& error) {
    result.status = result.cutter.status = "failed";
    result.message = error.what();
  }
  return result;
}

// RMS |x - x_ref| / RMS |x_ref - X| over the sample points both runs have.
double relative_error(const RunResult& run, const RunResult& reference, std::span<const fem::Vec3> sample_points) {
  if (run.sampled.empty() || reference.sampled.empty()) return kNaN;
  double difference = 0.0, displacement = 0.0;
  for (std::size_t i = 0; i < sample_points.size(); ++i) {
    if (!run.sampled_valid[i] || !reference.sampled_valid[i]) continue;
    difference += (run.sampled[i] - reference.sampled[i]).squaredNorm();
    displacement += (reference.sampled[i] - sample_points[i]).squaredNorm();
  }
  return displacement > 0.0 ? std::sqrt(difference / displacement) : kNaN;
}

std::vector<Knob> knobs(const scenes::Scene& scene, const Options& options, std::size_t scene_mesh_tets,
                        const std::vector<std::pair<std::filesystem::path, std::size_t>>& meshes) {
  std::vector<Knob> list;
  const double dt = scene.time.dt;
  list.push_back({"baseline", "backward-euler, cholmod", {}, {}});
  for (const std::string& integrator : options.integrators) {
    // The explicit integrators refuse stiffness-proportional damping (it would need a solve), so
    // they run without it: that knob then changes the damping too, and the row says so.
    const bool explicit_integrator = integrator == "symplectic-euler" || integrator == "central-difference";
    Knob knob{"integrator", integrator, {"integrator.type=" + integrator}, {}};
    if (explicit_integrator && scene.damping && (*scene.damping)[1] != 0.0) {
      knob.value += " (no stiffness damping)";
      knob.overrides.push_back("damping.stiffness=0");
    }
    list.push_back(knob);
  }
  for (const char* solver : {"eigen-ldlt", "pcg-factor"})
    list.push_back({"solver", solver, {std::string("solver.type=") + solver, "solver.tolerance=1e-6"}, {}});
  for (const char* solver : {"pcg-jacobi", "pcg-ic"})
    for (const char* tolerance : {"1e-2", "1e-4", "1e-6", "1e-8"})
      list.push_back({"solver", std::string(solver) + " tol " + tolerance,
                      {std::string("solver.type=") + solver, std::string("solver.tolerance=") + tolerance}, {}});
  for (double factor : {0.5, 2.0, 4.0}) {
    const std::string value = csv_number(dt * factor);
    list.push_back({"dt", "dt " + value, {"time.dt=" + value}, {}});
  }
  // Variants that snap (all but the baselines) are swept over the snap threshold; the others once.
  std::vector<std::string> snapping;
  for (const std::string& variant : coupling::cutter_variants()) {
    if (cutting::Cutter::snaps(cutting::parse_cutter_variant(variant))) {
      snapping.push_back(variant);
      continue;
    }
    list.push_back({"variant", variant, {"cutter.variant=" + variant, "cutter.snap_threshold=0"}, {}});
  }
  for (const std::string& variant : snapping)
    for (double threshold : options.snap_thresholds)
      list.push_back({"snap", variant + " snap " + cell(100.0 * threshold) + " %",
                      {"cutter.variant=" + variant, "cutter.snap_threshold=" + csv_number(threshold)}, {}});
  // The resolutions, coarsest first, the scene's own mesh among them (the baseline's settings).
  bool scene_mesh_listed = false;
  for (const auto& [file, tets] : meshes) {
    if (!scene_mesh_listed && tets >= scene_mesh_tets) {
      list.push_back({"mesh", "scene's mesh (" + std::to_string(scene_mesh_tets) + " tets)", {}, {}});
      scene_mesh_listed = true;
    }
    list.push_back({"mesh", file.stem().string() + " (" + std::to_string(tets) + " tets)", {}, file});
  }
  if (!meshes.empty() && !scene_mesh_listed)
    list.push_back({"mesh", "scene's mesh (" + std::to_string(scene_mesh_tets) + " tets)", {}, {}});
  return list;
}

Options parse_options(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--scene") options.scene = option_value(argc, argv, i, arg);
    else if (arg == "--out") options.out = option_value(argc, argv, i, arg);
    else if (arg == "--duration") options.duration = parse_number(option_value(argc, argv, i, arg), arg);
    else if (arg == "--cutter-duration") options.cutter_duration = parse_number(option_value(argc, argv, i, arg), arg);
    else if (arg == "--integrators") options.integrators = split_list(option_value(argc, argv, i, arg));
    else if (arg == "--meshes") {
      options.meshes.clear();
      for (const std::string& file : split_list(option_value(argc, argv, i, arg))) options.meshes.emplace_back(file);
    } else if (arg == "--snap-thresholds") {
      options.snap_thresholds = parse_numbers(option_value(argc, argv, i, arg), arg);
    } else if (arg == "--help" || arg == "-h") {
      std::cout << "usage: speed_accuracy [--scene FILE] [--out DIR] [--duration SECONDS] [--integrators a,b,...]\n"
                   "                      [--meshes FILE,...] [--snap-thresholds t,...] [--cutter-duration SECONDS]\n"
                   "  --duration / --cutter-duration: of the timed runs / of the cutter's runs (default: the scene's)\n"
                   "  default integrators: backward-euler-newton, symplectic-euler, central-difference\n"
                   "  --meshes: the scene's mesh at other resolutions (the mesh knob; the one with the\n"
                   "            most tets is the finest reference); default snap thresholds 0,0.05,0.15,0.3\n";
      std::exit(0);
    } else {
      throw std::invalid_argument("unknown option '" + arg + "' (see --help)");
    }
  }
  for (double threshold : options.snap_thresholds)
    if (!(threshold >= 0.0 && threshold < 0.5))
      throw std::invalid_argument("--snap-thresholds: " + cell(threshold) + " is not in [0, 0.5)");
  return options;
}

// Flags the runs no other run beats in CPU time and `error` at once (both at least as good, one
// better); runs without a finite error take no part.
template <typename ErrorOf, typename Flag>
void mark_pareto(std::vector<RunResult>& runs, ErrorOf error_of, Flag flag) {
  const auto usable = [&](const RunResult& run) { return run.status == "ok" && std::isfinite(error_of(run)); };
  for (RunResult& run : runs) {
    if (!usable(run)) continue;
    flag(run) = std::none_of(runs.begin(), runs.end(), [&](const RunResult& other) {
      return usable(other) && &other != &run && other.cpu_ms_per_step <= run.cpu_ms_per_step &&
             error_of(other) <= error_of(run) &&
             (other.cpu_ms_per_step < run.cpu_ms_per_step || error_of(other) < error_of(run));
    });
  }
}

void write_front(const std::filesystem::path& file, const std::vector<RunResult>& runs, bool finest) {
  std::vector<const RunResult*> front;
  for (const RunResult& run : runs)
    if (finest ? run.pareto_finest : run.pareto) front.push_back(&run);
  std::sort(front.begin(), front.end(), [](auto* a, auto* b) { return a->cpu_ms_per_step < b->cpu_ms_per_step; });
  std::ofstream out(file);
  for (const RunResult* run : front)
    out << csv_number(run->cpu_ms_per_step) << ' ' << csv_number(finest ? run->error_vs_finest : run->relative_error)
        << '\n';
}

// The knobs whose runs the cutter table shows.
bool is_cutter_knob(const Knob& knob) {
  return knob.knob == "variant" || knob.knob == "snap" || knob.knob == "mesh";  // (baseline = hybrid snap 15 %)
}

std::string gnuplot_number(double value) { return std::isfinite(value) ? csv_number(value) : "NaN"; }

int run_experiment(const Options& options) {
  std::filesystem::create_directories(options.out);
  const scenes::Scene scene = scenes::load_scene(options.scene);
  const fem::TetMesh rest = scenes::build_scene_mesh(scene);
  const std::vector<fem::Vec3> sample_points(rest.rest_positions().begin(), rest.rest_positions().end());
  const std::string reference_dt = csv_number(scene.time.dt / 4.0);
  const std::vector<std::string> reference_settings{"time.dt=" + reference_dt, "integrator.type=backward-euler",
                                                    "solver.type=cholmod"};

  // The other resolutions, coarsest first; the finest (if finer than the scene's) is the reference.
  std::vector<std::pair<std::filesystem::path, std::size_t>> meshes;
  for (const std::filesystem::path& file : options.meshes) {
    const std::vector<std::string> mesh_file{"mesh.file=" + std::filesystem::absolute(file).string()};
    const scenes::Scene other = scenes::load_scene(options.scene, mesh_file);
    meshes.emplace_back(file, scenes::build_scene_mesh(other).num_tets());
  }
  std::sort(meshes.begin(), meshes.end(), [](const auto& a, const auto& b) { return a.second < b.second; });

  std::cerr << "speed_accuracy: reference (dt " << reference_dt << ", backward-euler, cholmod)\n";
  const RunResult reference = run_scene(
      options, {"reference", "dt " + reference_dt + ", backward-euler, cholmod", reference_settings, {}}, sample_points,
      options.duration, true, true);
  std::cerr << "speed_accuracy: the barycentric lookup on the reference's own mesh differs from its nodes by "
            << reference.lookup_check << " (relative RMS)\n";
  if (reference.status != "ok") throw std::runtime_error("the reference run failed: " + reference.message);
  std::optional<RunResult> finest;
  if (!meshes.empty() && meshes.back().second > rest.num_tets()) {
    const auto& [file, tets] = meshes.back();
    std::cerr << "speed_accuracy: finest-mesh reference (" << file << ", " << tets << " tets)\n";
    finest = run_scene(options,
                       {"reference", file.stem().string() + " (" + std::to_string(tets) + " tets), dt " + reference_dt +
                                         ", backward-euler, cholmod",
                        reference_settings, file},
                       sample_points, options.duration);
    if (finest->status != "ok") throw std::runtime_error("the finest-mesh reference run failed: " + finest->message);
  } else if (!meshes.empty()) {
    finest = reference;  // no mesh finer than the scene's: the scene's is the finest
  }

  std::vector<RunResult> runs;
  for (const Knob& knob : knobs(scene, options, rest.num_tets(), meshes)) {
    // Every knob starts from the reference's integrator and solver at the scene's dt.
    std::vector<std::string> base;
    if (knob.knob != "integrator") base.push_back("integrator.type=backward-euler");
    if (knob.knob != "solver") base.push_back("solver.type=cholmod");
    Knob full = knob;
    full.overrides.insert(full.overrides.begin(), base.begin(), base.end());
    runs.push_back(run_scene(options, full, sample_points, options.duration));
    RunResult& run = runs.back();
    run.knob = knob;
    // The cutter's rows again over the cutter's duration, for its stats only.
    const double run_duration = options.duration > 0.0 ? options.duration : scene.time.duration;
    const double cutter_duration = options.cutter_duration > 0.0 ? options.cutter_duration : scene.time.duration;
    if (is_cutter_knob(knob) && cutter_duration != run_duration)
      run.cutter = run_scene(options, full, sample_points, cutter_duration, false).cutter;
    // The mesh rows have no same-mesh error (the scene's own mesh among them is the baseline run).
    if (knob.knob != "mesh") run.relative_error = relative_error(run, reference, sample_points);
    if (finest) run.error_vs_finest = relative_error(run, *finest, sample_points);
    // A run that ends with non-finite or overflowing positions (an explicit integrator above its
    // critical step) has diverged even if no step threw.
    const double error = knob.knob != "mesh" ? run.relative_error : run.error_vs_finest;
    if (run.status == "ok" && !std::isfinite(error)) run.status = "diverged";
    std::cerr << "speed_accuracy: " << knob.knob << " " << knob.value << ": " << run.status << ", "
              << run.cpu_ms_per_step << " CPU ms/step, error " << run.relative_error << ", vs finest "
              << run.error_vs_finest << ' ' << run.message << '\n';
  }
  mark_pareto(runs, [](const RunResult& r) { return r.relative_error; },
              [](RunResult& r) -> bool& { return r.pareto; });
  if (finest)
    mark_pareto(runs, [](const RunResult& r) { return r.error_vs_finest; },
                [](RunResult& r) -> bool& { return r.pareto_finest; });
  const double reference_vs_finest = finest ? relative_error(reference, *finest, sample_points) : kNaN;

  const double mm = 1000.0;
  std::ofstream csv(options.out / "speed_accuracy.csv");
  csv << "knob,value,status,steps,initial_tets,ms_per_step,cpu_ms_per_step,cut_ms_per_step,tets_growth,"
         "rms_displacement_mm,relative_error,pareto,error_vs_finest,pareto_finest,cutter_duration_s,cutting_steps,"
         "cut_ms_per_cutting_step,lag_surface_mean_mm,lag_surface_max_mm,lag_core_mean_mm,lag_core_max_mm,"
         "cutter_tets_growth,cutter_max_tets_growth,message\n";
  const auto csv_row = [&](const RunResult& run, double error, double error_finest) {
    std::string message = run.message;
    std::replace(message.begin(), message.end(), '"', '\'');
    csv << run.knob.knob << ",\"" << run.knob.value << "\"," << run.status << ',' << run.steps << ','
        << run.initial_tets << ',' << csv_number(run.ms_per_step) << ',' << csv_number(run.cpu_ms_per_step) << ','
        << csv_number(run.cut_ms_per_step) << ',' << csv_number(run.tets_growth) << ','
        << csv_number(mm * run.rms_displacement) << ',' << csv_number(error) << ',' << (run.pareto ? 1 : 0) << ','
        << csv_number(error_finest) << ',' << (run.pareto_finest ? 1 : 0) << ',';
    const CutterStats& c = run.cutter;
    csv << csv_number(c.duration) << ',' << c.cutting_steps << ',' << csv_number(c.cut_ms_per_cutting_step) << ','
        << csv_number(mm * c.lag_surface.mean()) << ',' << csv_number(mm * c.lag_surface.max) << ','
        << csv_number(mm * c.lag_core.mean()) << ',' << csv_number(mm * c.lag_core.max) << ','
        << csv_number(c.tets_growth) << ',' << csv_number(c.max_tets_growth) << ",\"" << message << "\"\n";
  };
  csv_row(reference, 0.0, reference_vs_finest);
  const bool separate_finest = finest && !finest->knob.mesh.empty();
  if (separate_finest) csv_row(*finest, kNaN, 0.0);
  for (const RunResult& run : runs) csv_row(run, run.relative_error, run.error_vs_finest);

  // For gnuplot: one block per knob (separated by two blank lines, `index` picks one), the label
  // quoted; failed and diverged runs left out. Columns: CPU ms, same-mesh error, label, its Pareto
  // flag, error vs the finest, its Pareto flag.
  std::ofstream dat(options.out / "speed_accuracy.dat");
  std::vector<std::string> knob_names;
  for (const RunResult& run : runs)
    if (std::find(knob_names.begin(), knob_names.end(), run.knob.knob) == knob_names.end())
      knob_names.push_back(run.knob.knob);
  for (const std::string& name : knob_names) {
    dat << "# " << name << "\n";
    for (const RunResult& run : runs)
      if (run.knob.knob == name && run.status == "ok")
        dat << gnuplot_number(run.cpu_ms_per_step) << ' ' << gnuplot_number(run.relative_error) << " \""
            << run.knob.value << "\" " << (run.pareto ? 1 : 0) << ' ' << gnuplot_number(run.error_vs_finest) << ' '
            << (run.pareto_finest ? 1 : 0) << '\n';
    dat << "\n\n";
  }
  write_front(options.out / "pareto_front.dat", runs, false);
  write_front(options.out / "pareto_front_finest.dat", runs, true);

  // The cutter's rows: its cost per cutting step against lag and growth (cutter.dat: one line per
  // run: cost ms, mean lag at the surface and in the core (mm), most tets / before, "knob: setting").
  const auto cutter_row = [](const RunResult& run) { return is_cutter_knob(run.knob) && run.cutter.status == "ok"; };
  std::ofstream cutter_dat(options.out / "cutter.dat");
  cutter_dat << "# cut_ms_per_cutting_step lag_surface_mean_mm lag_core_mean_mm max_tets_growth label\n";
  for (const RunResult& run : runs) {
    if (!cutter_row(run)) continue;
    const CutterStats& c = run.cutter;
    cutter_dat << gnuplot_number(c.cut_ms_per_cutting_step) << ' ' << gnuplot_number(mm * c.lag_surface.mean()) << ' '
               << gnuplot_number(mm * c.lag_core.mean()) << ' ' << gnuplot_number(c.max_tets_growth) << " \""
               << run.knob.knob << ": " << run.knob.value << "\"\n";
  }

  std::ofstream table(options.out / "tables.md");
  table << "### Time per step against error, one knob at a time\n\n"
        << "RMS displacement: of the sample points at the end (how far the organ has sagged and swung). Check of "
           "the barycentric lookup on the same-mesh reference's own cut mesh: it gives back the nodes' positions "
           "to a relative RMS of "
        << cell(reference.lookup_check)
        << " (not 0 only where a point on the incision lies in the tets of both sides).\n\n"
        << "| knob | setting | status | CPU ms / step | wall ms / step | cut + update wall ms / step | "
           "tets after / before | RMS displacement mm | error vs same-mesh reference | Pareto | error vs finest-mesh reference | "
           "Pareto (finest) |\n"
        << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  const auto table_row = [&](const RunResult& run, double error, double error_finest) {
    std::string status = run.status;
    if (run.status == "failed")
      status = "failed at step " + std::to_string(run.steps + 1) + ": " + run.message.substr(0, 120);
    table << "| " << run.knob.knob << " | " << run.knob.value << " | " << status << " | " << cell(run.cpu_ms_per_step)
          << " | " << cell(run.ms_per_step) << " | " << cell(run.cut_ms_per_step) << " | " << cell(run.tets_growth)
          << " | " << cell(mm * run.rms_displacement) << " | " << cell(error) << " | " << (run.pareto ? "**yes**" : "")
          << " | " << cell(error_finest) << " | " << (run.pareto_finest ? "**yes**" : "") << " |\n";
  };
  table_row(reference, 0.0, reference_vs_finest);
  if (separate_finest) table_row(*finest, kNaN, 0.0);
  for (const RunResult& run : runs) table_row(run, run.relative_error, run.error_vs_finest);

  const double cutter_duration = options.cutter_duration > 0.0 ? options.cutter_duration : scene.time.duration;
  table << "\n### The cutter: cost per cutting step against lag and element growth\n\n"
        << "Runs of " << cell(cutter_duration) << " s (the scene's duration: the whole cut) at the base settings. "
        << "Cutting steps: steps whose cut edited the mesh. Lag: how far the open incision is behind the "
           "farthest edge the blade crossed, mean (max) over the steps the blade moved in the tissue. Cost: the "
           "median over the cutting steps of the cut + FEM update wall time.\n\n"
        << "| knob | setting | tets before | cutting steps | cut + update wall ms / cutting step (median) | "
           "lag surface mean (max) mm | lag core mean (max) mm | tets after / before | most tets / before |\n"
        << "|---|---|---|---|---|---|---|---|---|\n";
  for (const RunResult& run : runs) {
    if (!cutter_row(run)) continue;
    const CutterStats& c = run.cutter;
    table << "| " << run.knob.knob << " | " << run.knob.value << " | " << run.initial_tets << " | " << c.cutting_steps
          << " | " << cell(c.cut_ms_per_cutting_step) << " | " << cell(mm * c.lag_surface.mean()) << " ("
          << cell(mm * c.lag_surface.max) << ") | " << cell(mm * c.lag_core.mean()) << " (" << cell(mm * c.lag_core.max)
          << ") | " << cell(c.tets_growth, 4) << " | " << cell(c.max_tets_growth, 4) << " |\n";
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
