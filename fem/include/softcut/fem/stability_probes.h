#pragma once
// Stability probes, on request: energies and their drift, inverted tets, the linear solver's
// iterations, residual and condition estimate, the largest eigenvalue of M^-1 K with the explicit
// critical time step, and a NaN/Inf guard that stops a run with a message.

#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "softcut/fem/fem_system.h"
#include "softcut/fem/integrator.h"

namespace softcut::fem {

// Thrown when a run produces a non-finite state; the message names where.
class SimulationDiverged : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws SimulationDiverged naming `where` and the first bad dof if x or v has a NaN or Inf.
void check_finite(const FemState& state, const std::string& where);

struct SpectralEstimate {
  double largest_eigenvalue = 0.0;   // lambda_max(M^-1 K) [1/s^2], free dofs, lumped mass
  double critical_time_step = 0.0;   // 2 / sqrt(lambda_max) [s]: explicit central difference /
                                     // symplectic Euler are unstable above it (undamped)
  int iterations = 0;
  bool converged = false;            // relative change of the estimate below the tolerance
};

// Power iteration on the generalised problem K u = lambda M u (lumped M), constrained dofs
// removed, with K the system's stiffness (its stiffness mode) at `positions`. Iterates
// u <- M^-1 K u; the Rayleigh quotient u.K u / u.M u converges to lambda_max from below.
SpectralEstimate estimate_largest_eigenvalue(const FemSystem& system, const Eigen::VectorXd& positions,
                                             int max_iterations = 500, double relative_tolerance = 1e-6);

// Extremal eigenvalues and condition number of an SPD matrix.
struct ConditionEstimate {
  double largest_eigenvalue = 0.0;
  double smallest_eigenvalue = 0.0;
  double condition_number = 0.0;  // largest / smallest
  int iterations = 0;             // of the slower of the two iterations
  bool converged = false;
};

// Power iteration on A for lambda_max and inverse iteration (CHOLMOD factor of A) for
// lambda_min, each until the Rayleigh quotient changes by less than `relative_tolerance`. The
// quotients converge from inside the spectrum, so the condition number is a lower bound that
// tightens with the iterations. Throws LinearSolverError if A is not positive definite.
ConditionEstimate estimate_condition_number(const SparseMatrix& matrix, int max_iterations = 300,
                                            double relative_tolerance = 1e-6);

// Which probes StabilityMonitor::record evaluates (DESIGN.md: no probe nobody asked for).
struct StabilityProbeOptions {
  bool energies = true;
  // CHOLMOD's reciprocal condition estimate of the last factorised system matrix (only solvers
  // that have one report it).
  bool condition_estimate = false;
  // Power iteration for lambda_max(M^-1 K) at the current positions (costly: many K products).
  bool spectral_estimate = false;
  // Extremal eigenvalues of the integrator's last system matrix (estimate_condition_number:
  // a CHOLMOD factorisation and a few hundred solves; implicit integrators only).
  bool eigenvalue_condition_estimate = false;
  // The monitor reports divergence (throws SimulationDiverged) when the total energy exceeds its
  // initial value by more than this many times the energy scale (see StabilityRecord). Infinity
  // turns the check off; a dissipative or conservative integrator never comes near 1.
  double energy_growth_limit = std::numeric_limits<double>::infinity();
};

struct StabilityRecord {
  double time = 0.0;
  SystemEnergies energies;
  // (E_total(t) - E_total(t0)) / scale, with scale = max(|E_total(t0)|, E_kin(t0) + E_el(t0)),
  // the first recorded state being t0. 0 when energies are not probed.
  double energy_drift = 0.0;
  int inverted_tets = 0;
  int newton_iterations = 0;
  int linear_iterations = 0;
  double linear_residual = 0.0;
  std::optional<double> reciprocal_condition;
  std::optional<SpectralEstimate> spectral;
  std::optional<ConditionEstimate> condition;
};

// Records probes step after step and stops a diverging run: record() throws SimulationDiverged
// with a message naming the time and the reason when the state is not finite or the energy grew
// past the limit. The caller keeps its last good state (the integrators never overwrite a good
// state with a non-finite one).
class StabilityMonitor {
 public:
  explicit StabilityMonitor(const StabilityProbeOptions& options = {});

  // `report` and `integrator` are those of the step that produced `state` (integrator may be
  // nullptr for the initial state).
  StabilityRecord record(const FemSystem& system, const FemState& state, const StepReport& report = {},
                         const Integrator* integrator = nullptr);

  const StabilityProbeOptions& options() const { return options_; }
  // Largest |energy_drift| seen so far.
  double worst_energy_drift() const { return worst_drift_; }

 private:
  StabilityProbeOptions options_;
  bool has_reference_ = false;
  double reference_energy_ = 0.0;
  double energy_scale_ = 0.0;
  double worst_drift_ = 0.0;
};

}  // namespace softcut::fem
