#include "softcut/cutting/snapped_cut_pattern.h"

#include <algorithm>
#include <stdexcept>
#include <tuple>

namespace softcut::cutting {
namespace {

// A node of the cut tet while the pieces are built: local vertex v (0..3) or the point on local
// edge e (4 + e).
using Slot = int;

int edge_index(int a, int b) {
  for (int e = 0; e < 6; ++e) {
    const auto [x, y] = fem::kLocalEdgeVertices[static_cast<std::size_t>(e)];
    if ((x == a && y == b) || (x == b && y == a)) return e;
  }
  throw std::logic_error("snapped_cut_pattern: no edge between equal vertices");
}

}  // namespace

SnappedCutPattern snapped_cut_pattern(const fem::TetNodes& tet, const std::array<int, 4>& side,
                                      std::span<const fem::Vec3, 10> positions) {
  for (int s : side)
    if (s < -1 || s > 1) throw std::invalid_argument("snapped_cut_pattern: a side is not -1, 0 or 1");
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      if (tet[static_cast<std::size_t>(i)] == tet[static_cast<std::size_t>(j)])
        throw std::invalid_argument("snapped_cut_pattern: repeated node ids");
  const auto side_of = [&](int v) { return side[static_cast<std::size_t>(v)]; };
  const bool has_above = std::count(side.begin(), side.end(), 1) > 0;
  const bool has_below = std::count(side.begin(), side.end(), -1) > 0;
  if (!has_above && !has_below)
    throw std::invalid_argument("snapped_cut_pattern: every vertex is on the cut");

  // Rank: vertices by global id, then edge points by edge key.
  const auto rank = [&](Slot slot) {
    if (slot < 4) return std::tuple{0, tet[static_cast<std::size_t>(slot)], fem::kInvalidNode};
    const fem::EdgeKey key = fem::edge_key_of(tet, slot - 4);
    return std::tuple{1, key.nodes[0], key.nodes[1]};
  };
  const auto lowest = [&](const std::vector<Slot>& slots) {
    return *std::min_element(slots.begin(), slots.end(),
                             [&](Slot x, Slot y) { return rank(x) < rank(y); });
  };
  const auto position = [&](Slot slot) -> const fem::Vec3& {
    return positions[static_cast<std::size_t>(slot)];
  };

  SnappedCutPattern pattern;
  for (const int s : {1, -1}) {
    // A representative vertex of this side names the copies of vertices on the cut.
    int representative = -1;
    for (int v = 0; v < 4; ++v)
      if (side_of(v) == s) representative = v;
    if (representative < 0) continue;  // flat side: no tet
    const bool whole = s == 1 ? !has_below : !has_above;
    const auto node_of = [&](Slot slot) {
      if (slot >= 4) {
        const auto [a, b] = fem::kLocalEdgeVertices[static_cast<std::size_t>(slot - 4)];
        return side_of(a) == s ? SnappedNode{SnappedNodeKind::edge_point, a, b}
                               : SnappedNode{SnappedNodeKind::edge_point, b, a};
      }
      if (side_of(slot) == 0) return SnappedNode{SnappedNodeKind::vertex_on_cut, slot, representative};
      return SnappedNode{SnappedNodeKind::vertex, slot, -1};
    };
    if (whole) {
      pattern.tets.push_back({node_of(0), node_of(1), node_of(2), node_of(3)});
      continue;
    }
    // The piece's faces: each tet face's part on this side, and the crack polygon.
    std::vector<std::vector<Slot>> faces;
    std::vector<Slot> piece_slots;
    for (int f = 0; f < 4; ++f) {
      const auto& corners = fem::kLocalFaceVertices[static_cast<std::size_t>(f)];
      std::vector<Slot> polygon;
      for (int k = 0; k < 3; ++k) {
        const int u = corners[static_cast<std::size_t>(k)];
        const int w = corners[static_cast<std::size_t>((k + 1) % 3)];
        if (side_of(u) == s || side_of(u) == 0) polygon.push_back(u);
        if (side_of(u) * side_of(w) < 0) polygon.push_back(4 + edge_index(u, w));
      }
      if (polygon.size() >= 3) faces.push_back(polygon);
      for (Slot slot : polygon)
        if (std::find(piece_slots.begin(), piece_slots.end(), slot) == piece_slots.end())
          piece_slots.push_back(slot);
    }
    // The crack polygon: the vertices on the cut and the edge points, in the cyclic order given
    // by the segments the cut draws on the tet faces (two cut nodes per face it crosses).
    std::vector<Slot> crack_nodes;
    for (int v = 0; v < 4; ++v)
      if (side_of(v) == 0) crack_nodes.push_back(v);
    for (int e = 0; e < 6; ++e) {
      const auto [a, b] = fem::kLocalEdgeVertices[static_cast<std::size_t>(e)];
      if (side_of(a) * side_of(b) < 0) crack_nodes.push_back(4 + e);
    }
    std::vector<std::pair<Slot, Slot>> segments;
    for (int f = 0; f < 4; ++f) {
      const auto& corners = fem::kLocalFaceVertices[static_cast<std::size_t>(f)];
      std::vector<Slot> on_face;
      for (int k = 0; k < 3; ++k) {
        const int u = corners[static_cast<std::size_t>(k)];
        const int w = corners[static_cast<std::size_t>((k + 1) % 3)];
        if (side_of(u) == 0) on_face.push_back(u);
        if (side_of(u) * side_of(w) < 0) on_face.push_back(4 + edge_index(u, w));
      }
      // An edge joining two vertices on the cut lies on two faces: one segment.
      if (on_face.size() == 2) {
        const std::pair<Slot, Slot> segment{std::min(on_face[0], on_face[1]),
                                            std::max(on_face[0], on_face[1])};
        if (std::find(segments.begin(), segments.end(), segment) == segments.end())
          segments.push_back(segment);
      }
    }
    if (crack_nodes.size() >= 3) {
      std::vector<Slot> cycle{segments.front().first, segments.front().second};
      std::vector<bool> used(segments.size(), false);
      used[0] = true;
      while (cycle.size() < crack_nodes.size()) {
        bool extended = false;
        for (std::size_t k = 0; k < segments.size() && !extended; ++k) {
          if (used[k]) continue;
          const auto [x, y] = segments[k];
          if (x == cycle.back() || y == cycle.back()) {
            cycle.push_back(x == cycle.back() ? y : x);
            used[k] = true;
            extended = true;
          }
        }
        if (!extended) throw std::logic_error("snapped_cut_pattern: the cut is not one polygon");
      }
      // A tet face lying on the cut is already a face of the piece.
      std::vector<Slot> sorted_cycle = cycle;
      std::sort(sorted_cycle.begin(), sorted_cycle.end());
      const bool duplicate = std::any_of(faces.begin(), faces.end(), [&](std::vector<Slot> face) {
        std::sort(face.begin(), face.end());
        return face == sorted_cycle;
      });
      if (!duplicate) faces.push_back(cycle);
    }
    // Pulling from the lowest node of the piece, each face fanned from its own lowest node.
    const Slot apex = lowest(piece_slots);
    for (const std::vector<Slot>& face : faces) {
      if (std::find(face.begin(), face.end(), apex) != face.end()) continue;
      const auto start = std::find(face.begin(), face.end(), lowest(face));
      std::vector<Slot> fan(start, face.end());
      fan.insert(fan.end(), face.begin(), start);
      for (std::size_t k = 1; k + 1 < fan.size(); ++k) {
        std::array<Slot, 4> t{apex, fan[0], fan[k], fan[k + 1]};
        const double volume = (position(t[1]) - position(t[0]))
                                  .cross(position(t[2]) - position(t[0]))
                                  .dot(position(t[3]) - position(t[0]));
        if (volume < 0) std::swap(t[2], t[3]);
        pattern.tets.push_back({node_of(t[0]), node_of(t[1]), node_of(t[2]), node_of(t[3])});
      }
    }
  }
  return pattern;
}

}  // namespace softcut::cutting
