#include "softcut/coupling/simulation.h"
#include "softcut/coupling/incision_lag.h"

#include "softcut/cutting/node_positions.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <limits>
#include <stdexcept>
#include <unordered_set>
#include <utility>

namespace softcut::coupling {
namespace {

constexpr double kNotMeasured = std::numeric_limits<double>::quiet_NaN();

// `into` = max(into, value), where a NaN `into` means nothing measured yet.
void fold_max(double& into, double value) { into = std::isnan(into) ? value : std::max(into, value); }

// 3 significant digits in scientific notation, for differences and limits in messages.
std::string scientific(double value) {
  std::ostringstream text;
  text << std::scientific << std::setprecision(2) << value;
  return text.str();
}

double milliseconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

fem::StabilityProbeOptions probe_options(const SimulationSetup& setup) {
  fem::StabilityProbeOptions options;
  options.energies = setup.probe_energy;
  options.condition_estimate = setup.probe_condition;
  options.spectral_estimate = setup.probe_lambda_max;
  return options;
}

}  // namespace

const std::vector<std::string>& cutter_variants() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> list;
    for (cutting::CutterVariant variant : cutting::all_cutter_variants()) list.emplace_back(cutting::to_string(variant));
    return list;
  }();
  return names;
}

std::string snapping_variant_names() {
  std::string names;
  for (cutting::CutterVariant variant : cutting::all_cutter_variants())
    if (cutting::Cutter::snaps(variant)) names += (names.empty() ? "" : ", ") + std::string(cutting::to_string(variant));
  return names;
}

const std::vector<std::string>& StepMetrics::columns() {
  static const std::vector<std::string> names = {
      "step", "time", "nodes", "tets", "AvgD", "QAR", "min_dihedral_deg", "inverted",
      "kinetic_energy", "elastic_energy", "potential_energy", "energy_drift", "newton_iterations",
      "solver_iterations", "residual", "condition_estimate", "lambda_max", "critical_dt",
      "step_ms", "cut_ms", "update_ms", "solve_ms", "tets_added", "tets_removed",
      "temporary_deletions", "temporary_updates", "tets_recomputed", "rows_patched", "reanalysis",
      "rebuild_ms", "rebuild_solve_ms", "verify_max_rel_diff", "verify_solution_rel_diff",
      "incision_lag_surface", "incision_lag_core"};
  return names;
}

std::vector<double> StepMetrics::values() const {
  return {static_cast<double>(step), time, static_cast<double>(nodes), static_cast<double>(tets), avg_d,
          qar, min_dihedral_deg, inverted, kinetic_energy, elastic_energy, potential_energy, energy_drift,
          newton_iterations, solver_iterations, residual, condition_estimate, lambda_max, critical_dt,
          step_ms, cut_ms, update_ms, solve_ms, tets_added, tets_removed, temporary_deletions,
          temporary_updates, tets_recomputed, rows_patched, reanalysis, rebuild_ms, rebuild_solve_ms,
          verify_max_rel_diff, verify_solution_rel_diff, incision_lag_surface, incision_lag_core};
}

Simulation::Simulation(fem::TetMesh mesh, const SimulationSetup& setup)
    : mesh_(std::make_unique<fem::TetMesh>(std::move(mesh))),
      setup_(setup),
      monitor_(probe_options(setup)) {
  if (!(setup.dt > 0.0) || !std::isfinite(setup.dt))
    throw std::invalid_argument("Simulation: dt must be a positive finite number");
  if (setup.probe_every < 1) throw std::invalid_argument("Simulation: probe_every must be >= 1");
  build_fem();
  state_ = fem::make_rest_state(*mesh_);
  system_->constraints().apply_positions(*mesh_, 0.0, state_.positions);
  if (setup.cutter) {
    const auto known = std::find(cutter_variants().begin(), cutter_variants().end(), setup.cutter->variant);
    if (known == cutter_variants().end()) {
      std::string names;
      for (const std::string& name : cutter_variants()) names += (names.empty() ? "" : ", ") + name;
      throw std::invalid_argument("cutter variant '" + setup.cutter->variant + "' is not available; available: " + names);
    }
    const cutting::CutterVariant variant = cutting::parse_cutter_variant(setup.cutter->variant);
    if (setup.cutter->snap_threshold != 0.0 && !cutting::Cutter::snaps(variant))
      throw std::invalid_argument("cutter snapping is not available yet for the '" + setup.cutter->variant +
                                  "' variant (snap threshold must be 0; snapping variants: " +
                                  snapping_variant_names() + ")");
    cutter_ = std::make_unique<cutting::Cutter>(
        variant, *mesh_,
        setup.cutter->cut_current_shape ? cutting::node_positions(state_.positions) : std::vector<fem::Vec3>{},
        setup.cutter->snap_threshold, setup.cutter->face_rule);
    trajectory_.emplace(setup.cutter->blade_edge, setup.cutter->keyframes);
    surface_depth_ = cutting::surface_depth(*mesh_, kCoreDepth);
  }
}

