#include "softcut/cutting/symbolic_perturbation.h"

#include <algorithm>
#include <array>
#include <tuple>

#include "softcut/cutting/exact_predicates.h"

namespace softcut::cutting {

bool operator<(const SymbolicPoint& a, const SymbolicPoint& b) {
  if (a.kind_ != b.kind_) return a.kind_ < b.kind_;  // mesh nodes first
  if (a.kind_ == SymbolicPoint::Kind::mesh_node) return a.node_ < b.node_;
  return std::tie(a.position_.x(), a.position_.y(), a.position_.z()) <
         std::tie(b.position_.x(), b.position_.y(), b.position_.z());
}

bool operator==(const SymbolicPoint& a, const SymbolicPoint& b) { return !(a < b) && !(b < a); }

namespace {

int sign_of(double x) { return (x > 0) - (x < 0); }

// Exact sign of the 3 x 3 determinant with rows (1, p_u, p_v), (1, q_u, q_v), (1, r_u, r_v):
// orient2d of the points projected on coordinates u < v. It equals orient3d of the projections
// lifted to z = 0 with the apex (0, 0, 1) (expand that 4 x 4 determinant along the apex's row),
// which is exact.
int orient2d_projected(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& r,
                       int u, int v) {
  return orient3d(Eigen::Vector3d(p(u), p(v), 0.0), Eigen::Vector3d(q(u), q(v), 0.0),
                  Eigen::Vector3d(r(u), r(v), 0.0), Eigen::Vector3d(0.0, 0.0, 1.0));
}

}  // namespace

// With M the 4 x 4 matrix of rows (1, x, y, z) of the points in argument order (its determinant
// has orient3d's sign), the perturbed determinant is a polynomial in eps: by the generalised
// Laplace expansion, one term per set S of perturbed entries (row r, column c >= 1) with distinct
// rows and columns, eps^(sum of 2^rank(r, c)) times sgn(sigma_S) det(M without S's rows and
// columns), where sigma_S maps S's rows to its columns and the other rows, in order, to the
// other columns, in order. The exponents of distinct sets differ (sums of distinct powers of
// two), so the sign is that of the first set, in increasing exponent, whose minor is not zero.
// Ranking the 12 (row, coordinate) pairs of this call by the global order turns each exponent
// into a 12-bit mask that orders the sets the same way; the empty set (mask 0) is orient3d
// itself, and a set of three always has the minor det(1) = 1, so the loop ends.
int orient3d_symbolic(const SymbolicPoint& a, const SymbolicPoint& b, const SymbolicPoint& c,
                      const SymbolicPoint& d) {
  const std::array<const SymbolicPoint*, 4> point{&a, &b, &c, &d};
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      if (*point[i] == *point[j]) return 0;
  const int exact = orient3d(a.position(), b.position(), c.position(), d.position());
  if (exact != 0) return exact;

  // Rows sorted by perturbation order; pair (row, coordinate) has rank 3 * (row's place) + j.
  std::array<int, 4> row_by_place{0, 1, 2, 3};
  std::sort(row_by_place.begin(), row_by_place.end(),
            [&](int i, int j) { return *point[i] < *point[j]; });

  for (unsigned mask = 1; mask < (1u << 12); ++mask) {
    // Decode the set: bit 3 * place + j perturbs row row_by_place[place], column j + 1.
    std::array<int, 4> column_of_row{-1, -1, -1, -1};
    unsigned columns_used = 0;
    bool valid = true;
    for (int bit = 0; bit < 12 && valid; ++bit) {
      if (!(mask >> bit & 1u)) continue;
      const int row = row_by_place[static_cast<std::size_t>(bit / 3)];
      const int column = bit % 3 + 1;
      if (column_of_row[static_cast<std::size_t>(row)] != -1 || (columns_used >> column & 1u))
        valid = false;
      column_of_row[static_cast<std::size_t>(row)] = column;
      columns_used |= 1u << column;
    }
    if (!valid) continue;

    // sigma_S: the set's rows to its columns, the others in order to the remaining columns.
    std::array<int, 4> sigma = column_of_row;
    std::array<int, 4> free_rows{}, free_columns{};
    int free_count = 0, column_count = 0;
    for (int row = 0; row < 4; ++row)
      if (sigma[static_cast<std::size_t>(row)] == -1) free_rows[static_cast<std::size_t>(free_count++)] = row;
    for (int column = 0; column < 4; ++column)
      if (!(columns_used >> column & 1u)) free_columns[static_cast<std::size_t>(column_count++)] = column;
    for (int k = 0; k < free_count; ++k)
      sigma[static_cast<std::size_t>(free_rows[static_cast<std::size_t>(k)])] =
          free_columns[static_cast<std::size_t>(k)];
    int inversions = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
        if (sigma[static_cast<std::size_t>(i)] > sigma[static_cast<std::size_t>(j)]) ++inversions;
    const int permutation_sign = inversions % 2 == 0 ? 1 : -1;

    // The minor: rows free_rows, columns free_columns (column 0, the ones, is always among them).
    auto at = [&](int k) -> const Eigen::Vector3d& {
      return point[static_cast<std::size_t>(free_rows[static_cast<std::size_t>(k)])]->position();
    };
    int minor = 0;
    switch (free_count) {
      case 3:  // (1, u, v) rows: orient2d on the two unperturbed coordinates
        minor = orient2d_projected(at(0), at(1), at(2), free_columns[1] - 1, free_columns[2] - 1);
        break;
      case 2: {  // (1, u) rows: u_1 - u_0
        const int u = free_columns[1] - 1;
        minor = sign_of(at(1)(u) - at(0)(u));  // exact: the sign of a difference of doubles
        break;
      }
      case 1:
        minor = 1;
        break;
      default:
        break;
    }
    if (minor != 0) return permutation_sign * minor;
  }
  return 0;  // unreachable: a set of three pairs has minor 1
}

}  // namespace softcut::cutting
