#include "step_observation.h"

#include <set>
#include <stdexcept>
#include <string>

namespace softcut::cutting::detail {

std::string tet_text(const fem::TetNodes& nodes) {
  return "tet (" + std::to_string(nodes[0]) + ", " + std::to_string(nodes[1]) + ", " +
         std::to_string(nodes[2]) + ", " + std::to_string(nodes[3]) + ")";
}

std::vector<EdgeCrossing> edge_crossings(const std::map<fem::EdgeKey, double>& edge_parameter) {
  std::vector<EdgeCrossing> out;
  out.reserve(edge_parameter.size());
  for (const auto& [edge, t] : edge_parameter) out.push_back({edge.nodes, t});
  return out;
}

std::span<const fem::Vec3> follow_current_positions(const fem::TetMesh& mesh, TrackingGrid& grid,
                                                    bool& grid_at_rest,
                                                    std::span<const fem::Vec3> current_positions,
                                                    const char* where) {
  const bool at_rest = current_positions.empty();
  if (at_rest) current_positions = mesh.rest_positions();
  if (current_positions.size() != mesh.num_nodes())
    throw std::invalid_argument(std::string(where) + ": " +
                                std::to_string(current_positions.size()) +
                                " current positions for " + std::to_string(mesh.num_nodes()) +
                                " nodes");
  for (std::size_t n = 0; n < current_positions.size(); ++n)
    if (!current_positions[n].allFinite())
      throw std::invalid_argument(std::string(where) + ": current position of node " +
                                  std::to_string(n) + " is not finite");
  if (!at_rest || !grid_at_rest) grid.follow(mesh, current_positions);
  grid_at_rest = at_rest;
  return grid.positions();
}

StepObservation observe_step(const TrackingGrid& grid, const SweptSurface& surface,
                             std::span<const TrackedTet> records,
                             const std::unordered_map<fem::TetId, int>& record_of_piece,
                             const fem::TetMesh& mesh,
                             const std::map<fem::EdgeKey, double>& cut_edges,
                             const StateCatalog& catalog) {
  const std::span<const fem::Vec3> current = grid.positions();
  // 1. The original tets to look at: the tracked ones, and those the grid finds near the strip.
  std::set<fem::TetId> ordinary;
  for (const auto& triangle : surface.triangles) {
    Eigen::AlignedBox3d box;
    box.setEmpty();
    for (const fem::Vec3& corner : triangle) box.extend(corner);
    for (fem::TetId t : grid.query(box))
      if (!record_of_piece.count(t)) ordinary.insert(t);
  }
  StepObservation observation;
  for (const TrackedTet& record : records)
    observation.tets.push_back({record.record, fem::kInvalidTet, record.nodes, record.state, {}});
  for (fem::TetId t : ordinary)
    observation.tets.push_back({-1, t, mesh.tet(t), catalog.start(), {}});

  // 2. Cut data on the originals' edges and faces, once per key (exact decisions).
  std::set<fem::EdgeKey> edges_seen;
  std::set<fem::FaceKey> faces_seen;
  for (const ObservedTet& tet : observation.tets) {
    for (int e = 0; e < 6; ++e) {
      const fem::EdgeKey edge = fem::edge_key_of(tet.nodes, e);
      if (cut_edges.count(edge) || !edges_seen.insert(edge).second) continue;
      if (const auto t = crossing_of(current, edge, surface)) observation.new_edges.emplace(edge, *t);
    }
    for (int f = 0; f < 4; ++f) {
      const fem::FaceKey face = fem::face_key_of(tet.nodes, f);
      if (!faces_seen.insert(face).second) continue;
      if (const auto x = front_point_of(current, face, surface))
        observation.fronts.emplace(face, *x);
    }
  }

  // 3. The cut each tet now holds.
  for (ObservedTet& tet : observation.tets) {
    CutState& cut = tet.cut;
    for (int e = 0; e < 6; ++e) {
      const fem::EdgeKey edge = fem::edge_key_of(tet.nodes, e);
      if (cut_edges.count(edge) || observation.new_edges.count(edge))
        cut.cut_edges = static_cast<std::uint8_t>(cut.cut_edges | 1u << e);
    }
    for (int f = 0; f < 4; ++f)
      if (observation.fronts.count(fem::face_key_of(tet.nodes, f)))
        cut.front_points[static_cast<std::size_t>(f)] = 1;
    cut.tool_inside = cut.front_point_count() > 0;
  }
  return observation;
}

StateId checked_next_state(const CutStateMachine& machine, const ObservedTet& tet,
                           std::optional<StateId> observed, const char* where) {
  const StateCatalog& catalog = machine.catalog();
  if (!observed)
    throw std::runtime_error(
        std::string(where) + ": " + tet_text(tet.nodes) + " would be in " + to_string(tet.cut) +
        ", which has no pattern (" +
        std::string(to_string(find_defect(StateCatalog::normalise_observation(tet.cut)))) + ")");
  if (machine.plan_step(tet.from, *observed).kind == StepKind::unreachable)
    throw std::runtime_error(std::string(where) + ": " + tet_text(tet.nodes) + " cannot go from " +
                             to_string(catalog.at(tet.from).state) + " to " + to_string(tet.cut));
  return *observed;
}

bool touches_surface(std::span<const fem::NodeId> nodes, const std::vector<bool>& original_surface) {
  for (fem::NodeId n : nodes)
    if (static_cast<std::size_t>(n) >= original_surface.size() ||
        original_surface[static_cast<std::size_t>(n)])
      return true;
  return false;
}

}  // namespace softcut::cutting::detail
