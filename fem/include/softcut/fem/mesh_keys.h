#pragma once
// Ids, local tet conventions and sorted edge/face keys shared by every module.
//
// Local numbering of a tet (n0, n1, n2, n3), positively oriented when
// det(p1 - p0, p2 - p0, p3 - p0) > 0 (VTK's convention):
//   edges  e0 = (0,1), e1 = (0,2), e2 = (0,3), e3 = (1,2), e4 = (1,3), e5 = (2,3)
//   face f is the face opposite local vertex f; kLocalFaceVertices lists it
//   counter-clockwise seen from outside, so its right-hand normal points out of the tet.

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <utility>

namespace softcut::fem {

using NodeId = std::int32_t;
using TetId = std::int32_t;

inline constexpr NodeId kInvalidNode = -1;
inline constexpr TetId kInvalidTet = -1;

using TetNodes = std::array<NodeId, 4>;

inline constexpr std::array<std::array<int, 2>, 6> kLocalEdgeVertices{{
    {0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}}};

inline constexpr std::array<std::array<int, 3>, 4> kLocalFaceVertices{{
    {1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}}};

// An undirected edge as its two node ids in increasing order.
struct EdgeKey {
  std::array<NodeId, 2> nodes;
  friend bool operator==(const EdgeKey&, const EdgeKey&) = default;
  friend auto operator<=>(const EdgeKey&, const EdgeKey&) = default;
};

// An unoriented triangle as its three node ids in increasing order.
struct FaceKey {
  std::array<NodeId, 3> nodes;
  friend bool operator==(const FaceKey&, const FaceKey&) = default;
  friend auto operator<=>(const FaceKey&, const FaceKey&) = default;
};

constexpr EdgeKey make_edge_key(NodeId a, NodeId b) {
  return a < b ? EdgeKey{{a, b}} : EdgeKey{{b, a}};
}

constexpr FaceKey make_face_key(NodeId a, NodeId b, NodeId c) {
  if (a > b) std::swap(a, b);
  if (b > c) std::swap(b, c);
  if (a > b) std::swap(a, b);
  return FaceKey{{a, b, c}};
}

// Edge key of local edge `local_edge` (0..5) of `tet`.
constexpr EdgeKey edge_key_of(const TetNodes& tet, int local_edge) {
  const auto& e = kLocalEdgeVertices[static_cast<std::size_t>(local_edge)];
  return make_edge_key(tet[static_cast<std::size_t>(e[0])], tet[static_cast<std::size_t>(e[1])]);
}

// The three nodes of local face `local_face` (0..3), ordered so the normal points outward.
constexpr std::array<NodeId, 3> oriented_face_of(const TetNodes& tet, int local_face) {
  const auto& f = kLocalFaceVertices[static_cast<std::size_t>(local_face)];
  return {tet[static_cast<std::size_t>(f[0])], tet[static_cast<std::size_t>(f[1])],
          tet[static_cast<std::size_t>(f[2])]};
}

constexpr FaceKey face_key_of(const TetNodes& tet, int local_face) {
  const auto f = oriented_face_of(tet, local_face);
  return make_face_key(f[0], f[1], f[2]);
}

struct EdgeKeyHash {
  std::size_t operator()(const EdgeKey& key) const noexcept {
    const auto a = static_cast<std::uint64_t>(static_cast<std::uint32_t>(key.nodes[0]));
    const auto b = static_cast<std::uint64_t>(static_cast<std::uint32_t>(key.nodes[1]));
    return std::hash<std::uint64_t>{}((a << 32) ^ b);
  }
};

struct FaceKeyHash {
  std::size_t operator()(const FaceKey& key) const noexcept {
    // 64-bit mix (splitmix64 finaliser) of the three ids.
    std::uint64_t h = 0x9e3779b97f4a7c15ULL;
    for (NodeId id : key.nodes) {
      h ^= static_cast<std::uint32_t>(id);
      h *= 0xbf58476d1ce4e5b9ULL;
      h ^= h >> 31;
    }
    return static_cast<std::size_t>(h);
  }
};

}  // namespace softcut::fem
