#include "softcut/fem/mass_matrix.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace softcut::fem {

MassMatrix::MassMatrix(const ElasticBody& body, const StiffnessPattern& pattern, MassModel model)
    : model_(model) {
  if (pattern.num_dofs() != static_cast<int>(body.num_dofs()))
    throw std::invalid_argument("MassMatrix: pattern and body have different dof counts");
  const double density = body.material().density;
  lumped_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(body.num_dofs()));
  if (model == MassModel::consistent) consistent_ = pattern.make_matrix();
  body.mesh().for_each_tet([&](TetId tet, const TetNodes& nodes) {
    const double tet_mass = density * body.rest_data(tet).volume;
    for (int a = 0; a < 4; ++a)
      lumped_.segment<3>(3 * static_cast<Eigen::Index>(nodes[a])).array() += tet_mass / 4.0;
    if (model != MassModel::consistent) return;
    const auto& entries = pattern.tet_entries(tet);
    double* values = consistent_.valuePtr();
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b)
        for (int k = 0; k < 3; ++k)
          values[entries[static_cast<std::size_t>((3 * b + k) * 12 + 3 * a + k)]] +=
              tet_mass * (a == b ? 2.0 : 1.0) / 20.0;
  });
}

void MassMatrix::update(const ElasticBody& body, const StiffnessPattern& pattern, const PatternPatch& patch,
                        std::span<const NodeId> touched_nodes) {
  if (pattern.num_dofs() != static_cast<int>(body.num_dofs()))
    throw std::invalid_argument("MassMatrix::update: pattern and body have different dof counts");
  const TetMesh& mesh = body.mesh();
  const double density = body.material().density;
  lumped_.conservativeResize(static_cast<Eigen::Index>(body.num_dofs()));
  if (model_ == MassModel::consistent && patch.pattern_changed) {
    SparseMatrix relocated = pattern.make_matrix();
    pattern.relocate_values(patch, consistent_.valuePtr(), relocated.valuePtr());
    consistent_ = std::move(relocated);
  }
  const auto& rows = pattern.row_offsets();
  std::vector<TetId> tets;
  for (NodeId node : touched_nodes) {
    if (node < 0 || static_cast<std::size_t>(node) >= mesh.num_nodes())
      throw std::invalid_argument("MassMatrix::update: node " + std::to_string(node) + " does not exist");
    const auto i = static_cast<Eigen::Index>(node);
    const auto tets_of_node = mesh.tets_of_node(node);
    tets.assign(tets_of_node.begin(), tets_of_node.end());
    std::sort(tets.begin(), tets.end());
    double node_mass = 0.0;
    for (TetId tet : tets) node_mass += density * body.rest_data(tet).volume / 4.0;
    lumped_.segment<3>(3 * i).setConstant(node_mass);
    if (model_ != MassModel::consistent) continue;
    double* values = consistent_.valuePtr();
    std::fill(values + rows[static_cast<std::size_t>(3 * i)], values + rows[static_cast<std::size_t>(3 * i + 3)], 0.0);
    for (TetId tet : tets) {
      const double tet_mass = density * body.rest_data(tet).volume;
      const TetNodes& nodes = mesh.tet(tet);
      const auto& entries = pattern.tet_entries(tet);
      for (int a = 0; a < 4; ++a) {
        if (nodes[a] != node) continue;
        for (int b = 0; b < 4; ++b)
          for (int k = 0; k < 3; ++k)
            values[entries[static_cast<std::size_t>((3 * b + k) * 12 + 3 * a + k)]] +=
                tet_mass * (a == b ? 2.0 : 1.0) / 20.0;
      }
    }
  }
}

const SparseMatrix& MassMatrix::consistent() const {
  if (model_ != MassModel::consistent)
    throw std::logic_error("MassMatrix::consistent: the mass model is lumped");
  return consistent_;
}

Eigen::VectorXd MassMatrix::apply(const Eigen::VectorXd& v) const {
  if (model_ == MassModel::consistent) return consistent_ * v;
  return lumped_.cwiseProduct(v);
}

double MassMatrix::kinetic_energy(const Eigen::VectorXd& velocities) const {
  return 0.5 * velocities.dot(apply(velocities));
}

}  // namespace softcut::fem
