#include "softcut/fem/tet_mesh.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace softcut::fem {

double signed_tet_volume(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3) {
  return (p1 - p0).dot((p2 - p0).cross(p3 - p0)) / 6.0;
}

// ---- Nodes ----

NodeId TetMesh::add_node(const Vec3& rest_position) {
  rest_positions_.push_back(rest_position);
  tets_of_node_.emplace_back();
  return static_cast<NodeId>(rest_positions_.size() - 1);
}

void TetMesh::check_node(NodeId node, const char* where) const {
  if (node < 0 || static_cast<std::size_t>(node) >= rest_positions_.size())
    throw std::invalid_argument(std::string(where) + ": node " + std::to_string(node) +
                                " does not exist (mesh has " +
                                std::to_string(rest_positions_.size()) + " nodes)");
}

const Vec3& TetMesh::rest_position(NodeId node) const {
  check_node(node, "TetMesh::rest_position");
  return rest_positions_[static_cast<std::size_t>(node)];
}

void TetMesh::set_rest_position(NodeId node, const Vec3& rest_position) {
  check_node(node, "TetMesh::set_rest_position");
  rest_positions_[static_cast<std::size_t>(node)] = rest_position;
}

// ---- Tets ----

void TetMesh::check_live(TetId tet, const char* where) const {
  if (!is_live(tet))
    throw std::invalid_argument(std::string(where) + ": tet " + std::to_string(tet) +
                                " is not a live tet");
}

bool TetMesh::is_live(TetId tet) const {
  return tet >= 0 && static_cast<std::size_t>(tet) < tets_.size() &&
         live_[static_cast<std::size_t>(tet)] != 0;
}

const TetNodes& TetMesh::tet(TetId tet) const {
  check_live(tet, "TetMesh::tet");
  return tets_[static_cast<std::size_t>(tet)];
}

TetId TetMesh::add_tet(const TetNodes& nodes) {
  for (int i = 0; i < 4; ++i) {
    check_node(nodes[static_cast<std::size_t>(i)], "TetMesh::add_tet");
    for (int j = 0; j < i; ++j)
      if (nodes[static_cast<std::size_t>(i)] == nodes[static_cast<std::size_t>(j)])
        throw std::invalid_argument("TetMesh::add_tet: node " +
                                    std::to_string(nodes[static_cast<std::size_t>(i)]) +
                                    " appears twice in one tet");
  }
  TetId id;
  if (!free_slots_.empty()) {
    id = free_slots_.back();
    free_slots_.pop_back();
    tets_[static_cast<std::size_t>(id)] = nodes;
    live_[static_cast<std::size_t>(id)] = 1;
  } else {
    id = static_cast<TetId>(tets_.size());
    tets_.push_back(nodes);
    live_.push_back(1);
  }
  ++num_live_tets_;
  for (NodeId node : nodes) tets_of_node_[static_cast<std::size_t>(node)].push_back(id);
  for (int face = 0; face < 4; ++face) attach_face(face_key_of(nodes, face), id);
  return id;
}

void TetMesh::remove_tet(TetId tet) {
  check_live(tet, "TetMesh::remove_tet");
  const TetNodes nodes = tets_[static_cast<std::size_t>(tet)];
  for (int face = 0; face < 4; ++face) detach_face(face_key_of(nodes, face), tet);
  for (NodeId node : nodes) {
    auto& incident = tets_of_node_[static_cast<std::size_t>(node)];
    incident.erase(std::find(incident.begin(), incident.end(), tet));
  }
  live_[static_cast<std::size_t>(tet)] = 0;
  free_slots_.push_back(tet);
  --num_live_tets_;
}

std::vector<TetId> TetMesh::live_tets() const {
  std::vector<TetId> ids;
  ids.reserve(num_live_tets_);
  for_each_tet([&](TetId id, const TetNodes&) { ids.push_back(id); });
  return ids;
}

// ---- Face bookkeeping ----

