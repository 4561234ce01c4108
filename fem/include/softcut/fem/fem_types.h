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
// here is symmetric; by default it is stored in full (both triangles), so the same arrays read as
// CSC too.
using SparseMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

// How a symmetric SparseMatrix is stored.
//   full            both triangles: row i holds every column j of the pattern.
//   lower_triangle  row i holds only the columns j <= i of the pattern, sorted, so its diagonal
//                   entry is the row's last; A_ij for j > i is A_ji. Read as CSC the same arrays
//                   are the upper triangle (what CHOLMOD reads with stype +1 and Eigen with
//                   Eigen::Upper on a column-major view). Half the memory, and an assembly that
//                   writes 78 of the 144 entries of a tet (the 6 blocks of distinct node pairs
//                   below the diagonal and the lower halves of the 4 diagonal blocks).
enum class SymmetricStorage { full, lower_triangle };

}  // namespace softcut::fem
