#include "softcut/cutting/incision.h"

#include <algorithm>
#include <deque>

namespace softcut::cutting {

std::vector<int> surface_depth(const fem::TetMesh& mesh, int cap) {
  std::vector<int> depth(mesh.num_nodes(), cap);
  const std::vector<bool> surface = mesh.surface_node_flags();
  std::deque<fem::NodeId> queue;
  for (std::size_t n = 0; n < surface.size(); ++n)
    if (surface[n]) {
      depth[n] = 0;
      queue.push_back(static_cast<fem::NodeId>(n));
    }
  while (!queue.empty()) {
    const fem::NodeId n = queue.front();
    queue.pop_front();
    const int next = depth[static_cast<std::size_t>(n)] + 1;
    if (next >= cap) continue;
    for (fem::TetId t : mesh.tets_of_node(n))
      for (fem::NodeId m : mesh.tet(t))
        if (depth[static_cast<std::size_t>(m)] > next) {
          depth[static_cast<std::size_t>(m)] = next;
          queue.push_back(m);
        }
  }
  return depth;
}

int depth_of(const IncisionPoint& point, std::span<const int> depth) {
  int d = -1;
  for (fem::NodeId n : point.on) {
    if (n == fem::kInvalidNode) continue;
    const int nd = static_cast<std::size_t>(n) < depth.size() ? depth[static_cast<std::size_t>(n)] : 0;
    d = d < 0 ? nd : std::min(d, nd);
  }
  return std::max(d, 0);
}

}  // namespace softcut::cutting