void TetMesh::attach_face(const FaceKey& face, TetId tet) {
  FaceUse& use = face_uses_[face];
  for (TetId& slot : use.tets) {
    if (slot == kInvalidTet) {
      slot = tet;
      return;
    }
  }
  overfull_faces_.emplace(face, tet);
}

void TetMesh::detach_face(const FaceKey& face, TetId tet) {
  // An overflow entry is removed first, so the two in-map entries stay the oldest users.
  const auto [first, last] = overfull_faces_.equal_range(face);
  for (auto it = first; it != last; ++it) {
    if (it->second == tet) {
      overfull_faces_.erase(it);
      return;
    }
  }
  const auto found = face_uses_.find(face);
  if (found == face_uses_.end()) return;
  FaceUse& use = found->second;
  if (use.tets[0] == tet) {
    use.tets[0] = use.tets[1];
    use.tets[1] = kInvalidTet;
  } else if (use.tets[1] == tet) {
    use.tets[1] = kInvalidTet;
  }
  // Refill from the overflow so removing a tet from an overfull face keeps the count exact.
  if (use.tets[1] == kInvalidTet) {
    const auto extra = overfull_faces_.find(face);
    if (extra != overfull_faces_.end()) {
      use.tets[use.tets[0] == kInvalidTet ? 0 : 1] = extra->second;
      overfull_faces_.erase(extra);
    }
  }
  if (use.tets[0] == kInvalidTet) face_uses_.erase(found);
}

// ---- Adjacency queries ----

std::span<const TetId> TetMesh::tets_of_node(NodeId node) const {
  check_node(node, "TetMesh::tets_of_node");
  return tets_of_node_[static_cast<std::size_t>(node)];
}

std::vector<TetId> TetMesh::tets_of_face(const FaceKey& face) const {
  std::vector<TetId> result;
  if (const auto found = face_uses_.find(face); found != face_uses_.end())
    for (TetId t : found->second.tets)
      if (t != kInvalidTet) result.push_back(t);
  const auto [first, last] = overfull_faces_.equal_range(face);
  for (auto it = first; it != last; ++it) result.push_back(it->second);
  return result;
}

std::vector<TetId> TetMesh::tets_of_edge(const EdgeKey& edge) const {
  std::vector<TetId> result;
  for (TetId t : tets_of_node(edge.nodes[0])) {
    const TetNodes& nodes = tets_[static_cast<std::size_t>(t)];
    if (std::find(nodes.begin(), nodes.end(), edge.nodes[1]) != nodes.end()) result.push_back(t);
  }
  return result;
}

TetId TetMesh::neighbor_across_face(TetId tet, int local_face) const {
  check_live(tet, "TetMesh::neighbor_across_face");
  if (local_face < 0 || local_face > 3)
    throw std::invalid_argument("TetMesh::neighbor_across_face: local face " +
                                std::to_string(local_face) + " is not in 0..3");
  const FaceKey key = face_key_of(tets_[static_cast<std::size_t>(tet)], local_face);
  if (overfull_faces_.count(key) != 0) return kInvalidTet;
  const auto found = face_uses_.find(key);
  if (found == face_uses_.end()) return kInvalidTet;
  const auto& users = found->second.tets;
  return users[0] == tet ? users[1] : users[0];
}

bool TetMesh::is_boundary_face(TetId tet, int local_face) const {
  check_live(tet, "TetMesh::is_boundary_face");
  const FaceKey key = face_key_of(tets_[static_cast<std::size_t>(tet)], local_face);
  const auto found = face_uses_.find(key);
  return found != face_uses_.end() && found->second.tets[1] == kInvalidTet &&
         overfull_faces_.count(key) == 0;
}

std::vector<BoundaryFace> TetMesh::boundary_faces() const {
  std::vector<BoundaryFace> faces;
  for_each_tet([&](TetId id, const TetNodes& nodes) {
    for (int face = 0; face < 4; ++face)
      if (is_boundary_face(id, face)) faces.push_back({id, face, oriented_face_of(nodes, face)});
  });
  return faces;
}

