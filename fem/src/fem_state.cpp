#include "softcut/fem/fem_state.h"

namespace softcut::fem {

FemState make_rest_state(const TetMesh& mesh) {
  FemState state;
  const auto num_nodes = static_cast<Eigen::Index>(mesh.num_nodes());
  state.positions.resize(3 * num_nodes);
  for (Eigen::Index node = 0; node < num_nodes; ++node)
    state.positions.segment<3>(3 * node) = mesh.rest_position(static_cast<NodeId>(node));
  state.velocities = Eigen::VectorXd::Zero(3 * num_nodes);
  return state;
}

}  // namespace softcut::fem
