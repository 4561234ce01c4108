#pragma once
// Simulation: the co-simulation step of DESIGN.md ("One time step") for one elastic body:
// move the tool, cut, update the FEM locally, integrate, probe. It owns the mesh, the FEM system
// and state, the integrator and the stability monitor.
//
// A step is: move the blade over [t, t + dt] and cut (the rest or the current shape), bring the FEM up to date with the TopologyChange, integrate, probe. On a mesh edit new
// nodes get positions and velocities from their parents, the Dirichlet sets grow to new nodes
// whose parents all belong to one set, and the FEM updates only the altered region (or, with
// FemUpdate::rebuild, rebuilds everything: the reference path; or, with FemUpdate::verify, does
// both and checks that they agree: rebuild_verification.h).

#include <chrono>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "softcut/cutting/cutter_variant.h"
#include "softcut/fem/fem_state.h"
#include "softcut/fem/fem_system.h"
#include "softcut/fem/integrator.h"
#include "softcut/fem/mesh_quality.h"
#include "softcut/fem/stability_probes.h"
#include "softcut/fem/tet_mesh.h"
#include "softcut/fem/topology_change.h"
#include "softcut/cutting/blade_trajectory.h"
#include "softcut/coupling/rebuild_verification.h"

#include <functional>

namespace softcut::coupling {

// The keyframed blade lives in the cutter library (cutting/blade_trajectory.h).
using cutting::BladeKeyframe;
using cutting::BladeTrajectory;

// A Dirichlet set: nodes held at rest, or moving rigidly with a constant velocity from t = 0.
struct ConstraintSet {
  std::vector<fem::NodeId> nodes;
  std::optional<fem::Vec3> velocity;
};

// The cutter of a simulation: a variant by name (cutter_variants()) and the keyframed blade.
struct CutterSetup {
  std::string variant = "progressive-ss-shortcut";
  double snap_threshold = 0.0;
  std::optional<cutting::FaceRule> face_rule;  // the subdivision patterns; unset: the variant's default
  std::vector<Eigen::Vector3d> blade_edge;
  std::vector<BladeKeyframe> keyframes;
  // Which shape the blade cuts: the rest shape (the blade's path is a path through the material;
  // robust), or the current, deformed shape (what a surgeon does; the cutter refuses a step when
  // the tissue moves under the blade so much that the new sweep no longer meets the crack).
  bool cut_current_shape = false;
};

// The cutter variants Simulation can run today, by name (the scene's cutter.variant).
const std::vector<std::string>& cutter_variants();
// Those of them that snap (a snap threshold > 0 is refused for the others), comma separated.
std::string snapping_variant_names();

// How the FEM follows a mesh edit: updating only the altered region (FemSystem::
// apply_topology_change), or rebuilding the system and integrator from scratch (the reference
// the local update is tested against; slower, and it throws away the solver's reuse), or
// verifying: the local update goes on, and after each edit a system and integrator rebuilt from
// scratch on the same mesh and state are compared with it (matrices and right-hand side at once,
// to kVerifyMatrixTolerance; the next step's solution, stepped on both, to solution_tolerance()).
// A disagreement throws FemUpdateMismatch. Costs a rebuild and a second solve per cutting step.
enum class FemUpdate { local, rebuild, verify };

struct SimulationSetup {
  fem::FemSystemOptions system;
  std::vector<ConstraintSet> constraints;
  std::string integrator = "backward-euler";
  fem::IntegratorOptions integrator_options;
  double dt = 0.01;
  // Probes, evaluated every `probe_every` steps (and at the first and last step).
  bool probe_energy = false;
  bool probe_quality = false;
  bool probe_inverted = false;
  bool probe_condition = false;
  bool probe_lambda_max = false;
  int probe_every = 1;
  std::optional<CutterSetup> cutter;
  FemUpdate fem_update = FemUpdate::local;
};

// What one step did and measured. Values a step did not measure are NaN (written as empty CSV
// fields).
struct StepMetrics {
  long long step = 0;
  double time = 0.0;
  std::size_t nodes = 0;
  std::size_t tets = 0;
  double avg_d = 0.0;
  double qar = 0.0;
  double min_dihedral_deg = 0.0;
  double inverted = 0.0;
  double kinetic_energy = 0.0;
  double elastic_energy = 0.0;
  double potential_energy = 0.0;  // gravity + nodal forces
  double energy_drift = 0.0;
  double newton_iterations = 0.0;
  double solver_iterations = 0.0;
  double residual = 0.0;
  double condition_estimate = 0.0;   // 1 / rcond
  double lambda_max = 0.0;           // of M^-1 K
  double critical_dt = 0.0;          // 2 / sqrt(lambda_max)
  double step_ms = 0.0;
  double cut_ms = 0.0;      // the cutter's mesh edits
  double update_ms = 0.0;   // the FEM following them (local update, or the rebuild)
  double solve_ms = 0.0;
  double tets_added = 0.0;
  double tets_removed = 0.0;
  double temporary_deletions = 0.0;
  double temporary_updates = 0.0;
  double tets_recomputed = 0.0;  // FEM rest data computed after the step's cut
  double rows_patched = 0.0;     // sparse rows rebuilt after the step's cut
  double reanalysis = 0.0;       // 1 if the cut changed the matrix pattern (symbolic analysis redone)
  // FemUpdate::rebuild and verify, on steps with a mesh edit (NaN otherwise):
  double rebuild_ms = 0.0;       // building the system, constraints and integrator from scratch
  // FemUpdate::verify, on steps with a mesh edit (NaN otherwise):
  double rebuild_solve_ms = 0.0;           // the rebuilt path's step (its first factorization)
  double verify_max_rel_diff = 0.0;        // largest relative difference of M, f_ext, f, K(x),
                                           // the rhs and (backward-euler) the step's system matrix
  double verify_solution_rel_diff = 0.0;   // of the step's velocities and positions
  // How far the open incision is behind the blade along its motion, near the surface and deep
  // in the core (incision_lag.h; the paper's Fig. 12), while the blade moves in the tissue.
  double incision_lag_surface = 0.0;
  double incision_lag_core = 0.0;