void Simulation::cut(StepMetrics& metrics) {
  if (!cutter_ || blade_withdrawn_) return;
  const double t0 = state_.time, t1 = state_.time + setup_.dt;
  cutting::CutterCounters counters;
  const auto cut_start = std::chrono::steady_clock::now();
  double update_ms = 0.0, verify_ms = 0.0;
  const auto apply = [&](auto&& cutter_call) {
    const UpdateReport update = apply_topology_change([&](fem::TetMesh& mesh) {
      const cutting::CutStepReport report = cutter_call();
      counters += report.counters;
      return cutting::to_fem_change(report.change, mesh);
    });
    update_ms += update.update_ms;
    if (!std::isnan(update.rebuild_ms))
      metrics.rebuild_ms = (std::isnan(metrics.rebuild_ms) ? 0.0 : metrics.rebuild_ms) + update.rebuild_ms;
    // Verify mode: the rebuild and the comparison are neither the cut's time nor the update's.
    if (!std::isnan(update.verify_ms)) verify_ms += update.verify_ms;
    if (!std::isnan(update.verify_max_rel_diff)) fold_max(metrics.verify_max_rel_diff, update.verify_max_rel_diff);
    metrics.tets_recomputed += static_cast<double>(update.tets_recomputed);
    metrics.rows_patched += update.rows_patched;
    if (update.pattern_changed) metrics.reanalysis = 1.0;
  };
  // A blade exactly through a vertex, edge or face is refused by the cutter (mesh untouched) and
  // stops the run; snapping (cutter.snap_threshold, built for mes) is the cure, not a nudge here.
  if (const auto interval = trajectory_->active_interval(t0, t1))
    apply([&] {
      return cutter_->step(trajectory_->pose(interval->first), trajectory_->pose(interval->second),
                           setup_.cutter->cut_current_shape ? cutting::node_positions(state_.positions)
                                                            : std::vector<fem::Vec3>{});
    });
  if (t1 >= trajectory_->end_time()) {
    apply([&] { return cutter_->withdraw(); });
    blade_withdrawn_ = true;
  }
  metrics.cut_ms = milliseconds_since(cut_start) - update_ms - verify_ms;
  metrics.update_ms = update_ms;
  metrics.tets_added = counters.tets_added;
  metrics.tets_removed = counters.tets_removed;
  metrics.temporary_deletions = counters.temporary_deletions;
  metrics.temporary_updates = counters.temporary_updates;
}

std::unique_ptr<fem::FemSystem> Simulation::make_system() const {
  auto system = std::make_unique<fem::FemSystem>(*mesh_, setup_.system);
  for (const ConstraintSet& set : setup_.constraints) {
    if (!set.velocity) {
      system->constraints().fix(*mesh_, set.nodes);
    } else {
      const fem::Vec3 velocity = *set.velocity;
      system->constraints().prescribe(
          *mesh_, set.nodes, [velocity](const fem::Vec3& rest, double time) { return fem::Vec3(rest + time * velocity); });
    }
  }
  return system;
}

void Simulation::build_fem() {
  system_ = make_system();
  // A new integrator: its linear solver's symbolic analysis belongs to the old pattern.
  integrator_ = fem::make_integrator(setup_.integrator, setup_.integrator_options);
}

