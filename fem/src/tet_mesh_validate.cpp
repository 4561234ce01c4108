// TetMesh::validate(): every invariant of DESIGN.md "The mesh", each violation named by its ids.

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <unordered_map>

#include "softcut/fem/tet_mesh.h"

namespace softcut::fem {

std::string to_string(MeshViolation::Kind kind) {
  using Kind = MeshViolation::Kind;
  switch (kind) {
    case Kind::non_finite_position: return "non_finite_position";
    case Kind::bad_node_reference: return "bad_node_reference";
    case Kind::repeated_node: return "repeated_node";
    case Kind::non_positive_volume: return "non_positive_volume";
    case Kind::overfull_face: return "overfull_face";
    case Kind::inconsistent_face_orientation: return "inconsistent_face_orientation";
    case Kind::open_boundary_edge: return "open_boundary_edge";
    case Kind::non_manifold_boundary_edge: return "non_manifold_boundary_edge";
    case Kind::non_manifold_boundary_vertex: return "non_manifold_boundary_vertex";
    case Kind::incidence_mismatch: return "incidence_mismatch";
  }
  return "unknown";
}

namespace {

template <class Ids>
std::string join_ids(const Ids& ids) {
  std::ostringstream out;
  bool first = true;
  for (auto id : ids) {
    out << (first ? "" : ",") << id;
    first = false;
  }
  return out.str();
}

// +1 if (a, b, c) is an even permutation of its sorted order, -1 if odd.
int orientation_parity(const std::array<NodeId, 3>& face) {
  int inversions = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j)
      if (face[static_cast<std::size_t>(i)] > face[static_cast<std::size_t>(j)]) ++inversions;
  return inversions % 2 == 0 ? 1 : -1;
}

std::uint64_t directed_edge_code(NodeId from, NodeId to) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(from)) << 32) |
         static_cast<std::uint32_t>(to);
}

}  // namespace