  // Column names, in the order of values().
  static const std::vector<std::string>& columns();
  std::vector<double> values() const;
};

class Simulation {
 public:
  // Builds the FEM system on `mesh` (taken over) with the setup's constraints. Throws
  // std::invalid_argument for bad options (see FemSystem, make_integrator).
  Simulation(fem::TetMesh mesh, const SimulationSetup& setup);
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  const fem::TetMesh& mesh() const { return *mesh_; }
  const fem::FemSystem& system() const { return *system_; }
  const fem::FemState& state() const { return state_; }
  long long steps_taken() const { return steps_taken_; }

  // Metrics of the current state with no step taken (step 0).
  StepMetrics initial_metrics();
  // Advances by one dt. Throws fem::SimulationDiverged or fem::LinearSolverError when the step
  // fails (the integrator's own guard, or the probes' NaN/Inf and energy checks); the state and
  // step count are then restored to the last good step.
  StepMetrics step(bool force_probes = false);

  // What apply_topology_change did.
  struct UpdateReport {
    std::size_t new_nodes = 0;
    std::size_t tets_added = 0;
    std::size_t tets_removed = 0;
    std::size_t tets_recomputed = 0;  // local update: rest data computed
    int rows_patched = 0;             // local update: matrix rows rebuilt in the pattern
    bool pattern_changed = false;
    double update_ms = 0.0;   // the FEM's update (local, or the rebuild), not the edit itself
    double rebuild_ms = std::numeric_limits<double>::quiet_NaN();   // rebuild and verify modes
    // Verify mode: the largest relative difference of matrices and right-hand side, and where.
    double verify_max_rel_diff = std::numeric_limits<double>::quiet_NaN();
    std::string verify_worst_quantity;
    double verify_ms = std::numeric_limits<double>::quiet_NaN();  // rebuild + comparison
  };
  // Lets `edit` change the mesh (a cutting step) and brings the FEM up to date with the
  // TopologyChange it returns. Throws std::logic_error listing the problems if the change breaks
  // its contract (check_topology_change), and std::invalid_argument if an added tet is degenerate
  // (the simulation must then stop: the mesh is edited but the FEM is not rebuilt). In verify
  // mode, throws FemUpdateMismatch when the local update and the rebuild disagree.
  UpdateReport apply_topology_change(const std::function<fem::TopologyChange(fem::TetMesh&)>& edit);

  // Current positions as one Vec3 per node (for output frames).
  std::vector<fem::Vec3> positions() const;
  // Displacement x - X and velocity, node-major.
  std::vector<double> displacements() const;
  // Per live tet, in for_each_tet order: 0 never cut, 1 made by a cut, 2 a temporary sub-tet
  // of a tet the blade is in (replaced as the blade moves on).
  std::vector<double> tet_cut_states() const;
  std::vector<double> velocities() const;

 private:
  StepMetrics measure(const fem::StepReport& report, bool probe);
  // The cut phase of a step over [t, t + dt]: moves the blade, cuts, updates the FEM.
  void cut(StepMetrics& metrics);
  void build_fem();
  // A FemSystem on *mesh_ with the setup's constraints (as they stand, grown sets included).
  std::unique_ptr<fem::FemSystem> make_system() const;
  // Verify mode: rebuilds next to the local path and compares (apply_topology_change), and steps
  // the rebuilt path beside the local one and compares (step).
  void verify_update(UpdateReport& report);
  void verify_step(const fem::FemState& start, StepMetrics& metrics);

  std::unique_ptr<fem::TetMesh> mesh_;  // stable address: the system keeps a reference
  SimulationSetup setup_;
  std::unique_ptr<fem::FemSystem> system_;
  std::unique_ptr<fem::Integrator> integrator_;
  // The cutter edits *mesh_ in place; the trajectory poses its blade.
  std::unique_ptr<cutting::Cutter> cutter_;
  std::vector<int> surface_depth_;  // of the mesh the cutter started from (incision lag)
  std::vector<std::uint8_t> made_by_cut_;  // per tet slot
  std::optional<BladeTrajectory> trajectory_;
  bool blade_withdrawn_ = false;
  // Verify mode: the system and integrator rebuilt after the latest edit, until the next step.
  std::unique_ptr<fem::FemSystem> rebuilt_system_;
  std::unique_ptr<fem::Integrator> rebuilt_integrator_;
  fem::StabilityMonitor monitor_;
  fem::FemState state_;
  long long steps_taken_ = 0;
};

}  // namespace softcut::coupling
