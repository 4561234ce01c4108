#pragma once
// A SpatialGrid that follows moving nodes (the deformed configuration changes every time step)
// without a rebuild per step: every tet's box is fitted around *reference* positions of its nodes
// and inflated by a margin, and a node's reference is renewed only when the node has moved more
// than the margin from it. Then
//     |current - reference|_inf <= margin for every node
//  => every tet at its current positions lies inside its stored (inflated) box,
// so queries never miss a tet. A step costs a scan of the node positions (a comparison each) plus
// a refit of the tets around the nodes that moved far; under a slowly deforming body that is a
// small part of the mesh.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <span>
#include <vector>

#include "softcut/cutting/spatial_grid.h"
#include "softcut/fem/tet_mesh.h"

namespace softcut::cutting {

class TrackingGrid {
 public:
  // A grid over every live tet of `mesh` at `positions` (one per node), cells of the mean edge
  // length, boxes inflated by margin_fraction times the cell size. Throws std::invalid_argument
  // for a position count other than mesh.num_nodes() or a margin_fraction outside (0, 1].
  TrackingGrid(const fem::TetMesh& mesh, std::span<const fem::Vec3> positions,
               double margin_fraction = 0.25);

  // Takes the new positions of all nodes (positions.size() == mesh.num_nodes(), the same nodes
  // as known so far) and refits the tets around nodes that moved beyond the margin. Returns the
  // number of distinct tets refitted (all of them when more than a third of the nodes moved
  // far: the grid is then rebuilt, which is cheaper). Throws std::invalid_argument for a wrong count.
  std::size_t follow(const fem::TetMesh& mesh, std::span<const fem::Vec3> positions);

  // A node just created by the cutter (id = the next one), at its current position.
  void add_node(const fem::Vec3& current);
  // One node moved (a temporary front node): refits its tets if it moved beyond the margin.
  void move_node(const fem::TetMesh& mesh, fem::NodeId node, const fem::Vec3& current);

  void insert(fem::TetId tet, const fem::TetNodes& nodes);
  void remove(fem::TetId tet) { grid_.remove(tet); }
  std::vector<fem::TetId> query(const Eigen::AlignedBox3d& box) const { return grid_.query(box); }

  std::span<const fem::Vec3> positions() const { return current_; }
  const SpatialGrid& grid() const { return grid_; }
  double margin() const { return margin_; }

 private:
  Eigen::AlignedBox3d fitted_box(const fem::TetNodes& nodes) const;
  void refit(const fem::TetMesh& mesh, fem::TetId tet);

  SpatialGrid grid_;
  double margin_;
  std::vector<fem::Vec3> current_;
  std::vector<fem::Vec3> reference_;
};

}  // namespace softcut::cutting
