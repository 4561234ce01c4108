#include "softcut/fem/mass_matrix.h"

#include <stdexcept>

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
