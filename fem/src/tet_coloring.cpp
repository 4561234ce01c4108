#include "softcut/fem/tet_coloring.h"

#include <algorithm>

namespace softcut::fem {

TetColoring color_tets(const TetMesh& mesh) {
  TetColoring coloring;
  coloring.color_of_tet.assign(mesh.tet_slot_count(), -1);
  std::vector<char> taken;
  mesh.for_each_tet([&](TetId tet, const TetNodes& nodes) {
    std::fill(taken.begin(), taken.end(), 0);
    for (NodeId node : nodes)
      for (TetId other : mesh.tets_of_node(node)) {
        const int color = coloring.color_of_tet[static_cast<std::size_t>(other)];
        if (color >= 0) taken[static_cast<std::size_t>(color)] = 1;
      }
    const auto free_color = std::find(taken.begin(), taken.end(), 0) - taken.begin();
    const auto color = static_cast<std::size_t>(free_color);
    if (color == taken.size()) {
      taken.push_back(0);
      coloring.tets_of_color.emplace_back();
    }
    coloring.color_of_tet[static_cast<std::size_t>(tet)] = static_cast<int>(color);
    coloring.tets_of_color[color].push_back(tet);
  });
  return coloring;
}

}  // namespace softcut::fem
