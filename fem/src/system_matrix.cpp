#include "system_matrix.h"

#include "worker_team.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace softcut::fem::detail {

namespace {

// out = mass_weight M + stiffness_weight K over the pattern and, if `velocity` is given,
// k_v = K velocity, in one pass over the rows of K, split between the members of `team` (all on
// the caller if null or of one member). Each row's product sums in storage order whatever the split.
void combine_rows(const FemSystem& system, double mass_weight, const SparseMatrix& stiffness,
                  double stiffness_weight, SparseMatrix& out, const double* velocity, double* k_v,
                  WorkerTeam* team) {
  const StiffnessPattern& pattern = system.assembler().pattern();
  const int entries = pattern.num_entries();
  const int rows = pattern.num_dofs();
  if (stiffness.nonZeros() != entries || out.nonZeros() != entries || !stiffness.isCompressed() ||
      stiffness.rows() != rows)
    throw std::invalid_argument("combine_mass_and_stiffness: matrices do not have the pattern");
  const int* row_start = stiffness.outerIndexPtr();
  const int* columns = stiffness.innerIndexPtr();
  const double* k = stiffness.valuePtr();
  double* result = out.valuePtr();
  const MassMatrix& mass = system.mass();
  const bool consistent = mass.model() == MassModel::consistent;
  const double* m = consistent ? mass.consistent().valuePtr() : nullptr;
  const double* lumped = consistent ? nullptr : mass.lumped().data();
  const auto combine = [&](int begin, int end) {
    for (int row = begin; row < end; ++row) {
      if (velocity != nullptr) {
        double sum = 0.0;
        for (int e = row_start[row]; e < row_start[row + 1]; ++e) {
          sum += k[e] * velocity[columns[e]];
          result[e] = stiffness_weight * k[e];
        }
        k_v[row] = sum;
      } else {
        for (int e = row_start[row]; e < row_start[row + 1]; ++e) result[e] = stiffness_weight * k[e];
      }
      if (consistent) {
        for (int e = row_start[row]; e < row_start[row + 1]; ++e) result[e] += mass_weight * m[e];
      } else {
        result[pattern.diagonal_entry(row)] += mass_weight * lumped[row];
      }
    }
  };
  if (team == nullptr || team->size() == 1) {
    combine(0, rows);
    return;
  }
  const int chunks = std::min(8 * team->size(), rows);
  team->for_each_chunk(chunks, [&](int chunk) {
    const auto [begin, end] = WorkerTeam::balanced_range(row_start, rows, chunk, chunks);
    combine(begin, end);
  });
}

}  // namespace

void combine_mass_and_stiffness(const FemSystem& system, double mass_weight, const SparseMatrix& stiffness,
                                double stiffness_weight, SparseMatrix& out) {
  combine_rows(system, mass_weight, stiffness, stiffness_weight, out, nullptr, nullptr, nullptr);
}

void combine_mass_and_stiffness(const FemSystem& system, double mass_weight, const SparseMatrix& stiffness,
                                double stiffness_weight, SparseMatrix& out, const Eigen::VectorXd& v,
                                Eigen::VectorXd& stiffness_times_v, WorkerTeam* team) {
  const int rows = system.assembler().pattern().num_dofs();
  if (v.size() != rows)
    throw std::invalid_argument("combine_mass_and_stiffness: v has " + std::to_string(v.size()) +
                                " entries, the system " + std::to_string(rows) + " dofs");
  stiffness_times_v.resize(rows);
  combine_rows(system, mass_weight, stiffness, stiffness_weight, out, v.data(), stiffness_times_v.data(), team);
}

void impose_dirichlet(const StiffnessPattern& pattern, std::span<const int> dofs,
                      const Eigen::VectorXd& values, SparseMatrix& a, Eigen::VectorXd& rhs) {
  if (dofs.empty()) return;
  std::vector<char> constrained(static_cast<std::size_t>(pattern.num_dofs()), 0);
  for (int dof : dofs) constrained[static_cast<std::size_t>(dof)] = 1;
  double* entries = a.valuePtr();
  const auto& rows = pattern.row_offsets();
  const auto& columns = pattern.column_indices();
  for (int c : dofs) {
    const double value = values(c);
    const int diagonal = pattern.diagonal_entry(c);
    for (int e = rows[static_cast<std::size_t>(c)]; e < rows[static_cast<std::size_t>(c) + 1]; ++e) {
      if (e == diagonal) continue;
      const int r = columns[static_cast<std::size_t>(e)];
      if (!constrained[static_cast<std::size_t>(r)]) rhs(r) -= entries[e] * value;  // A_rc = A_cr
      entries[e] = 0.0;
      entries[pattern.transposed_entry(e)] = 0.0;
    }
    if (entries[diagonal] == 0.0) entries[diagonal] = 1.0;
    rhs(c) = entries[diagonal] * value;
  }
}

void pin_isolated_dofs(const StiffnessPattern& pattern, SparseMatrix& a, Eigen::VectorXd& rhs) {
  double* entries = a.valuePtr();
  for (int dof = 0; dof < pattern.num_dofs(); ++dof) {
    const int diagonal = pattern.diagonal_entry(dof);
    if (entries[diagonal] == 0.0) {
      entries[diagonal] = 1.0;
      rhs(dof) = 0.0;
    }
  }
}

}  // namespace softcut::fem::detail