void Simulation::verify_update(UpdateReport& report) {
  const auto start = std::chrono::steady_clock::now();
  rebuilt_system_ = make_system();
  rebuilt_integrator_ = fem::make_integrator(setup_.integrator, setup_.integrator_options);
  report.rebuild_ms = milliseconds_since(start);
  const std::vector<QuantityDifference> differences = compare_systems(*system_, *rebuilt_system_, state_, setup_.dt);
  const QuantityDifference worst = largest_difference(differences);
  report.verify_max_rel_diff = worst.relative_difference;
  report.verify_worst_quantity = worst.quantity;
  report.verify_ms = milliseconds_since(start);
  if (!(worst.relative_difference <= kVerifyMatrixTolerance)) {
    rebuilt_system_.reset();
    rebuilt_integrator_.reset();
    throw FemUpdateMismatch("verification of the local FEM update after the mesh edit before step " +
                            std::to_string(steps_taken_ + 1) + ": the " + worst.quantity +
                            " differs from a rebuild from scratch by " + scientific(worst.relative_difference) +
                            " relative (limit " + scientific(kVerifyMatrixTolerance) + ")");
  }
}

void Simulation::verify_step(const fem::FemState& start, StepMetrics& metrics) {
  fem::FemState rebuilt_state = start;
  const auto solve_start = std::chrono::steady_clock::now();
  rebuilt_integrator_->step(*rebuilt_system_, rebuilt_state, setup_.dt);
  metrics.rebuild_solve_ms = milliseconds_since(solve_start);
  // The linearised backward Euler makes one solve, with the matrix at the start state: both paths'
  // system matrices (M + h D + h^2 K, Dirichlet rows imposed) must agree like the other matrices.
  // (Newton and ODE integrators end at iterates that differ by their tolerance.)
  if (setup_.integrator == "backward-euler" && integrator_->last_system_matrix() &&
      rebuilt_integrator_->last_system_matrix()) {
    const double matrix_difference =
        matrix_relative_difference(*integrator_->last_system_matrix(), *rebuilt_integrator_->last_system_matrix());
    fold_max(metrics.verify_max_rel_diff, matrix_difference);
    if (!(matrix_difference <= kVerifyMatrixTolerance)) {
      rebuilt_system_.reset();
      rebuilt_integrator_.reset();
      throw FemUpdateMismatch("verification of step " + std::to_string(steps_taken_) +
                              " after a mesh edit: the system matrix M + h D + h^2 K of the local FEM update " +
                              "differs from a rebuild from scratch by " + scientific(matrix_difference) +
                              " relative (limit " + scientific(kVerifyMatrixTolerance) + ")");
    }
  }
  const std::vector<QuantityDifference> differences = compare_solutions(start, state_, rebuilt_state);
  const QuantityDifference worst = largest_difference(differences);
  metrics.verify_solution_rel_diff = worst.relative_difference;
  rebuilt_system_.reset();
  rebuilt_integrator_.reset();
  const double limit = solution_tolerance(setup_.integrator_options.linear_solver, setup_.integrator_options,
                                          setup_.integrator);
  if (!(worst.relative_difference <= limit))
    throw FemUpdateMismatch("verification of step " + std::to_string(steps_taken_) + " after a mesh edit: the " +
                            worst.quantity + " of the local FEM update differ from those of a rebuild from " +
                            "scratch by " + scientific(worst.relative_difference) +
                            " relative to the step's change (limit " + scientific(limit) + ")");
}

std::vector<double> Simulation::tet_cut_states() const {
  std::vector<std::uint8_t> state(mesh_->tet_slot_count(), 0);
  for (std::size_t t = 0; t < std::min(state.size(), made_by_cut_.size()); ++t) state[t] = made_by_cut_[t];
  if (cutter_)
    for (fem::TetId t : cutter_->temporary_tets()) state[static_cast<std::size_t>(t)] = 2;
  std::vector<double> values;
  values.reserve(mesh_->num_tets());
  mesh_->for_each_tet([&](fem::TetId t, const fem::TetNodes&) { values.push_back(state[static_cast<std::size_t>(t)]); });
  return values;
}

