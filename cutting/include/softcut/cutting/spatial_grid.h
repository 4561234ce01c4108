#pragma once
// A uniform grid over tet bounding boxes: the candidate tets of a query box without a scan of
// every tet (DESIGN.md). A tet is registered in every cell its box overlaps; cells live in a hash
// map, so memory follows the occupied cells, not the box of the whole mesh. Tets are inserted and
// removed one at a time, so a cut updates the grid locally.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <span>
#include <unordered_map>
#include <vector>

#include "softcut/fem/tet_mesh.h"

namespace softcut::cutting {

class SpatialGrid {
 public:
  // Throws std::invalid_argument unless cell_size is finite and > 0.
  explicit SpatialGrid(double cell_size);

  // A grid over every live tet of `mesh` at `positions` (per node; e.g. rest or current), with a
  // cell size of the mean edge length (a tet then overlaps a handful of cells).
  static SpatialGrid over_mesh(const fem::TetMesh& mesh, std::span<const fem::Vec3> positions);

  // Throws std::invalid_argument for a tet already present or a non-finite box.
  void insert(fem::TetId tet, const Eigen::AlignedBox3d& box);
  // Throws std::invalid_argument for a tet not present.
  void remove(fem::TetId tet);
  bool contains(fem::TetId tet) const { return boxes_.count(tet) != 0; }
  std::size_t size() const { return boxes_.size(); }
  double cell_size() const { return cell_size_; }

  // Tets whose box overlaps `box`, each once, in increasing id order.
  std::vector<fem::TetId> query(const Eigen::AlignedBox3d& box) const;

  // The mean length of the live tets' edges at `positions` (1 for an empty mesh): the cell size
  // of over_mesh. Throws std::invalid_argument for fewer positions than nodes.
  static double mean_edge_length(const fem::TetMesh& mesh, std::span<const fem::Vec3> positions);

  static Eigen::AlignedBox3d tet_box(const fem::TetNodes& tet,
                                     std::span<const fem::Vec3> positions);

 private:
  using CellKey = std::int64_t;
  std::array<std::int64_t, 3> cell_of(const fem::Vec3& x) const;
  static CellKey key(std::int64_t i, std::int64_t j, std::int64_t k);
  template <class Visit>
  void for_each_cell(const Eigen::AlignedBox3d& box, Visit&& visit) const;

  double cell_size_;
  std::unordered_map<CellKey, std::vector<fem::TetId>> cells_;
  std::unordered_map<fem::TetId, Eigen::AlignedBox3d> boxes_;
};

}  // namespace softcut::cutting
