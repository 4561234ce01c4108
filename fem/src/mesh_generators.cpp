#include "softcut/fem/mesh_generators.h"

#include <stdexcept>
#include <string>
#include <utility>

namespace softcut::fem {

TetMesh make_box_mesh(const BoxMeshSpec& spec) {
  const auto [nx, ny, nz] = spec.cells;
  if (nx < 1 || ny < 1 || nz < 1)
    throw std::invalid_argument("make_box_mesh: cells must be >= 1 in each direction (got " +
                                std::to_string(nx) + " x " + std::to_string(ny) + " x " +
                                std::to_string(nz) + ")");
  const Vec3 extent = spec.max_corner - spec.min_corner;
  if (!(extent.minCoeff() > 0.0) || !extent.allFinite())
    throw std::invalid_argument("make_box_mesh: max_corner must exceed min_corner in x, y and z");

  // Axes from the fastest varying id to the slowest.
  std::array<int, 3> axes{0, 1, 2};
  if (spec.numbering == BoxNumbering::longest_axis_slowest) {
    // The longest extent, ties to the first axis: the axis the threaded assembly cuts its slabs
    // along (CorotationalAssembler::partition, Eigen's maxCoeff).
    Eigen::Index longest_index = 0;
    extent.maxCoeff(&longest_index);
    const int longest = static_cast<int>(longest_index);
    int next = 0;
    for (int axis = 0; axis < 3; ++axis)
      if (axis != longest) axes[static_cast<std::size_t>(next++)] = axis;
    axes[2] = longest;
  }
  const std::array<int, 3>& cells = spec.cells;
  const auto cells_along = [&](int rank) { return cells[static_cast<std::size_t>(axes[static_cast<std::size_t>(rank)])]; };
  const auto node_id = [&](const std::array<int, 3>& corner) {
    const auto along = [&](int rank) { return corner[static_cast<std::size_t>(axes[static_cast<std::size_t>(rank)])]; };
    return static_cast<NodeId>(along(0) + (cells_along(0) + 1) * (along(1) + (cells_along(1) + 1) * along(2)));
  };
  // Visits the grid points (or cubes) with `extra` = 1 (0) more per axis, in id order.
  const auto for_each_in_id_order = [&](int extra, auto&& visit) {
    std::array<int, 3> at{};
    int& fast = at[static_cast<std::size_t>(axes[0])];
    int& middle = at[static_cast<std::size_t>(axes[1])];
    int& slow = at[static_cast<std::size_t>(axes[2])];
    for (slow = 0; slow < cells_along(2) + extra; ++slow)
      for (middle = 0; middle < cells_along(1) + extra; ++middle)
        for (fast = 0; fast < cells_along(0) + extra; ++fast) visit(at);
  };

  // Through `cells`, not the structured bindings: clang before 16 cannot capture those.
  TetMesh mesh;
  for_each_in_id_order(1, [&](const std::array<int, 3>& at) {
    mesh.add_node(spec.min_corner + Vec3(extent.x() * at[0] / cells[0], extent.y() * at[1] / cells[1],
                                         extent.z() * at[2] / cells[2]));
  });

  // Freudenthal (Kuhn) split: one tet per axis order (a, b, c), walking the cube from corner 000
  // to 111 along e_a, then e_b, then e_c. Odd axis orders give negative volume and get two
  // vertices swapped.
  constexpr int kAxisOrders[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}, {1, 0, 2}};
  for_each_in_id_order(0, [&](const std::array<int, 3>& cube) {
    for (int order = 0; order < 6; ++order) {
      std::array<int, 3> corner = cube;
      TetNodes tet;
      tet[0] = node_id(corner);
      for (int step = 0; step < 3; ++step) {
        ++corner[static_cast<std::size_t>(kAxisOrders[order][step])];
        tet[static_cast<std::size_t>(step + 1)] = node_id(corner);
      }
      if (order >= 3) std::swap(tet[1], tet[2]);
      mesh.add_tet(tet);
    }
  });
  return mesh;
}

TetMesh make_beam_mesh(int cells_across) {
  if (cells_across < 1)
    throw std::invalid_argument("make_beam_mesh: cells_across must be >= 1 (got " +
                                std::to_string(cells_across) + ")");
  return make_box_mesh({.min_corner = Vec3(0.0, 0.0, 0.0),
                        .max_corner = Vec3(10.0, 1.0, 1.0),
                        .cells = {10 * cells_across, cells_across, cells_across},
                        .numbering = BoxNumbering::longest_axis_slowest});
}

}  // namespace softcut::fem
