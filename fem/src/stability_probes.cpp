#include "softcut/fem/stability_probes.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace softcut::fem {

void check_finite(const FemState& state, const std::string& where) {
  const auto check = [&](const Eigen::VectorXd& values, const char* what) {
    for (Eigen::Index i = 0; i < values.size(); ++i)
      if (!std::isfinite(values(i))) {
        std::ostringstream message;
        message << where << ": " << what << " of node " << i / 3 << " (coordinate " << i % 3
                << ") is " << values(i) << "; the run diverged";
        throw SimulationDiverged(message.str());
      }
  };
  check(state.positions, "position");
  check(state.velocities, "velocity");
}

SpectralEstimate estimate_largest_eigenvalue(const FemSystem& system, const Eigen::VectorXd& positions,
                                             int max_iterations, double relative_tolerance) {
  SparseMatrix stiffness = system.assembler().pattern().make_matrix();
  ElasticForces forces;
  system.assembler().assemble_tangent(positions, system.stiffness_mode(), forces, stiffness);
  const Eigen::VectorXd inverse_mass = system.free_inverse_lumped_mass();  // 0 on constrained dofs
  const Eigen::VectorXd& mass = system.mass().lumped();

  // A fixed pseudo-random start with components along every mode (deterministic).
  Eigen::VectorXd u(positions.size());
  for (Eigen::Index i = 0; i < u.size(); ++i) u(i) = std::sin(1.0 + 12.9898 * static_cast<double>(i));
  u = u.cwiseProduct(inverse_mass.cwiseSign());

  SpectralEstimate estimate;
  double previous = 0.0;
  for (int iteration = 1; iteration <= max_iterations; ++iteration) {
    const Eigen::VectorXd ku = stiffness * u;
    const double mass_norm = u.dot(mass.cwiseProduct(u));
    if (!(mass_norm > 0.0)) break;  // no free dof with mass
    estimate.largest_eigenvalue = u.dot(ku) / mass_norm;
    estimate.iterations = iteration;
    if (iteration > 1 && std::abs(estimate.largest_eigenvalue - previous) <=
                             relative_tolerance * std::abs(estimate.largest_eigenvalue)) {
      estimate.converged = true;
      break;
    }
    previous = estimate.largest_eigenvalue;
    u = inverse_mass.cwiseProduct(ku);
    u /= std::sqrt(u.dot(mass.cwiseProduct(u)));
  }
  estimate.critical_time_step =
      estimate.largest_eigenvalue > 0.0 ? 2.0 / std::sqrt(estimate.largest_eigenvalue) : INFINITY;
  return estimate;
}

ConditionEstimate estimate_condition_number(const SparseMatrix& matrix, int max_iterations,
                                            double relative_tolerance) {
  if (matrix.rows() == 0) throw std::invalid_argument("estimate_condition_number: empty matrix");
  auto factor = make_linear_solver("cholmod");
  factor->setup(matrix);
  // u <- op(u) / |op(u)| with the Rayleigh quotient u.A u / u.u; op = A or A^-1.
  const auto extremal = [&](bool inverse, int& iterations, bool& converged) {
    Eigen::VectorXd u(matrix.rows());
    for (Eigen::Index i = 0; i < u.size(); ++i) u(i) = std::sin(1.0 + 12.9898 * static_cast<double>(i));
    u.normalize();
    double previous = 0.0, quotient = 0.0;
    Eigen::VectorXd next;
    converged = false;
    for (iterations = 1; iterations <= max_iterations; ++iterations) {
      if (inverse) {
        factor->solve(u, next);
      } else {
        next = matrix * u;
      }
      quotient = u.dot(next);  // u.A u or u.A^-1 u, |u| = 1
      if (iterations > 1 && std::abs(quotient - previous) <= relative_tolerance * std::abs(quotient)) {
        converged = true;
        break;
      }
      previous = quotient;
      u = next / next.norm();
    }
    return inverse ? 1.0 / quotient : quotient;
  };
  ConditionEstimate estimate;
  int largest_iterations = 0, smallest_iterations = 0;
  bool largest_converged = false, smallest_converged = false;
  estimate.largest_eigenvalue = extremal(false, largest_iterations, largest_converged);
  estimate.smallest_eigenvalue = extremal(true, smallest_iterations, smallest_converged);
  estimate.condition_number = estimate.largest_eigenvalue / estimate.smallest_eigenvalue;
  estimate.iterations = std::max(largest_iterations, smallest_iterations);
  estimate.converged = largest_converged && smallest_converged;
  return estimate;
}

StabilityMonitor::StabilityMonitor(const StabilityProbeOptions& options) : options_(options) {
  if (!(options.energy_growth_limit > 0.0))
    throw std::invalid_argument("StabilityMonitor: energy_growth_limit must be > 0");
}

StabilityRecord StabilityMonitor::record(const FemSystem& system, const FemState& state,
                                         const StepReport& report, const Integrator* integrator) {
  check_finite(state, "stability probe at t = " + std::to_string(state.time));
  StabilityRecord record;
  record.time = state.time;
  record.newton_iterations = report.newton_iterations;
  record.linear_iterations = report.linear_iterations;
  record.linear_residual = report.linear_residual;

  ElasticForces forces;
  system.assembler().assemble_forces(state.positions, forces);
  record.inverted_tets = forces.inverted_tets;
  if (options_.energies) {
    record.energies = system.energies(state, forces.elastic_energy);
    const double total = record.energies.total();
    if (!std::isfinite(total))
      throw SimulationDiverged("stability probe at t = " + std::to_string(state.time) +
                               ": the total energy is not finite; the run diverged");
    if (!has_reference_) {
      has_reference_ = true;
      reference_energy_ = total;
      energy_scale_ = std::max({std::abs(total), record.energies.kinetic + record.energies.elastic,
                                std::numeric_limits<double>::min()});
    }
    record.energy_drift = (total - reference_energy_) / energy_scale_;
    worst_drift_ = std::max(worst_drift_, std::abs(record.energy_drift));
    if (record.energy_drift > options_.energy_growth_limit) {
      std::ostringstream message;
      message << "stability probe at t = " << state.time << ": the total energy grew by "
              << record.energy_drift << " times its initial scale (limit "
              << options_.energy_growth_limit << "); the run diverged";
      throw SimulationDiverged(message.str());
    }
  }
  if (options_.condition_estimate && integrator != nullptr && integrator->linear_solver() != nullptr)
    record.reciprocal_condition = integrator->linear_solver()->reciprocal_condition_estimate();
  if (options_.spectral_estimate) record.spectral = estimate_largest_eigenvalue(system, state.positions);
  if (options_.eigenvalue_condition_estimate && integrator != nullptr &&
      integrator->last_system_matrix() != nullptr)
    record.condition = estimate_condition_number(*integrator->last_system_matrix());
  return record;
}

}  // namespace softcut::fem
