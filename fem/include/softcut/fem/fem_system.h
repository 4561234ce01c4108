#pragma once
// FemSystem: the semi-discrete equations of motion of one elastic body,
//   M a + D v = f(x) + f_ext,   x = target(t) on constrained nodes,
// with f the corotational elastic force, D = alpha M + beta K Rayleigh damping, and f_ext gravity
// plus constant nodal forces. Integrators advance a FemState of this system.

#include <cstdint>
#include <utility>
#include <vector>

#include "softcut/fem/corotational_assembler.h"
#include "softcut/fem/dirichlet_constraints.h"
#include "softcut/fem/elastic_body.h"
#include "softcut/fem/fem_state.h"
#include "softcut/fem/mass_matrix.h"
#include "softcut/fem/topology_change.h"

namespace softcut::fem {

// D = mass_coefficient M + stiffness_coefficient K [1/s and s].
struct RayleighDamping {
  double mass_coefficient = 0.0;
  double stiffness_coefficient = 0.0;
};

struct ExternalLoads {
  Vec3 gravity = Vec3::Zero();                          // [m/s^2]
  std::vector<std::pair<NodeId, Vec3>> nodal_forces;    // constant forces [N]
};

struct FemSystemOptions {
  Material material;
  MassModel mass_model = MassModel::lumped;
  StiffnessMode stiffness_mode = StiffnessMode::warped;
  ElementModel element_model = ElementModel::corotational;  // linear: constant stiffness K0
  RayleighDamping damping;
  ExternalLoads loads;
  int num_threads = 1;
};

// Energies of a state [J]. gravitational = -sum_i m_i g . x_i, external_work_potential =
// -sum F . x for the nodal forces; total is their sum with kinetic and elastic.
struct SystemEnergies {
  double kinetic = 0.0;
  double elastic = 0.0;
  double gravitational = 0.0;
  double external_work_potential = 0.0;
  double total() const { return kinetic + elastic + gravitational + external_work_potential; }
};

// What FemSystem::apply_topology_change() did (the counters the coupling reports per cut).
struct TopologyUpdateReport {
  std::size_t tets_recomputed = 0;  // tets whose rest data was computed (added, or with a moved node)
  std::size_t tets_reindexed = 0;   // tets whose 16 block positions (tet_block_columns) were searched anew
  std::size_t nodes_touched = 0;    // nodes whose mass and external force were recomputed
  int rows_patched = 0;             // matrix rows rebuilt in the pattern (3 per rewritten node)
  bool pattern_changed = false;     // the linear solver must redo its symbolic analysis
  double seconds = 0.0;             // wall time of the update
};

class FemSystem {
 public:
  // Keeps a reference to `mesh`. Throws std::invalid_argument for bad options (material range,
  // negative damping, thread count, unknown node in nodal forces).
  FemSystem(const TetMesh& mesh, const FemSystemOptions& options);
  // Members refer to each other (the assembler to the body), so a system stays where it is built.
  FemSystem(const FemSystem&) = delete;
  FemSystem& operator=(const FemSystem&) = delete;

  const TetMesh& mesh() const { return body_.mesh(); }
  const ElasticBody& body() const { return body_; }
  const CorotationalAssembler& assembler() const { return assembler_; }
  const MassMatrix& mass() const { return mass_; }
  const FemSystemOptions& options() const { return options_; }
  StiffnessMode stiffness_mode() const { return options_.stiffness_mode; }
  const RayleighDamping& damping() const { return options_.damping; }
  std::size_t num_dofs() const { return body_.num_dofs(); }

  // Updates the system to its mesh after a cut edited it in place (the contract is in
  // topology_change.h; the change is checked against the mesh first and std::invalid_argument
  // names the first problem). Only the altered region is recomputed: rest data of added tets and
  // of tets using a moved node, the pattern rows of touched nodes (StiffnessPattern::patch), the
  // mass and external force at touched nodes (new ones have no nodal force); the thread
  // partition is redone. Constraint arrays grow with new nodes left free: the caller adds new
  // nodes to constrained sets (constraints().constrain_like / fix / prescribe) and carries the
  // state (carry_node_vector), then tells the integrator (Integrator::notify_topology_change).
  // The result equals a FemSystem rebuilt on the edited mesh (tests/fem/topology_update_test.cpp).
  // On an exception (e.g. an added tet is degenerate) the system is left unusable.
  TopologyUpdateReport apply_topology_change(const TopologyChange& change);

  // Counts the apply_topology_change() calls. With dofs_changed_since() it tells the implicit
  // integrators which rows of their matrices the changes since their last step reached, so that
  // a linear solver can modify its factor in place (LinearSolver::notify_topology_change).
  std::uint64_t topology_revision() const { return topology_revision_; }
  // The dofs (3 per node, sorted) of the nodes whose matrix rows the changes after `revision`
  // may have altered: nodes of removed, added and re-shaped tets, moved nodes and new nodes.
  // Every other row of M, K and the system matrices is unchanged by those changes.
  std::vector<int> dofs_changed_since(std::uint64_t revision) const;

  DirichletConstraints& constraints() { return constraints_; }
  const DirichletConstraints& constraints() const { return constraints_; }

  // f_ext (gravity on the lumped masses + nodal forces), constant in time.
  const Eigen::VectorXd& external_forces() const { return external_forces_; }
  // Per dof: 1 / lumped mass, 0 for constrained dofs and massless (orphan) nodes, which
  // explicit integrators therefore keep where the constraints put them.
  Eigen::VectorXd free_inverse_lumped_mass() const;
  // Per dof: 1 for constrained dofs, 0 otherwise.
  Eigen::VectorXd constrained_dof_mask() const;

  SystemEnergies energies(const FemState& state) const;
  SystemEnergies energies(const FemState& state, double elastic_energy) const;

 private:
  FemSystemOptions options_;
  ElasticBody body_;
  CorotationalAssembler assembler_;
  MassMatrix mass_;
  DirichletConstraints constraints_;
  Eigen::VectorXd gravity_forces_;  // m_i g per node (lumped masses)
  Eigen::VectorXd nodal_forces_;    // the constant nodal forces
  Eigen::VectorXd external_forces_;  // their sum
  std::uint64_t topology_revision_ = 0;
  // (revision, node) for every node each change touched, in revision order.
  std::vector<std::pair<std::uint64_t, NodeId>> change_log_;
};

}  // namespace softcut::fem
