#include "softcut/fem/fem_system.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace softcut::fem {
namespace {

const FemSystemOptions& validated(const FemSystemOptions& options) {
  const RayleighDamping& d = options.damping;
  if (!(d.mass_coefficient >= 0.0) || !(d.stiffness_coefficient >= 0.0) ||
      !std::isfinite(d.mass_coefficient) || !std::isfinite(d.stiffness_coefficient))
    throw std::invalid_argument("FemSystem: Rayleigh damping coefficients must be finite and >= 0");
  if (!options.loads.gravity.allFinite())
    throw std::invalid_argument("FemSystem: gravity is not finite");
  return options;
}

}  // namespace

FemSystem::FemSystem(const TetMesh& mesh, const FemSystemOptions& options)
    : options_(validated(options)),
      body_(mesh, options.material),
      assembler_(body_),
      mass_(body_, assembler_.pattern(), options.mass_model) {
  assembler_.set_num_threads(options.num_threads);
  const Eigen::Index dofs = static_cast<Eigen::Index>(num_dofs());
  gravity_forces_.resize(dofs);
  for (Eigen::Index node = 0; node < dofs / 3; ++node)
    gravity_forces_.segment<3>(3 * node) = mass_.lumped()(3 * node) * options.loads.gravity;
  nodal_forces_.setZero(dofs);
  for (const auto& [node, force] : options.loads.nodal_forces) {
    if (node < 0 || static_cast<std::size_t>(node) >= mesh.num_nodes() || !force.allFinite())
      throw std::invalid_argument("FemSystem: nodal force on node " + std::to_string(node) +
                                  " is not finite or the node does not exist");
    nodal_forces_.segment<3>(3 * static_cast<Eigen::Index>(node)) += force;
  }
  external_forces_ = gravity_forces_ + nodal_forces_;
}

Eigen::VectorXd FemSystem::free_inverse_lumped_mass() const {
  Eigen::VectorXd inverse = Eigen::VectorXd::Zero(mass_.lumped().size());
  for (Eigen::Index i = 0; i < inverse.size(); ++i)
    if (mass_.lumped()(i) > 0.0) inverse(i) = 1.0 / mass_.lumped()(i);
  for (int dof : constraints_.constrained_dofs()) inverse(dof) = 0.0;
  return inverse;
}

Eigen::VectorXd FemSystem::constrained_dof_mask() const {
  Eigen::VectorXd mask = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(num_dofs()));
  for (int dof : constraints_.constrained_dofs()) mask(dof) = 1.0;
  return mask;
}

SystemEnergies FemSystem::energies(const FemState& state) const {
  ElasticForces forces;
  assembler_.assemble_forces(state.positions, forces);
  return energies(state, forces.elastic_energy);
}

SystemEnergies FemSystem::energies(const FemState& state, double elastic_energy) const {
  SystemEnergies e;
  e.kinetic = mass_.kinetic_energy(state.velocities);
  e.elastic = elastic_energy;
  e.gravitational = -gravity_forces_.dot(state.positions);
  e.external_work_potential = -nodal_forces_.dot(state.positions);
  return e;
}

}  // namespace softcut::fem
