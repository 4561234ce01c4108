#include "softcut/cutting/spatial_grid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace softcut::cutting {

SpatialGrid::SpatialGrid(double cell_size) : cell_size_(cell_size) {
  if (!std::isfinite(cell_size) || cell_size <= 0)
    throw std::invalid_argument("SpatialGrid: cell_size " + std::to_string(cell_size) +
                                " must be finite and positive");
}

SpatialGrid SpatialGrid::over_mesh(const fem::TetMesh& mesh, std::span<const fem::Vec3> positions) {
  SpatialGrid grid(mean_edge_length(mesh, positions));
  mesh.for_each_tet(
      [&](fem::TetId id, const fem::TetNodes& tet) { grid.insert(id, tet_box(tet, positions)); });
  return grid;
}

double SpatialGrid::mean_edge_length(const fem::TetMesh& mesh,
                                     std::span<const fem::Vec3> positions) {
  if (positions.size() < mesh.num_nodes())
    throw std::invalid_argument("SpatialGrid: " + std::to_string(positions.size()) +
                                " positions for " + std::to_string(mesh.num_nodes()) + " nodes");
  double length = 0;
  std::size_t edges = 0;
  mesh.for_each_tet([&](fem::TetId, const fem::TetNodes& tet) {
    for (int e = 0; e < 6; ++e) {
      const auto& ends = fem::kLocalEdgeVertices[static_cast<std::size_t>(e)];
      length += (positions[static_cast<std::size_t>(tet[static_cast<std::size_t>(ends[0])])] -
                 positions[static_cast<std::size_t>(tet[static_cast<std::size_t>(ends[1])])])
                    .norm();
      ++edges;
    }
  });
  return edges > 0 && length > 0 ? length / static_cast<double>(edges) : 1.0;
}

Eigen::AlignedBox3d SpatialGrid::tet_box(const fem::TetNodes& tet,
                                         std::span<const fem::Vec3> positions) {
  Eigen::AlignedBox3d box;
  box.setEmpty();
  for (fem::NodeId n : tet) box.extend(positions[static_cast<std::size_t>(n)]);
  return box;
}

std::array<std::int64_t, 3> SpatialGrid::cell_of(const fem::Vec3& x) const {
  return {static_cast<std::int64_t>(std::floor(x.x() / cell_size_)),
          static_cast<std::int64_t>(std::floor(x.y() / cell_size_)),
          static_cast<std::int64_t>(std::floor(x.z() / cell_size_))};
}

SpatialGrid::CellKey SpatialGrid::key(std::int64_t i, std::int64_t j, std::int64_t k) {
  // 21 bits per axis (two's complement, wrapped): distinct for |index| < 2^20 cells per axis;
  // beyond, distinct cells may share a bucket, which costs time, never correctness (query
  // filters by box).
  constexpr std::int64_t mask = (std::int64_t{1} << 21) - 1;
  return ((i & mask) << 42) | ((j & mask) << 21) | (k & mask);
}

template <class Visit>
void SpatialGrid::for_each_cell(const Eigen::AlignedBox3d& box, Visit&& visit) const {
  const auto low = cell_of(box.min());
  const auto high = cell_of(box.max());
  for (std::int64_t i = low[0]; i <= high[0]; ++i)
    for (std::int64_t j = low[1]; j <= high[1]; ++j)
      for (std::int64_t k = low[2]; k <= high[2]; ++k) visit(key(i, j, k));
}

void SpatialGrid::insert(fem::TetId tet, const Eigen::AlignedBox3d& box) {
  if (box.isEmpty() || !box.min().allFinite() || !box.max().allFinite())
    throw std::invalid_argument("SpatialGrid::insert: tet " + std::to_string(tet) +
                                " has an empty or non-finite box");
  if (!boxes_.emplace(tet, box).second)
    throw std::invalid_argument("SpatialGrid::insert: tet " + std::to_string(tet) +
                                " is already in the grid");
  for_each_cell(box, [&](CellKey cell) { cells_[cell].push_back(tet); });
}

void SpatialGrid::remove(fem::TetId tet) {
  const auto found = boxes_.find(tet);
  if (found == boxes_.end())
    throw std::invalid_argument("SpatialGrid::remove: tet " + std::to_string(tet) +
                                " is not in the grid");
  for_each_cell(found->second, [&](CellKey cell) {
    auto bucket = cells_.find(cell);
    auto& tets = bucket->second;
    // Searched from the back: the tets a cutter removes are mostly the temporary sub-tets it
    // inserted a step or two before, while a cell along a cut fills with the finished ones. Order
    // within a cell is free (query sorts what it finds): swap with the last and pop.
    *std::find(tets.rbegin(), tets.rend(), tet) = tets.back();
    tets.pop_back();
    if (tets.empty()) cells_.erase(bucket);
  });
  boxes_.erase(found);
}

std::vector<fem::TetId> SpatialGrid::query(const Eigen::AlignedBox3d& box) const {
  std::vector<fem::TetId> found;
  if (box.isEmpty()) return found;
  const auto low = cell_of(box.min());
  const auto high = cell_of(box.max());
  double cells_in_box = 1;
  for (std::size_t axis = 0; axis < 3; ++axis)
    cells_in_box *= static_cast<double>(high[axis] - low[axis] + 1);
  auto collect = [&](const std::vector<fem::TetId>& tets) {
    for (fem::TetId tet : tets)
      if (boxes_.at(tet).intersects(box)) found.push_back(tet);
  };
  if (cells_in_box > static_cast<double>(cells_.size())) {
    // A box larger than the occupied grid: visit the occupied cells instead of the box's.
    for (const auto& [cell, tets] : cells_) collect(tets);
  } else {
    for_each_cell(box, [&](CellKey cell) {
      if (const auto bucket = cells_.find(cell); bucket != cells_.end()) collect(bucket->second);
    });
  }
  std::sort(found.begin(), found.end());
  found.erase(std::unique(found.begin(), found.end()), found.end());
  return found;
}

}  // namespace softcut::cutting
