#pragma once
// The FEM's dynamic state, kept apart from the mesh (topology + rest positions only).

#include <Eigen/Core>

#include "softcut/fem/tet_mesh.h"

namespace softcut::fem {

// Node-major global vectors (entry 3 i + k is coordinate k of node i), indexed by node id. Nodes
// are append-only, so a cut grows these with the new nodes' interpolated values.
struct FemState {
  Eigen::VectorXd positions;   // x [m], 3 * num_nodes
  Eigen::VectorXd velocities;  // v [m/s], 3 * num_nodes
  double time = 0.0;           // [s]
};

// x = rest positions, v = 0, t = 0.
FemState make_rest_state(const TetMesh& mesh);

// Columns of the four node positions of `tet`, read from a global position vector.
inline Eigen::Matrix<double, 3, 4> gather_tet_positions(const TetNodes& nodes,
                                                       const Eigen::VectorXd& positions) {
  Eigen::Matrix<double, 3, 4> tet_positions;
  for (int a = 0; a < 4; ++a)
    tet_positions.col(a) = positions.segment<3>(3 * static_cast<Eigen::Index>(nodes[a]));
  return tet_positions;
}

}  // namespace softcut::fem