Simulation::UpdateReport Simulation::apply_topology_change(
    const std::function<fem::TopologyChange(fem::TetMesh&)>& edit) {
  const fem::TopologyChange change = edit(*mesh_);
  if (change.empty()) return UpdateReport{};
  const auto start = std::chrono::steady_clock::now();
  const bool local_update = setup_.fem_update != FemUpdate::rebuild;
  if (const auto problems = fem::check_topology_change(*mesh_, change); !problems.empty()) {
    std::string message = "the cutter's TopologyChange breaks its contract (" + std::to_string(problems.size()) +
                          " problems); first: " + problems.front();
    throw std::logic_error(message);
  }
  fem::TopologyUpdateReport local;
  if (local_update) local = system_->apply_topology_change(change);
  made_by_cut_.resize(mesh_->tet_slot_count(), 0);
  for (fem::TetId t : change.removed_tets) made_by_cut_[static_cast<std::size_t>(t)] = 0;
  for (fem::TetId t : change.added_tets) made_by_cut_[static_cast<std::size_t>(t)] = 1;
  fem::carry_node_vector(change, state_.positions);
  fem::carry_node_vector(change, state_.velocities);
  // A new node joins a Dirichlet set when all its parents are in it (a point on an edge or face
  // of the fixed region is fixed; prescribed motion then follows from its rest position).
  for (ConstraintSet& set : setup_.constraints) {
    const std::unordered_set<fem::NodeId> members(set.nodes.begin(), set.nodes.end());
    for (const fem::NodePlacement& p : change.new_nodes) {
      bool all_parents = p.num_parents > 0;
      for (int i = 0; i < p.num_parents; ++i) all_parents = all_parents && members.contains(p.parents[static_cast<std::size_t>(i)]);
      if (!all_parents) continue;
      set.nodes.push_back(p.node);
      if (local_update) system_->constraints().constrain_like(*mesh_, p.node, p.parents[0]);
    }
  }
  if (local_update)
    integrator_->notify_topology_change(local.pattern_changed);
  else
    build_fem();
  // Constrained nodes sit exactly where their motion puts them, new ones included.
  system_->constraints().apply_positions(*mesh_, state_.time, state_.positions);
  UpdateReport report;
  report.update_ms = milliseconds_since(start);
  if (setup_.fem_update == FemUpdate::rebuild) report.rebuild_ms = report.update_ms;
  report.new_nodes = change.new_nodes.size();
  report.tets_added = change.added_tets.size();
  report.tets_removed = change.removed_tets.size();
  report.tets_recomputed = local.tets_recomputed;
  report.rows_patched = local.rows_patched;
  report.pattern_changed = local.pattern_changed;
  if (setup_.fem_update == FemUpdate::verify) verify_update(report);
  return report;
}

StepMetrics Simulation::initial_metrics() { return measure(fem::StepReport{}, true); }

StepMetrics Simulation::step(bool force_probes) {
  const auto start = std::chrono::steady_clock::now();
  // Cut first. A refused cut leaves the mesh untouched (the cutter's guarantee) and throws; a
  // cut the FEM cannot take (a degenerate new tet) throws with the mesh edited and the state
  // carried over, so the run must stop there.
  StepMetrics cut_metrics;
  cut_metrics.rebuild_ms = cut_metrics.rebuild_solve_ms = kNotMeasured;
  cut_metrics.verify_max_rel_diff = cut_metrics.verify_solution_rel_diff = kNotMeasured;
  cut(cut_metrics);
  // The probes may reject a state the integrator produced (runaway energy): keep the last good
  // state to return to, so that a failed step never leaves a bad state behind.
  const fem::FemState last_good = state_;
  const long long steps_before = steps_taken_;
  StepMetrics metrics;
  double solve_ms = 0.0;
  try {
    const auto solve_start = std::chrono::steady_clock::now();
    const fem::StepReport report = integrator_->step(*system_, state_, setup_.dt);
    solve_ms = milliseconds_since(solve_start);
    ++steps_taken_;
    // Verify mode after a mesh edit: the rebuilt path takes the same step from the same state.
    if (rebuilt_integrator_) verify_step(last_good, cut_metrics);
    const bool probe = force_probes || steps_taken_ % setup_.probe_every == 0;
    metrics = measure(report, probe);
  } catch (...) {
    state_ = last_good;
    steps_taken_ = steps_before;
    throw;
  }
  metrics.solve_ms = solve_ms;
  metrics.cut_ms = cut_metrics.cut_ms;
  metrics.update_ms = cut_metrics.update_ms;
  metrics.tets_added = cut_metrics.tets_added;
  metrics.tets_removed = cut_metrics.tets_removed;
  metrics.temporary_deletions = cut_metrics.temporary_deletions;
  metrics.temporary_updates = cut_metrics.temporary_updates;
  metrics.tets_recomputed = cut_metrics.tets_recomputed;
  metrics.rows_patched = cut_metrics.rows_patched;
  metrics.reanalysis = cut_metrics.reanalysis;
  metrics.rebuild_ms = cut_metrics.rebuild_ms;
  metrics.verify_max_rel_diff = cut_metrics.verify_max_rel_diff;
  metrics.rebuild_solve_ms = cut_metrics.rebuild_solve_ms;
  metrics.verify_solution_rel_diff = cut_metrics.verify_solution_rel_diff;
  metrics.incision_lag_surface = metrics.incision_lag_core = kNotMeasured;
  if (cutter_ && !blade_withdrawn_) {
    const double t1 = state_.time, t0 = t1 - setup_.dt;
    if (const auto interval = trajectory_->active_interval(t0, t1)) {
      const cutting::BladePose from = trajectory_->pose(interval->first);
      const cutting::BladePose to = trajectory_->pose(interval->second);
      Eigen::Vector3d motion = Eigen::Vector3d::Zero();
      for (std::size_t k = 0; k < to.points.size(); ++k) motion += to.points[k] - from.points[k];
      const IncisionLag lag = incision_lag(cutter_->open_incision(), cutter_->crossings(),
                                           surface_depth_, state_.positions, motion);
      metrics.incision_lag_surface = lag.surface;
      metrics.incision_lag_core = lag.core;
    }
  }
  metrics.step_ms = milliseconds_since(start);
  return metrics;
}

