#include "softcut/fem/fem_system.h"

#include <algorithm>
#include <chrono>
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
  assembler_.set_element_model(options.element_model);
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

TopologyUpdateReport FemSystem::apply_topology_change(const TopologyChange& change) {
  const auto start = std::chrono::steady_clock::now();
  const TetMesh& mesh = body_.mesh();
  if (static_cast<int>(3 * change.first_new_node) != assembler_.pattern().num_dofs())
    throw std::invalid_argument("FemSystem::apply_topology_change: the change starts at node " +
                                std::to_string(change.first_new_node) + " but the system has " +
                                std::to_string(assembler_.pattern().num_dofs() / 3) + " nodes");
  if (const auto problems = check_topology_change(mesh, change); !problems.empty())
    throw std::invalid_argument("FemSystem::apply_topology_change: the change breaks its contract (" +
                                std::to_string(problems.size()) + " problems), first: " + problems.front());
  TopologyUpdateReport report;

  // Tets whose rest shape is new: added ones, and live ones using a moved node.
  std::vector<TetId> reshaped(change.added_tets.begin(), change.added_tets.end());
  for (const NodePlacement& moved : change.moved_nodes)
    for (TetId tet : mesh.tets_of_node(moved.node)) reshaped.push_back(tet);
  std::sort(reshaped.begin(), reshaped.end());
  reshaped.erase(std::unique(reshaped.begin(), reshaped.end()), reshaped.end());
  body_.update_rest_data(reshaped);
  report.tets_recomputed = reshaped.size();

  // Nodes whose mass changes: those of removed tets (read before the pattern forgets them), of
  // re-shaped tets, and new nodes.
  std::vector<NodeId> touched;
  for (TetId tet : change.removed_tets)
    for (NodeId node : assembler_.pattern().tet_nodes(tet)) touched.push_back(node);
  for (TetId tet : reshaped)
    for (NodeId node : mesh.tet(tet)) touched.push_back(node);
  for (const NodePlacement& p : change.new_nodes) touched.push_back(p.node);
  std::sort(touched.begin(), touched.end());
  touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
  report.nodes_touched = touched.size();

  const PatternPatch patch = assembler_.update_topology(change.removed_tets, change.added_tets);
  report.pattern_changed = patch.pattern_changed;
  report.rows_patched = patch.rows_patched();
  report.tets_reindexed = patch.tets_reindexed;
  mass_.update(body_, assembler_.pattern(), patch, touched);

  const Eigen::Index dofs = static_cast<Eigen::Index>(num_dofs());
  const Eigen::Index old_dofs = gravity_forces_.size();
  gravity_forces_.conservativeResize(dofs);
  nodal_forces_.conservativeResize(dofs);
  nodal_forces_.tail(dofs - old_dofs).setZero();
  external_forces_.conservativeResize(dofs);
  for (NodeId node : touched) {
    const auto i = static_cast<Eigen::Index>(node);
    gravity_forces_.segment<3>(3 * i) = mass_.lumped()(3 * i) * options_.loads.gravity;
    external_forces_.segment<3>(3 * i) = gravity_forces_.segment<3>(3 * i) + nodal_forces_.segment<3>(3 * i);
  }
  constraints_.grow_to(mesh.num_nodes());
  ++topology_revision_;
  for (NodeId node : touched) change_log_.emplace_back(topology_revision_, node);
  for (const NodePlacement& moved : change.moved_nodes) change_log_.emplace_back(topology_revision_, moved.node);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

// From the end of the log back to `revision`: the cost follows the changes, not the mesh.
std::vector<int> FemSystem::dofs_changed_since(std::uint64_t revision) const {
  std::vector<NodeId> nodes;
  for (auto entry = change_log_.rbegin(); entry != change_log_.rend() && entry->first > revision; ++entry)
    nodes.push_back(entry->second);
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  std::vector<int> dofs;
  dofs.reserve(3 * nodes.size());
  for (NodeId node : nodes)
    for (int k = 0; k < 3; ++k) dofs.push_back(3 * static_cast<int>(node) + k);
  return dofs;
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