std::vector<MeshViolation> TetMesh::validate() const {
  using Kind = MeshViolation::Kind;
  std::vector<MeshViolation> violations;

  for (std::size_t node = 0; node < rest_positions_.size(); ++node) {
    if (!rest_positions_[node].allFinite())
      violations.push_back({Kind::non_finite_position, {}, {static_cast<NodeId>(node)},
                            "node " + std::to_string(node) + " has a non-finite rest position"});
  }

  // Per tet: references, repeated nodes, orientation; and the incidence lists agree with the tets.
  std::size_t incidence_entries = 0;
  for (const auto& incident : tets_of_node_) incidence_entries += incident.size();
  bool references_ok = true;
  for_each_tet([&](TetId id, const TetNodes& nodes) {
    const std::string name = "tet " + std::to_string(id) + " (" + join_ids(nodes) + ")";
    for (NodeId n : nodes) {
      if (n < 0 || static_cast<std::size_t>(n) >= rest_positions_.size()) {
        violations.push_back({Kind::bad_node_reference, {id}, {n},
                              name + " refers to missing node " + std::to_string(n)});
        references_ok = false;
        return;
      }
    }
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
        if (nodes[static_cast<std::size_t>(i)] == nodes[static_cast<std::size_t>(j)]) {
          violations.push_back({Kind::repeated_node, {id}, {nodes[static_cast<std::size_t>(i)]},
                                name + " uses node " +
                                    std::to_string(nodes[static_cast<std::size_t>(i)]) + " twice"});
          return;
        }
    const double volume = signed_volume(id);
    if (!(volume > 0.0)) {
      std::ostringstream message;
      message.precision(17);
      message << name << " has signed volume " << volume << " (must be > 0)";
      violations.push_back({Kind::non_positive_volume, {id}, {nodes.begin(), nodes.end()},
                            message.str()});
    }
    for (NodeId n : nodes) {
      const auto& incident = tets_of_node_[static_cast<std::size_t>(n)];
      if (std::find(incident.begin(), incident.end(), id) == incident.end())
        violations.push_back({Kind::incidence_mismatch, {id}, {n},
                              name + " is missing from the incidence list of node " +
                                  std::to_string(n)});
    }
  });
  if (incidence_entries != 4 * num_live_tets_)
    violations.push_back({Kind::incidence_mismatch, {}, {},
                          "node incidence lists hold " + std::to_string(incidence_entries) +
                              " entries for " + std::to_string(num_live_tets_) + " live tets"});
  if (!references_ok) return violations;  // face checks below index nodes

  // Faces: at most two tets, inducing opposite orientations.
  std::map<FaceKey, std::vector<TetId>> overfull;
  for (const auto& [key, extra] : overfull_faces_) overfull[key].push_back(extra);
  for (auto& [key, extras] : overfull) {
    std::vector<TetId> all = tets_of_face(key);
    std::sort(all.begin(), all.end());
    violations.push_back({Kind::overfull_face, all, {key.nodes.begin(), key.nodes.end()},
                          "face (" + join_ids(key.nodes) + ") is shared by " +
                              std::to_string(all.size()) + " tets: " + join_ids(all)});
  }
  for (const auto& [key, use] : face_uses_) {
    if (use.tets[1] == kInvalidTet || overfull.count(key) != 0) continue;
    int parity[2];
    for (int side = 0; side < 2; ++side) {
      const TetNodes& nodes = tets_[static_cast<std::size_t>(use.tets[static_cast<std::size_t>(side)])];
      for (int face = 0; face < 4; ++face)
        if (face_key_of(nodes, face) == key)
          parity[side] = orientation_parity(oriented_face_of(nodes, face));
    }
    if (parity[0] == parity[1])
      violations.push_back({Kind::inconsistent_face_orientation,
                            {use.tets[0], use.tets[1]},
                            {key.nodes.begin(), key.nodes.end()},
                            "tets " + std::to_string(use.tets[0]) + " and " +
                                std::to_string(use.tets[1]) + " give face (" + join_ids(key.nodes) +
                                ") the same orientation"});
  }

  // Boundary: a closed, consistently oriented 2-manifold. Every directed boundary half-edge must
  // meet exactly one opposite half-edge; this also catches T-junctions (a face split on one side
  // only leaves half-edges without a twin).
  const std::vector<BoundaryFace> boundary = boundary_faces();
  std::unordered_map<std::uint64_t, int> half_edge_count;
  half_edge_count.reserve(boundary.size() * 3);
  for (const BoundaryFace& face : boundary)
    for (int i = 0; i < 3; ++i)
      ++half_edge_count[directed_edge_code(face.nodes[static_cast<std::size_t>(i)],
                                           face.nodes[static_cast<std::size_t>((i + 1) % 3)])];
  std::map<EdgeKey, TetId> reported_edges;
  for (const BoundaryFace& face : boundary) {
    for (int i = 0; i < 3; ++i) {
      const NodeId a = face.nodes[static_cast<std::size_t>(i)];
      const NodeId b = face.nodes[static_cast<std::size_t>((i + 1) % 3)];
      const EdgeKey edge = make_edge_key(a, b);
      if (reported_edges.count(edge) != 0) continue;
      const int forward = half_edge_count[directed_edge_code(a, b)];
      const auto backward_it = half_edge_count.find(directed_edge_code(b, a));
      const int backward = backward_it == half_edge_count.end() ? 0 : backward_it->second;
      if (forward + backward > 2) {
        reported_edges.emplace(edge, face.tet);
        violations.push_back({Kind::non_manifold_boundary_edge, {face.tet}, {edge.nodes[0], edge.nodes[1]},
                              "boundary edge (" + join_ids(edge.nodes) + ") is used by " +
                                  std::to_string(forward + backward) + " boundary faces"});
      } else if (forward != 1 || backward != 1) {
        reported_edges.emplace(edge, face.tet);
        violations.push_back({Kind::open_boundary_edge, {face.tet}, {a, b},
                              "boundary edge (" + std::to_string(a) + "," + std::to_string(b) +
                                  ") of tet " + std::to_string(face.tet) +
                                  " has no opposite boundary half-edge (hole, T-junction or "
                                  "flipped face)"});
      }
    }
  }

  // Boundary vertices: the link of each (the opposite edges of its boundary faces) must be one
  // connected cycle, otherwise two surface sheets touch at the vertex.
  std::unordered_map<NodeId, std::vector<std::array<NodeId, 2>>> link_edges;
  for (const BoundaryFace& face : boundary)
    for (int i = 0; i < 3; ++i)
      link_edges[face.nodes[static_cast<std::size_t>(i)]].push_back(
          {face.nodes[static_cast<std::size_t>((i + 1) % 3)],
           face.nodes[static_cast<std::size_t>((i + 2) % 3)]});
  for (const auto& [vertex, edges] : link_edges) {
    std::unordered_map<NodeId, NodeId> parent;
    auto find_root = [&](NodeId n) {
      if (parent.emplace(n, n).second) return n;
      while (parent[n] != n) n = parent[n] = parent[parent[n]];
      return n;
    };
    for (const auto& [a, b] : edges) {
      const NodeId ra = find_root(a), rb = find_root(b);
      if (ra != rb) parent[ra] = rb;
    }
    int fans = 0;
    for (const auto& [node, up] : parent)
      if (node == up) ++fans;
    if (fans > 1)
      violations.push_back({Kind::non_manifold_boundary_vertex, {}, {vertex},
                            "boundary vertex " + std::to_string(vertex) + " joins " +
                                std::to_string(fans) + " separate surface sheets"});
  }
  return violations;
}

}  // namespace softcut::fem
