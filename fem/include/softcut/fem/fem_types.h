#pragma once
// Fixed-size and global linear-algebra types of the FEM.
//
// Element vectors are node-major: entry 3 a + k is coordinate k of local node a (a = 0..3).
// Global vectors are node-major too: entry 3 i + k is coordinate k of node id i.

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace softcut::fem {

using Vector12 = Eigen::Matrix<double, 12, 1>;
using Matrix12 = Eigen::Matrix<double, 12, 12>;
// Four node positions of a tet as columns.
using TetPositions = Eigen::Matrix<double, 3, 4>;

// Global sparse matrices are stored compressed by rows (CSR) with int indices. Every FEM matrix
// here is symmetric and stored in full (both triangles), so the same arrays read as CSC too.
using SparseMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

}  // namespace softcut::fem