std::size_t TetMesh::num_boundary_faces() const {
  std::size_t count = 0;
  for (const auto& [key, use] : face_uses_)
    if (use.tets[1] == kInvalidTet && overfull_faces_.count(key) == 0) ++count;
  return count;
}

// ---- Classifications ----

std::vector<bool> TetMesh::surface_node_flags() const {
  std::vector<bool> on_surface(num_nodes(), false);
  for (const auto& [key, use] : face_uses_)
    if (use.tets[1] == kInvalidTet && overfull_faces_.count(key) == 0)
      for (NodeId node : key.nodes) on_surface[static_cast<std::size_t>(node)] = true;
  return on_surface;
}

bool TetMesh::is_surface_node(NodeId node) const {
  // A node is on the surface iff one of its tets has a boundary face through it.
  for (TetId t : tets_of_node(node)) {
    const TetNodes& nodes = tets_[static_cast<std::size_t>(t)];
    for (int face = 0; face < 4; ++face) {
      if (nodes[static_cast<std::size_t>(face)] == node) continue;  // face opposite the node
      if (is_boundary_face(t, face)) return true;
    }
  }
  return false;
}

bool TetMesh::is_hull_tet(TetId tet) const {
  check_live(tet, "TetMesh::is_hull_tet");
  const TetNodes& nodes = tets_[static_cast<std::size_t>(tet)];
  return std::any_of(nodes.begin(), nodes.end(), [&](NodeId n) { return is_surface_node(n); });
}

std::vector<bool> TetMesh::hull_tet_flags() const {
  const std::vector<bool> on_surface = surface_node_flags();
  std::vector<bool> hull(tets_.size(), false);
  for_each_tet([&](TetId id, const TetNodes& nodes) {
    hull[static_cast<std::size_t>(id)] = std::any_of(
        nodes.begin(), nodes.end(), [&](NodeId n) { return on_surface[static_cast<std::size_t>(n)]; });
  });
  return hull;
}

TetMesh::Components TetMesh::connected_components() const {
  // Union-find over tet slots, joined across every shared face.
  std::vector<TetId> parent(tets_.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find_root = [&](TetId t) {
    while (parent[static_cast<std::size_t>(t)] != t) {
      parent[static_cast<std::size_t>(t)] =
          parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(t)])];
      t = parent[static_cast<std::size_t>(t)];
    }
    return t;
  };
  auto join = [&](TetId a, TetId b) {
    a = find_root(a);
    b = find_root(b);
    if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
  };
  for (const auto& [key, use] : face_uses_)
    if (use.tets[1] != kInvalidTet) join(use.tets[0], use.tets[1]);
  for (const auto& [key, extra] : overfull_faces_) join(face_uses_.at(key).tets[0], extra);

  Components components;
  components.label_of_tet.assign(tets_.size(), -1);
  std::vector<int> label_of_root(tets_.size(), -1);
  for_each_tet([&](TetId id, const TetNodes&) {
    int& label = label_of_root[static_cast<std::size_t>(find_root(id))];
    if (label < 0) label = components.count++;
    components.label_of_tet[static_cast<std::size_t>(id)] = label;
  });
  return components;
}

// ---- Geometry ----

double TetMesh::signed_volume(TetId tet) const {
  const TetNodes& n = this->tet(tet);
  return signed_tet_volume(rest_positions_[static_cast<std::size_t>(n[0])],
                           rest_positions_[static_cast<std::size_t>(n[1])],
                           rest_positions_[static_cast<std::size_t>(n[2])],
                           rest_positions_[static_cast<std::size_t>(n[3])]);
}

double TetMesh::total_volume() const {
  // Kahan-compensated: a through-cut test compares volumes to 1e-12 relative on 10^5 tets.
  double sum = 0.0, compensation = 0.0;
  for_each_tet([&](TetId id, const TetNodes&) {
    const double y = signed_volume(id) - compensation;
    const double t = sum + y;
    compensation = (t - sum) - y;
    sum = t;
  });
  return sum;
}

}  // namespace softcut::fem
