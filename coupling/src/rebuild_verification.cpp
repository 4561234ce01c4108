#include "softcut/coupling/rebuild_verification.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace softcut::coupling {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

double relative_difference(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) return kInfinity;
  if (a.size() == 0) return 0.0;
  const double difference = (a - b).cwiseAbs().maxCoeff();
  if (difference == 0.0) return 0.0;
  const double scale = b.cwiseAbs().maxCoeff();
  return scale > 0.0 ? difference / scale : kInfinity;
}

double relative_difference(double a, double b) {
  if (a == b) return 0.0;
  return b != 0.0 ? std::abs(a - b) / std::abs(b) : kInfinity;
}

// Entry by entry, whatever the two sparsity layouts (Eigen's sparse difference merges them).
double relative_difference(const fem::SparseMatrix& a, const fem::SparseMatrix& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return kInfinity;
  const fem::SparseMatrix difference = a - b;
  double largest = 0.0, scale = 0.0;
  for (Eigen::Index k = 0; k < difference.nonZeros(); ++k)
    largest = std::max(largest, std::abs(difference.valuePtr()[k]));
  for (Eigen::Index k = 0; k < b.nonZeros(); ++k) scale = std::max(scale, std::abs(b.valuePtr()[k]));
  if (largest == 0.0) return 0.0;
  return scale > 0.0 ? largest / scale : kInfinity;
}

// The linearised backward-Euler right-hand side h (f + f_ext - D v - h K v), zero on constrained
// dofs (their rows are replaced by the constraint).
Eigen::VectorXd backward_euler_rhs(const fem::FemSystem& system, const fem::FemState& state, double dt,
                                   const fem::ElasticForces& forces, const fem::SparseMatrix& stiffness) {
  const Eigen::VectorXd kv = stiffness * state.velocities;
  const Eigen::VectorXd damping_force = system.damping().mass_coefficient * system.mass().apply(state.velocities) +
                                        system.damping().stiffness_coefficient * kv;
  Eigen::VectorXd rhs = dt * (forces.forces + system.external_forces() - damping_force - dt * kv);
  const Eigen::VectorXd constrained = system.constrained_dof_mask();
  return rhs.cwiseProduct(Eigen::VectorXd::Ones(rhs.size()) - constrained);
}

}  // namespace

std::vector<QuantityDifference> compare_systems(const fem::FemSystem& local, const fem::FemSystem& rebuilt,
                                                const fem::FemState& state, double dt) {
  std::vector<QuantityDifference> differences;
  differences.push_back(
      {"constrained dofs", relative_difference(local.constrained_dof_mask(), rebuilt.constrained_dof_mask())});
  differences.push_back({"lumped mass", relative_difference(local.mass().lumped(), rebuilt.mass().lumped())});
  if (rebuilt.mass().model() == fem::MassModel::consistent)
    differences.push_back({"consistent mass matrix",
                           local.mass().model() == fem::MassModel::consistent
                               ? relative_difference(local.mass().consistent(), rebuilt.mass().consistent())
                               : kInfinity});
  differences.push_back({"external forces", relative_difference(local.external_forces(), rebuilt.external_forces())});

  fem::ElasticForces local_forces, rebuilt_forces;
  fem::SparseMatrix local_stiffness = local.assembler().pattern().make_matrix();
  fem::SparseMatrix rebuilt_stiffness = rebuilt.assembler().pattern().make_matrix();
  local.assembler().assemble_tangent(state.positions, local.stiffness_mode(), local_forces, local_stiffness);
  rebuilt.assembler().assemble_tangent(state.positions, rebuilt.stiffness_mode(), rebuilt_forces, rebuilt_stiffness);
  differences.push_back({"elastic forces f(x)", relative_difference(local_forces.forces, rebuilt_forces.forces)});
  differences.push_back(
      {"elastic energy", relative_difference(local_forces.elastic_energy, rebuilt_forces.elastic_energy)});
  differences.push_back({"stiffness matrix K(x)", relative_difference(local_stiffness, rebuilt_stiffness)});
  differences.push_back(
      {"right-hand side h (f + f_ext - D v - h K v)",
       relative_difference(backward_euler_rhs(local, state, dt, local_forces, local_stiffness),
                           backward_euler_rhs(rebuilt, state, dt, rebuilt_forces, rebuilt_stiffness))});
  return differences;
}

std::vector<QuantityDifference> compare_solutions(const fem::FemState& start, const fem::FemState& local,
                                                  const fem::FemState& rebuilt) {
  const auto relative_to_change = [](const Eigen::VectorXd& start_values, const Eigen::VectorXd& a,
                                     const Eigen::VectorXd& b) {
    if (a.size() != b.size() || b.size() != start_values.size()) return kInfinity;
    if (b.size() == 0) return 0.0;
    const double difference = (a - b).cwiseAbs().maxCoeff();
    if (difference == 0.0) return 0.0;
    const double change = (b - start_values).cwiseAbs().maxCoeff();
    return change > 0.0 ? difference / change : kInfinity;
  };
  return {{"velocities after the step", relative_to_change(start.velocities, local.velocities, rebuilt.velocities)},
          {"positions after the step", relative_to_change(start.positions, local.positions, rebuilt.positions)}};
}

double matrix_relative_difference(const fem::SparseMatrix& local, const fem::SparseMatrix& rebuilt) {
  return relative_difference(local, rebuilt);
}

QuantityDifference largest_difference(std::span<const QuantityDifference> differences) {
  QuantityDifference largest{"none", 0.0};
  for (const QuantityDifference& d : differences)
    // NaN counts as the worst: a comparison that produced it proves nothing.
    if (std::isnan(d.relative_difference) || d.relative_difference > largest.relative_difference) {
      largest = d;
      if (std::isnan(d.relative_difference)) break;
    }
  return largest;
}

double solution_tolerance(const std::string& linear_solver, const fem::IntegratorOptions& options,
                          const std::string& integrator) {
  double tolerance = 1e-9;
  if (linear_solver.rfind("pcg", 0) == 0)
    tolerance = std::max(tolerance, 1e4 * options.linear_solver_options.relative_tolerance);
  if (integrator == "backward-euler-newton" || integrator == "quasi-static")
    tolerance = std::max(tolerance, 1e2 * options.newton_tolerance);
  if (integrator.rfind("sundials", 0) == 0)
    tolerance = std::max(tolerance, 1e2 * options.ode_relative_tolerance);
  return tolerance;
}

}  // namespace softcut::coupling
