// symplectic-euler and central-difference: explicit, lumped mass, mass-proportional damping only
// (stiffness-proportional damping would need K v, i.e. the stiffness matrix the explicit methods
// are meant to avoid).

#include <stdexcept>

#include "integrator_backends.h"
#include "softcut/fem/stability_probes.h"

namespace softcut::fem::detail {
namespace {

void check_explicit_system(std::string_view integrator, const FemSystem& system) {
  if (system.mass().model() != MassModel::lumped)
    throw std::invalid_argument(std::string(integrator) + ": needs the lumped mass model");
  if (system.damping().stiffness_coefficient != 0.0)
    throw std::invalid_argument(std::string(integrator) +
                                ": stiffness-proportional damping is not supported by explicit integrators");
}

// a = M^-1 (f(x) + f_ext - alpha M v) on free dofs, 0 on constrained ones.
Eigen::VectorXd acceleration(const FemSystem& system, const Eigen::VectorXd& positions,
                             const Eigen::VectorXd& velocities, const Eigen::VectorXd& inverse_mass,
                             int& inverted_tets) {
  ElasticForces forces;
  system.assembler().assemble_forces(positions, forces);
  inverted_tets = forces.inverted_tets;
  return inverse_mass.cwiseProduct(forces.forces + system.external_forces()) -
         system.damping().mass_coefficient * velocities.cwiseProduct(inverse_mass.cwiseProduct(system.mass().lumped()));
}

// Constrained nodes: positions at target(t_{n+1}), velocities the finite difference of the targets.
void prescribe(const FemSystem& system, double t_from, double h, FemState& next) {
  const auto& constraints = system.constraints();
  for (NodeId node : constraints.constrained_nodes()) {
    const Vec3 from = constraints.target_position(system.mesh(), node, t_from);
    const Vec3 to = constraints.target_position(system.mesh(), node, t_from + h);
    next.positions.segment<3>(3 * static_cast<Eigen::Index>(node)) = to;
    next.velocities.segment<3>(3 * static_cast<Eigen::Index>(node)) = (to - from) / h;
  }
}

// Symplectic (semi-implicit) Euler: v_{n+1} = v_n + h a(x_n, v_n), x_{n+1} = x_n + h v_{n+1}.
class SymplecticEuler final : public Integrator {
 public:
  std::string_view name() const override { return "symplectic-euler"; }
  bool supports_stiffness_damping() const override { return false; }
  StepReport step(const FemSystem& system, FemState& state, double dt) override {
    check_time_step(name(), dt);
    check_explicit_system(name(), system);
    StepReport report;
    const Eigen::VectorXd inverse_mass = system.free_inverse_lumped_mass();
    FemState next = state;
    next.velocities += dt * acceleration(system, state.positions, state.velocities, inverse_mass, report.inverted_tets);
    next.positions += dt * next.velocities;
    prescribe(system, state.time, dt, next);
    next.time += dt;
    check_finite(next, "symplectic-euler step at t = " + std::to_string(state.time));
    state = std::move(next);
    return report;
  }
};

// Central differences in velocity-Verlet form (Belytschko, Liu & Moran, Nonlinear Finite
// Elements, sec. 6.2): x_{n+1} = x_n + h v_n + h^2/2 a_n, a_{n+1} = a(x_{n+1}, v_n + h/2 a_n),
// v_{n+1} = v_n + h/2 (a_n + a_{n+1}). a_n is kept from the previous step when the state is the
// one this integrator produced; otherwise it is recomputed.
class CentralDifference final : public Integrator {
 public:
  std::string_view name() const override { return "central-difference"; }
  bool supports_stiffness_damping() const override { return false; }
  // The kept acceleration has the old size and masses: recompute it at the next step.
  void notify_topology_change(bool) override {
    acceleration_.resize(0);
    cached_positions_.resize(0);
    cached_velocities_.resize(0);
  }
  StepReport step(const FemSystem& system, FemState& state, double dt) override {
    check_time_step(name(), dt);
    check_explicit_system(name(), system);
    StepReport report;
    const Eigen::VectorXd inverse_mass = system.free_inverse_lumped_mass();
    const bool cached = cached_positions_.size() == state.positions.size() && cached_time_ == state.time &&
                        cached_positions_ == state.positions && cached_velocities_ == state.velocities;
    if (!cached)
      acceleration_ = acceleration(system, state.positions, state.velocities, inverse_mass, report.inverted_tets);
    FemState next = state;
    next.positions += dt * state.velocities + 0.5 * dt * dt * acceleration_;
    prescribe(system, state.time, dt, next);
    const Eigen::VectorXd half_step_velocity = state.velocities + 0.5 * dt * acceleration_;
    const Eigen::VectorXd next_acceleration =
        acceleration(system, next.positions, half_step_velocity, inverse_mass, report.inverted_tets);
    next.velocities = state.velocities + 0.5 * dt * (acceleration_ + next_acceleration);
    prescribe(system, state.time, dt, next);
    next.time += dt;
    check_finite(next, "central-difference step at t = " + std::to_string(state.time));
    state = std::move(next);
    acceleration_ = next_acceleration;
    cached_positions_ = state.positions;
    cached_velocities_ = state.velocities;
    cached_time_ = state.time;
    return report;
  }

 private:
  Eigen::VectorXd acceleration_, cached_positions_, cached_velocities_;
  double cached_time_ = 0.0;
};

}  // namespace

std::unique_ptr<Integrator> make_symplectic_euler(const IntegratorOptions&) {
  return std::make_unique<SymplecticEuler>();
}
std::unique_ptr<Integrator> make_central_difference(const IntegratorOptions&) {
  return std::make_unique<CentralDifference>();
}

}  // namespace softcut::fem::detail
