#include "front_node_placement.h"

#include <array>

#include "cut_geometry.h"

namespace softcut::cutting::detail {
namespace {

// Every live tet around `node` positive in the rest shape and at `current`.
bool tets_around_are_positive(const fem::TetMesh& mesh, std::span<const fem::Vec3> current,
                              fem::NodeId node) {
  for (fem::TetId t : mesh.tets_of_node(node)) {
    const fem::TetNodes& n = mesh.tet(t);
    if (mesh.signed_volume(t) <= 0.0) return false;
    auto at = [&](int k) -> const fem::Vec3& { return current[static_cast<std::size_t>(n[static_cast<std::size_t>(k)])]; };
    if (fem::signed_tet_volume(at(0), at(1), at(2), at(3)) <= 0.0) return false;
  }
  return true;
}

// The CutNode entry of `node` in this step's report, or nullptr.
CutNode* entry_of(CutStepReport& report, fem::NodeId node) {
  for (auto* list : {&report.change.new_nodes, &report.change.moved_nodes})
    for (CutNode& entry : *list)
      if (entry.node == node) return &entry;
  return nullptr;
}

}  // namespace

int keep_front_tets_positive(fem::TetMesh& mesh, TrackingGrid& grid,
                             const std::map<fem::FaceKey, fem::NodeId>& front_nodes,
                             CutStepReport& report) {
  // The fractions of the way to the centroid tried, smallest first: the first is far above the
  // 1e-6 spacing of the points the perturbation resolved, the last leaves the node mid-face.
  constexpr std::array<double, 6> kFractions{1e-4, 1e-3, 1e-2, 0.05, 0.2, 0.5};
  int moved = 0;
  for (const auto& [face, node] : front_nodes) {
    if (tets_around_are_positive(mesh, grid.positions(), node)) continue;
    CutNode* entry = entry_of(report, node);
    const fem::Vec3 rest_before = mesh.rest_position(node);
    const auto corner = [&](int k) { return mesh.rest_position(face.nodes[static_cast<std::size_t>(k)]); };
    const std::array<double, 3> weights =
        entry != nullptr ? entry->weights : barycentric(rest_before, corner(0), corner(1), corner(2));
    const fem::Vec3 current_before = grid.positions()[static_cast<std::size_t>(node)];
    bool repaired = false;
    for (double fraction : kFractions) {
      std::array<double, 3> trial{};
      for (std::size_t k = 0; k < 3; ++k) trial[k] = (1 - fraction) * weights[k] + fraction / 3;
      mesh.set_rest_position(node, interpolate(mesh.rest_positions(), face.nodes, trial));
      grid.move_node(mesh, node, interpolate(grid.positions(), face.nodes, trial));
      if (!tets_around_are_positive(mesh, grid.positions(), node)) continue;
      if (entry == nullptr) {
        report.change.moved_nodes.push_back({node, PatternNodeKind::face_point,
                                             {face.nodes[0], face.nodes[1], face.nodes[2]},
                                             trial, fem::kInvalidNode});
      } else {
        entry->weights = trial;
      }
      repaired = true;
      ++moved;
      break;
    }
    if (!repaired) {
      mesh.set_rest_position(node, rest_before);
      grid.move_node(mesh, node, current_before);
    }
  }
  return moved;
}

}  // namespace softcut::cutting::detail
