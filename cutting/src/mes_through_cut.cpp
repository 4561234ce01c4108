#include "softcut/cutting/mes_through_cut.h"

#include <algorithm>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>

#include "cut_geometry.h"
#include "softcut/cutting/cut_state.h"
#include "softcut/cutting/subdivision_pattern.h"

namespace softcut::cutting {
TopologyChange cut_through(fem::TetMesh& mesh, SpatialGrid& grid, const SweptSurface& surface) {
  return cut_through(mesh, grid, surface, {});
}

TopologyChange cut_through(fem::TetMesh& mesh, SpatialGrid& grid, const SweptSurface& surface,
                           std::span<const fem::Vec3> current_positions) {
  using detail::crossing_of;
  // Current positions, extended below by those of the new nodes.
  std::vector<fem::Vec3> current =
      detail::current_positions_or_rest(mesh, current_positions, "cut_through");
  // 1. Candidate tets from the grid, one query per swept triangle.
  std::set<fem::TetId> candidates;
  for (const auto& triangle : surface.triangles) {
    Eigen::AlignedBox3d box;
    box.setEmpty();
    for (const Vec3& corner : triangle) box.extend(corner);
    for (fem::TetId t : grid.query(box)) candidates.insert(t);
  }
  // 2. Cut data per edge, decided once per edge key so all tets around an edge agree.
  std::map<fem::EdgeKey, std::optional<double>> crossing;
  for (fem::TetId t : candidates)
    for (int e = 0; e < 6; ++e) {
      const fem::EdgeKey edge = fem::edge_key_of(mesh.tet(t), e);
      if (!crossing.count(edge)) crossing.emplace(edge, crossing_of(current, edge, surface));
    }
  // Front points per face, likewise once per face key: where the cutting edge, or the path of an
  // end of the blade or its first pose, pierces the face inside the tissue (cut_trail.h). A
  // face pierced twice is a notch: the tip went through into the tet beyond and the cutting edge
  // came back; the tet beyond keeps the face whole, the tet on this side drops both points.
  const std::vector<std::array<Vec3, 2>> sides = detail::side_front(surface, /*first_pose=*/true);
  std::map<fem::FaceKey, detail::FaceFront> front;
  for (fem::TetId t : candidates)
    for (int f = 0; f < 4; ++f) {
      const fem::FaceKey face = fem::face_key_of(mesh.tet(t), f);
      if (front.count(face)) continue;
      detail::FaceFront blade = detail::front_crossings(current, face, surface.front);
      const detail::FaceFront side = detail::front_crossings(current, face, sides);
      if (!blade.crossings) blade.point = side.point;
      blade.crossings += side.crossings;
      if (blade.crossings > 2)
        throw std::runtime_error("cut_through: the crack front pierces " + detail::face_text(face) + " " +
                                 std::to_string(blade.crossings) + " times");
      front.emplace(face, blade);
    }
  // 3. Every tet holding a cut edge or a front point is cut, into a valid end state (all checked
  // before any change).
  std::vector<std::pair<fem::TetId, CutState>> cut_tets;
  for (fem::TetId t : candidates) {
    CutState state;
    for (int e = 0; e < 6; ++e)
      if (crossing.at(fem::edge_key_of(mesh.tet(t), e)))
        state.cut_edges = static_cast<std::uint8_t>(state.cut_edges | 1u << e);
    for (int f = 0; f < 4; ++f)
      state.front_points[static_cast<std::size_t>(f)] =
          static_cast<std::uint8_t>(front.at(fem::face_key_of(mesh.tet(t), f)).crossings);
    detail::drop_notches_beside_other_cuts(state);
    // Nothing cut, or only a notch, which lies in one face (the frozen notch normalises to start).
    const bool notch_only = state.front_point_count() == 2 && std::ranges::count(state.front_points, 2) == 1;
    if (state.cut_edges == 0 && (state.front_point_count() == 0 || notch_only)) continue;
    const CutDefect defect = find_defect(state);
    if (defect != CutDefect::none)
      throw std::runtime_error("cut_through: tet " + std::to_string(t) + " would be left in " +
                               to_string(state) + ", which has no pattern (" +
                               std::string(to_string(defect)) + ")");
    cut_tets.emplace_back(t, state);
  }
  // 4. Subdivide: one node per (edge, side), shared by all tets around the edge on that side.
  TopologyChange result;
  std::map<std::pair<fem::EdgeKey, fem::NodeId>, fem::NodeId> copies;
  std::map<fem::FaceKey, fem::NodeId> front_nodes;
  auto node_of = [&](const MeshPatternNode& node) -> fem::NodeId {
    if (node.kind == PatternNodeKind::vertex) return node.vertex;
    if (node.kind == PatternNodeKind::face_point) {
      if (const auto found = front_nodes.find(node.face); found != front_nodes.end())
        return found->second;
      const detail::FrontPoint& point = front.at(node.face).point;
      const fem::NodeId id = mesh.add_node(
          detail::interpolate(mesh.rest_positions(), node.face.nodes, point.weights));
      current.push_back(point.position);
      front_nodes.emplace(node.face, id);
      const auto& [a, b, c] = node.face.nodes;
      result.new_nodes.push_back(
          {id, PatternNodeKind::face_point, {a, b, c}, point.weights, fem::kInvalidNode});
      return id;
    }
    const auto key = std::pair{node.edge, node.vertex};
    if (const auto found = copies.find(key); found != copies.end()) return found->second;
    const double weight = *crossing.at(node.edge);
    const fem::Vec3 position = (1 - weight) * mesh.rest_position(node.edge.nodes[0]) +
                               weight * mesh.rest_position(node.edge.nodes[1]);
    const fem::NodeId id = mesh.add_node(position);
    current.push_back((1 - weight) * current[static_cast<std::size_t>(node.edge.nodes[0])] +
                      weight * current[static_cast<std::size_t>(node.edge.nodes[1])]);
    copies.emplace(key, id);
    result.new_nodes.push_back({id,
                                PatternNodeKind::edge_point,
                                {node.edge.nodes[0], node.edge.nodes[1], fem::kInvalidNode},
                                {1 - weight, weight, 0.0},
                                node.vertex});
    return id;
  };
  for (const auto& [t, state] : cut_tets) {
    const fem::TetNodes tet = mesh.tet(t);
    const SubdivisionPattern& sub = mes_pattern(state, tet);
    grid.remove(t);
    mesh.remove_tet(t);
    result.removed_tets.push_back(t);
    for (const auto& sub_tet : sub.tets) {
      fem::TetNodes ids{};
      for (std::size_t k = 0; k < 4; ++k) ids[k] = node_of(mesh_node(sub_tet[k], tet));
      const fem::TetId added = mesh.add_tet(ids);
      grid.insert(added, SpatialGrid::tet_box(ids, current));
      result.added_tets.push_back(added);
    }
  }
  return result;
}

}  // namespace softcut::cutting
