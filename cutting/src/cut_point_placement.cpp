#include "cut_point_placement.h"

#include <algorithm>
#include <array>
#include <span>
#include <utility>
#include <vector>

#include "cut_geometry.h"

namespace softcut::cutting::detail {
namespace {

// The fractions of the way (to the face's centroid, to the edge's middle) tried, smallest first:
// the first is far above the 1e-6 spacing of the points the perturbation resolved, the last
// leaves the point mid-face or mid-edge.
constexpr std::array<double, 6> kFractions{1e-4, 1e-3, 1e-2, 0.05, 0.2, 0.5};

// The tet positive in the rest shape and at `current`.
bool tet_is_positive(const fem::TetMesh& mesh, std::span<const fem::Vec3> current, fem::TetId t) {
  const fem::TetNodes& n = mesh.tet(t);
  auto at = [&](int k) -> const fem::Vec3& { return current[static_cast<std::size_t>(n[static_cast<std::size_t>(k)])]; };
  return mesh.signed_volume(t) > 0.0 && fem::signed_tet_volume(at(0), at(1), at(2), at(3)) > 0.0;
}

// Every live tet around `node` positive in the rest shape and at `current`.
bool tets_around_are_positive(const fem::TetMesh& mesh, std::span<const fem::Vec3> current,
                              fem::NodeId node) {
  for (fem::TetId t : mesh.tets_of_node(node))
    if (!tet_is_positive(mesh, current, t)) return false;
  return true;
}

// Places the nodes derived from `node` where it now is, then: every live tet around it and
// around them positive in the rest shape and at the grid's positions.
bool follow_and_check(fem::TetMesh& mesh, TrackingGrid& grid, const DerivedNodes* derived,
                      fem::NodeId node) {
  std::vector<fem::NodeId> nodes{node};
  if (derived != nullptr) {
    const std::vector<fem::NodeId> followers = derived->follow(node, mesh, grid);
    nodes.insert(nodes.end(), followers.begin(), followers.end());
  }
  return std::all_of(nodes.begin(), nodes.end(), [&](fem::NodeId n) {
    return tets_around_are_positive(mesh, grid.positions(), n);
  });
}

// The CutNode entry of `node` in this step's report, or nullptr.
CutNode* entry_of(CutStepReport& report, fem::NodeId node) {
  for (auto* list : {&report.change.new_nodes, &report.change.moved_nodes})
    for (CutNode& entry : *list)
      if (entry.node == node) return &entry;
  return nullptr;
}

}  // namespace

int keep_edge_point_tets_positive(fem::TetMesh& mesh, TrackingGrid& grid,
                                  std::map<fem::EdgeKey, double>& edge_parameter,
                                  const EdgeCopies& edge_copies,
                                  const std::map<fem::EdgeKey, fem::NodeId>* joined,
                                  CutStepReport& report, const DerivedNodes* derived) {
  std::vector<fem::TetId> flat;
  for (fem::TetId t : report.change.added_tets)
    if (mesh.is_live(t) && !tet_is_positive(mesh, grid.positions(), t)) flat.push_back(t);
  if (flat.empty()) return 0;
  std::map<fem::NodeId, fem::EdgeKey> edge_of_copy;
  std::map<fem::EdgeKey, std::vector<fem::NodeId>> copies_of_edge;
  for (const auto& [key, node] : edge_copies) {
    edge_of_copy.emplace(node, key.first);
    copies_of_edge[key.first].push_back(node);
  }
  if (joined != nullptr)
    for (const auto& [edge, node] : *joined) {
      edge_of_copy.emplace(node, edge);
      copies_of_edge[edge].push_back(node);
    }
  auto all_positive_around = [&](const std::vector<fem::NodeId>& nodes) {
    bool positive = true;
    for (fem::NodeId node : nodes) positive = follow_and_check(mesh, grid, derived, node) && positive;
    return positive;
  };
  int moved = 0;
  for (fem::TetId t : flat) {
    if (!mesh.is_live(t) || tet_is_positive(mesh, grid.positions(), t)) continue;  // fixed already
    // The tet's edge points, and those a derived node of it is the mean of.
    std::vector<fem::NodeId> candidates;
    for (fem::NodeId node : mesh.tet(t)) {
      candidates.push_back(node);
      if (derived != nullptr)
        for (fem::NodeId parent : derived->parents_of(node)) candidates.push_back(parent);
    }
    for (fem::NodeId node : candidates) {
      const auto found = edge_of_copy.find(node);
      if (found == edge_of_copy.end()) continue;
      const fem::EdgeKey& edge = found->second;
      const std::vector<fem::NodeId>& copies = copies_of_edge.at(edge);
      const double t0 = edge_parameter.at(edge);
      std::vector<std::pair<fem::Vec3, fem::Vec3>> before;  // (rest, current) of each copy
      for (fem::NodeId copy : copies)
        before.emplace_back(mesh.rest_position(copy), grid.positions()[static_cast<std::size_t>(copy)]);
      const auto place = [&](double parameter) {
        const auto [a, b] = edge.nodes;
        for (fem::NodeId copy : copies) {
          mesh.set_rest_position(copy, (1 - parameter) * mesh.rest_position(a) + parameter * mesh.rest_position(b));
          const auto current = grid.positions();
          grid.move_node(mesh, copy, (1 - parameter) * current[static_cast<std::size_t>(a)] +
                                         parameter * current[static_cast<std::size_t>(b)]);
        }
      };
      bool repaired = false;
      for (double fraction : kFractions) {
        const double trial = (1 - fraction) * t0 + fraction * 0.5;
        place(trial);
        if (!all_positive_around(copies)) continue;
        edge_parameter[edge] = trial;
        for (fem::NodeId copy : copies) {
          const CutNode placed{copy, PatternNodeKind::edge_point, {edge.nodes[0], edge.nodes[1], fem::kInvalidNode},
                               {1 - trial, trial, 0.0}, fem::kInvalidNode};
          if (CutNode* entry = entry_of(report, copy)) {
            entry->weights = placed.weights;
          } else {
            report.change.moved_nodes.push_back(placed);
          }
        }
        repaired = true;
        ++moved;
        break;
      }
      if (!repaired) {
        for (std::size_t c = 0; c < copies.size(); ++c) {
          mesh.set_rest_position(copies[c], before[c].first);
          grid.move_node(mesh, copies[c], before[c].second);
        }
        all_positive_around(copies);  // the derived nodes back with them
      }
      if (tet_is_positive(mesh, grid.positions(), t)) break;
    }
  }
  return moved;
}

int keep_front_tets_positive(fem::TetMesh& mesh, TrackingGrid& grid,
                             const std::map<fem::FaceKey, fem::NodeId>& front_nodes,
                             CutStepReport& report, const DerivedNodes* derived) {
  int moved = 0;
  for (const auto& [face, node] : front_nodes) {
    if (follow_and_check(mesh, grid, derived, node)) continue;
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
      if (!follow_and_check(mesh, grid, derived, node)) continue;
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
      follow_and_check(mesh, grid, derived, node);  // the derived nodes back with it
    }
  }
  return moved;
}

int settle_cut_points(fem::TetMesh& mesh, TrackingGrid& grid, const std::map<fem::FaceKey, fem::NodeId>& front_nodes,
                      std::map<fem::EdgeKey, double>& edge_parameter, const EdgeCopies& edge_copies,
                      const std::map<fem::EdgeKey, fem::NodeId>* joined, const DerivedNodes& derived,
                      CutStepReport& report) {
  // The centres with the fronts before positivity is judged.
  derived.follow_change(report.change, mesh, grid, false);
  int moved = keep_front_tets_positive(mesh, grid, front_nodes, report, &derived);
  moved += keep_edge_point_tets_positive(mesh, grid, edge_parameter, edge_copies, joined, report, &derived);
  derived.follow_change(report.change, mesh, grid, true);
  return moved;
}

}  // namespace softcut::cutting::detail
