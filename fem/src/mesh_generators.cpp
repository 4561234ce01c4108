#include "softcut/fem/mesh_generators.h"

#include <stdexcept>
#include <string>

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

  TetMesh mesh;
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i)
        mesh.add_node(spec.min_corner + Vec3(extent.x() * i / nx, extent.y() * j / ny,
                                             extent.z() * k / nz));
  // Captured by value: clang before 16 cannot capture structured bindings.
  auto node_id = [nx = nx, ny = ny](int i, int j, int k) { return static_cast<NodeId>(i + (nx + 1) * (j + (ny + 1) * k)); };

  // Freudenthal (Kuhn) split: one tet per axis order (a, b, c), walking the cube from corner 000
  // to 111 along e_a, then e_b, then e_c. Odd axis orders give negative volume and get two
  // vertices swapped.
  constexpr int kAxisOrders[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}, {1, 0, 2}};
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (int order = 0; order < 6; ++order) {
          std::array<int, 3> corner{i, j, k};
          TetNodes tet;
          tet[0] = node_id(corner[0], corner[1], corner[2]);
          for (int step = 0; step < 3; ++step) {
            ++corner[static_cast<std::size_t>(kAxisOrders[order][step])];
            tet[static_cast<std::size_t>(step + 1)] = node_id(corner[0], corner[1], corner[2]);
          }
          if (order >= 3) std::swap(tet[1], tet[2]);
          mesh.add_tet(tet);
        }
  return mesh;
}

TetMesh make_beam_mesh(int cells_across) {
  if (cells_across < 1)
    throw std::invalid_argument("make_beam_mesh: cells_across must be >= 1 (got " +
                                std::to_string(cells_across) + ")");
  return make_box_mesh({Vec3(0.0, 0.0, 0.0), Vec3(10.0, 1.0, 1.0),
                        {10 * cells_across, cells_across, cells_across}});
}

}  // namespace softcut::fem
