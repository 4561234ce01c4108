#pragma once
// The cutters take current positions as one fem::Vec3 per node; the FEM keeps them node-major in
// one vector (fem::FemState::positions: entry 3 i + k is coordinate k of node i). This converts.

#include <Eigen/Core>

#include <vector>

#include "softcut/fem/tet_mesh.h"

namespace softcut::cutting {

// Throws std::invalid_argument if the size is not a multiple of 3.
std::vector<fem::Vec3> node_positions(const Eigen::VectorXd& node_major);

}  // namespace softcut::cutting
