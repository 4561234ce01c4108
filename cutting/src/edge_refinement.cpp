#include "softcut/cutting/edge_refinement.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace softcut::cutting {

std::vector<fem::TetNodes> refine_at_edge_points(const fem::TetNodes& tet,
                                                 std::span<const EdgeSplit> splits) {
  return refine_at_points(tet, {}, splits);
}

std::vector<fem::TetNodes> refine_at_points(const fem::TetNodes& tet,
                                            std::span<const FaceSplit> face_splits,
                                            std::span<const EdgeSplit> splits) {
  for (const FaceSplit& split : face_splits)
    for (fem::NodeId n : split.face.nodes)
      if (std::count(tet.begin(), tet.end(), n) != 1)
        throw std::invalid_argument("refine_at_points: a split face is not a face of the tet");
  std::vector<EdgeSplit> order(splits.begin(), splits.end());
  for (const EdgeSplit& split : order) {
    const auto [a, b] = split.edge.nodes;
    if (a == b || std::count(tet.begin(), tet.end(), a) != 1 ||
        std::count(tet.begin(), tet.end(), b) != 1)
      throw std::invalid_argument("refine_at_edge_points: {" + std::to_string(a) + ", " +
                                  std::to_string(b) + "} is not an edge of the tet");
  }
  // Largest (higher id, lower id) first: the face rule of the header.
  const auto rank = [](const fem::EdgeKey& edge) {
    const auto [a, b] = edge.nodes;
    return std::pair{std::max(a, b), std::min(a, b)};
  };
  std::sort(order.begin(), order.end(),
            [&](const EdgeSplit& x, const EdgeSplit& y) { return rank(x.edge) > rank(y.edge); });
  for (std::size_t k = 1; k < order.size(); ++k)
    if (rank(order[k].edge) == rank(order[k - 1].edge))
      throw std::invalid_argument("refine_at_edge_points: an edge is split twice");

  std::vector<fem::TetNodes> pieces{tet};
  for (const FaceSplit& split : face_splits) {
    std::vector<fem::TetNodes> next;
    for (const fem::TetNodes& piece : pieces) {
      const bool holds = std::all_of(split.face.nodes.begin(), split.face.nodes.end(), [&](fem::NodeId n) {
        return std::count(piece.begin(), piece.end(), n) == 1;
      });
      if (!holds) {
        next.push_back(piece);
        continue;
      }
      // Each face corner replaced by the face point in turn: three pieces, same orientation.
      for (fem::NodeId corner : split.face.nodes) {
        fem::TetNodes part = piece;
        *std::find(part.begin(), part.end(), corner) = split.point;
        next.push_back(part);
      }
    }
    pieces.swap(next);
  }
  for (const EdgeSplit& split : order) {
    const auto [a, b] = split.edge.nodes;
    std::vector<fem::TetNodes> next;
    for (const fem::TetNodes& piece : pieces) {
      const auto ia = std::find(piece.begin(), piece.end(), a);
      const auto ib = std::find(piece.begin(), piece.end(), b);
      if (ia == piece.end() || ib == piece.end()) {
        next.push_back(piece);
        continue;
      }
      // (.., a, .., b, ..) -> (.., p, .., b, ..) and (.., a, .., p, ..): same orientation.
      fem::TetNodes on_b_side = piece;
      on_b_side[static_cast<std::size_t>(ia - piece.begin())] = split.point;
      fem::TetNodes on_a_side = piece;
      on_a_side[static_cast<std::size_t>(ib - piece.begin())] = split.point;
      next.push_back(on_a_side);
      next.push_back(on_b_side);
    }
    pieces.swap(next);
  }
  return pieces;
}

}  // namespace softcut::cutting
