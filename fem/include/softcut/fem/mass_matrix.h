#pragma once
// Mass of the body: lumped (diagonal) or consistent.
//
// Consistent mass of a linear tet (Zienkiewicz & Taylor, The Finite Element Method vol. 1, 6th ed.,
// sec. 6.2): M_ab = rho V (1 + delta_ab) / 20 * I3. Lumped mass is its row sum: rho V / 4 at each
// node. Both give the same total mass and the same force rho g V / 4 per node under gravity.

#include <Eigen/Core>

#include <span>

#include "softcut/fem/elastic_body.h"
#include "softcut/fem/fem_types.h"
#include "softcut/fem/stiffness_pattern.h"

namespace softcut::fem {

enum class MassModel { lumped, consistent };

class MassMatrix {
 public:
  // The consistent matrix uses `pattern` (which must be of the body's mesh).
  MassMatrix(const ElasticBody& body, const StiffnessPattern& pattern, MassModel model);

  // After a cut: `pattern` has been patched (`patch` says how) and the body has new rest data.
  // The lumped mass, and for the consistent model the rows, of `touched_nodes` (nodes of
  // removed, added or re-shaped tets, and new nodes) are recomputed from their tets in
  // increasing id order, as the constructor sums them, so they equal a rebuild exactly; the
  // other rows are carried over.
  void update(const ElasticBody& body, const StiffnessPattern& pattern, const PatternPatch& patch,
              std::span<const NodeId> touched_nodes);

  MassModel model() const { return model_; }
  // Lumped mass per dof (3 entries per node, equal) [kg]; the row sums of the consistent matrix.
  const Eigen::VectorXd& lumped() const { return lumped_; }
  // The consistent matrix in the stiffness pattern; only for MassModel::consistent.
  const SparseMatrix& consistent() const;
  // M v.
  Eigen::VectorXd apply(const Eigen::VectorXd& v) const;
  // 1/2 v^T M v [J].
  double kinetic_energy(const Eigen::VectorXd& velocities) const;
  double total_mass() const { return lumped_.sum() / 3.0; }

 private:
  MassModel model_;
  Eigen::VectorXd lumped_;
  SparseMatrix consistent_;
};

}  // namespace softcut::fem