StepMetrics Simulation::measure(const fem::StepReport& report, bool probe) {
  StepMetrics m;
  m.step = steps_taken_;
  m.time = state_.time;
  m.nodes = mesh_->num_nodes();
  m.tets = mesh_->num_tets();
  m.newton_iterations = report.newton_iterations;
  m.solver_iterations = report.linear_iterations;
  m.residual = report.linear_residual;
  m.inverted = report.inverted_tets;
  m.avg_d = m.qar = m.min_dihedral_deg = kNotMeasured;
  m.kinetic_energy = m.elastic_energy = m.potential_energy = m.energy_drift = kNotMeasured;
  m.condition_estimate = m.lambda_max = m.critical_dt = kNotMeasured;
  m.rebuild_ms = m.rebuild_solve_ms = m.verify_max_rel_diff = m.verify_solution_rel_diff = kNotMeasured;
  if (probe && setup_.probe_quality) {
    const std::vector<fem::Vec3> x = positions();
    const fem::MeshQualityReport quality = fem::measure_mesh_quality(*mesh_, x);
    m.avg_d = quality.avg_d;
    m.qar = quality.qar;
    m.min_dihedral_deg = quality.min_dihedral_deg;
    if (setup_.probe_inverted) m.inverted = static_cast<double>(quality.inverted);
  }
  // Every step: the cheap NaN/Inf guard. Probe steps: the monitor (an assembly for the energies,
  // and the costly spectral and condition estimates when asked), which also stops runaway energy.
  fem::check_finite(state_, "step " + std::to_string(steps_taken_));
  if (!probe || !(setup_.probe_energy || setup_.probe_condition || setup_.probe_lambda_max)) return m;
  const fem::StabilityRecord record = monitor_.record(*system_, state_, report, integrator_.get());
  if (setup_.probe_energy) {
    m.kinetic_energy = record.energies.kinetic;
    m.elastic_energy = record.energies.elastic;
    m.potential_energy = record.energies.gravitational + record.energies.external_work_potential;
    m.energy_drift = record.energy_drift;
  }
  if (record.reciprocal_condition && *record.reciprocal_condition > 0.0)
    m.condition_estimate = 1.0 / *record.reciprocal_condition;
  if (record.spectral) {
    m.lambda_max = record.spectral->largest_eigenvalue;
    m.critical_dt = record.spectral->critical_time_step;
  }
  return m;
}

std::vector<fem::Vec3> Simulation::positions() const {
  std::vector<fem::Vec3> x(mesh_->num_nodes());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = state_.positions.segment<3>(3 * static_cast<Eigen::Index>(i));
  return x;
}

std::vector<double> Simulation::displacements() const {
  std::vector<double> u(3 * mesh_->num_nodes());
  for (std::size_t i = 0; i < mesh_->num_nodes(); ++i)
    for (int k = 0; k < 3; ++k)
      u[3 * i + static_cast<std::size_t>(k)] =
          state_.positions[3 * static_cast<Eigen::Index>(i) + k] - mesh_->rest_position(static_cast<fem::NodeId>(i))[k];
  return u;
}

std::vector<double> Simulation::velocities() const {
  return std::vector<double>(state_.velocities.data(), state_.velocities.data() + state_.velocities.size());
}

}  // namespace softcut::coupling
