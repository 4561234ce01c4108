#include "softcut/cutting/non_progressive_cutter.h"

#include <stdexcept>
#include <string>

#include "cut_geometry.h"
#include "softcut/cutting/edge_refinement.h"
#include "softcut/cutting/subdivision_pattern.h"
#include "step_observation.h"

namespace softcut::cutting {

NonProgressiveCutter::NonProgressiveCutter(fem::TetMesh& mesh,
                                           std::span<const fem::Vec3> current_positions)
    : mesh_(mesh),
      grid_(mesh, current_positions.empty() ? mesh.rest_positions() : current_positions),
      grid_at_rest_(current_positions.empty()),
      machine_(cut_state_machine()),
      original_surface_(mesh.surface_node_flags()) {}

std::vector<IncisionPoint> NonProgressiveCutter::open_incision() const {
  std::vector<IncisionPoint> points;
  for (const auto& [key, node] : edge_copies_) {
    bool hull = false;
    for (fem::NodeId n : key.first.nodes)
      hull = hull || static_cast<std::size_t>(n) >= original_surface_.size() ||
             original_surface_[static_cast<std::size_t>(n)];
    points.push_back({node, hull});
  }
  return points;
}

CutStepReport NonProgressiveCutter::step(const BladePose& from, const BladePose& to,
                                         std::span<const fem::Vec3> current_positions) {
  const auto start_time = std::chrono::steady_clock::now();
  const SweptSurface surface = sweep(from, to);
  const StateCatalog& catalog = machine_.catalog();
  detail::follow_current_positions(mesh_, grid_, grid_at_rest_, current_positions,
                                   "NonProgressiveCutter::step");

  std::vector<detail::TrackedTet> tracked;
  for (const auto& [key, tet] : waiting_) tracked.push_back({key, tet.nodes, tet.state});
  const auto waiting_of = [this](fem::TetId t) -> std::optional<int> {
    const auto found = waiting_of_piece_.find(t);
    if (found == waiting_of_piece_.end()) return std::nullopt;
    return found->second;
  };
  const detail::StepObservation observation =
      detail::observe_step(grid_, surface, tracked, waiting_of, mesh_, edge_parameter_, catalog);

  // New states, all checked before any edit.
  std::vector<Plan> plans;
  for (const detail::ObservedTet& tet : observation.tets) {
    auto id = catalog.observe(tet.cut);
    // The tissue moved a waiting tet off the blade (no front, no new edge): it keeps waiting.
    if (!id && tet.record >= 0 && tet.cut.front_point_count() == 0 &&
        tet.cut.cut_edges == catalog.at(tet.from).state.cut_edges)
      id = tet.from;
    if (!id)
      throw std::runtime_error(
          "NonProgressiveCutter::step: " + detail::tet_text(tet.nodes) + " would be in " +
          to_string(tet.cut) + ", which has no pattern (" +
          std::string(to_string(find_defect(StateCatalog::normalise_observation(tet.cut)))) + ")");
    if (machine_.plan_step(tet.from, *id).kind == StepKind::unreachable)
      throw std::runtime_error("NonProgressiveCutter::step: " + detail::tet_text(tet.nodes) +
                               " cannot go from " + to_string(catalog.at(tet.from).state) +
                               " to " + to_string(tet.cut));
    if (tet.record < 0 && *id == catalog.start()) continue;  // untouched
    if (tet.record < 0 && unopened_of_piece_.count(tet.ordinary))
      throw std::runtime_error(
          "NonProgressiveCutter::step: the blade crosses tet " + std::to_string(tet.ordinary) +
          ", a piece of a cut whose edge points have not all opened yet (a recursive cut needs "
          "the first cut finished: withdraw the blade first)");
    plans.push_back({tet.record, tet.ordinary, tet.nodes, *id});
  }

  CutStepReport report;
  for (const auto& [edge, t] : observation.new_edges) edge_parameter_.emplace(edge, t);
  for (const auto& [face, point] : observation.fronts) last_fronts_[face] = point.weights;
  apply(plans, report, start_time);
  return report;
}

CutStepReport NonProgressiveCutter::withdraw() {
  const auto start_time = std::chrono::steady_clock::now();
  const StateCatalog& catalog = machine_.catalog();
  std::vector<Plan> plans;
  CutStepReport report;
  for (const auto& [key, tet] : waiting_) {
    CutState frozen = catalog.at(tet.state).state;
    frozen.tool_inside = false;
    const auto id = catalog.observe(frozen);
    if (!id)
      throw std::logic_error("NonProgressiveCutter::withdraw: no frozen state for " +
                             to_string(frozen));
    plans.push_back({key, fem::kInvalidTet, tet.nodes, *id});
  }
  // The front points of the partial classes become nodes (shared by the tets on both sides).
  const std::span<const fem::Vec3> current = grid_.positions();
  for (const Plan& plan : plans) {
    const CutState& state = catalog.at(plan.to).state;
    for (int f = 0; f < 4; ++f) {
      if (!state.front_points[static_cast<std::size_t>(f)]) continue;
      const fem::FaceKey face = fem::face_key_of(plan.nodes, f);
      if (front_nodes_.count(face)) continue;
      const std::array<double, 3>& weights = last_fronts_.at(face);
      const auto& [a, b, c] = face.nodes;
      const CutNode placed{fem::kInvalidNode, PatternNodeKind::face_point, {a, b, c}, weights,
                           fem::kInvalidNode};
      front_nodes_.emplace(
          face, add_node(placed, detail::interpolate(mesh_.rest_positions(), face.nodes, weights),
                         detail::interpolate(current, face.nodes, weights), report));
    }
  }
  apply(plans, report, start_time);
  front_nodes_.clear();  // crack tips now, no longer temporary
  last_fronts_.clear();
  return report;
}

void NonProgressiveCutter::apply(const std::vector<Plan>& plans, CutStepReport& report,
                                 std::chrono::steady_clock::time_point start_time) {
  const StateCatalog& catalog = machine_.catalog();
  // 1. Who waits after this step and who is cut now.
  std::vector<CutTet> cut_now;
  for (const Plan& plan : plans) {
    const CutPhase phase = catalog.class_of(plan.to).phase;
    if (phase == CutPhase::cutting) {
      if (plan.waiting >= 0) {
        waiting_.at(plan.waiting).state = plan.to;
      } else {
        const int key = next_key_++;
        waiting_[key] = {plan.nodes, plan.to, 0, {plan.ordinary}};
        waiting_of_piece_[plan.ordinary] = key;
      }
      continue;
    }
    std::vector<fem::TetId> pieces{plan.ordinary};
    if (plan.waiting >= 0) {
      pieces = waiting_.at(plan.waiting).pieces;
      for (fem::TetId t : pieces) waiting_of_piece_.erase(t);
      waiting_.erase(plan.waiting);
    }
    if (phase == CutPhase::start) continue;  // withdrawn before any edge was cut: still whole
    cut_now.push_back({plan.nodes, plan.to, pieces});
  }

  // 2. Edge points that open now: cut edges no waiting tet holds any more.
  std::set<fem::EdgeKey> held;
  for (const auto& [key, tet] : waiting_) {
    const CutState& state = catalog.at(tet.state).state;
    for (int e = 0; e < 6; ++e)
      if (state.edge_is_cut(e)) held.insert(fem::edge_key_of(tet.nodes, e));
  }
  std::set<fem::EdgeKey> opening;
  for (const auto& [edge, node] : joined_)
    if (!held.count(edge)) opening.insert(edge);
  for (const CutTet& tet : cut_now) {
    const CutState& state = catalog.at(tet.state).state;
    for (int e = 0; e < 6; ++e) {
      const fem::EdgeKey edge = fem::edge_key_of(tet.nodes, e);
      if (state.edge_is_cut(e) && !held.count(edge) && !opened_.count(edge)) opening.insert(edge);
    }
  }
  std::set<int> relabel;  // cut tets holding a joined point that opens
  for (const fem::EdgeKey& edge : opening) {
    opened_.insert(edge);
    ++report.counters.edges_opened;
    const auto joined = joined_.find(edge);
    if (joined == joined_.end()) continue;  // its copies are made as the pieces need them
    // The joined node stays on the side of the edge's first node; the other side gets a copy
    // at the joined node's place (its only parent), so the FEM carries its motion exactly.
    const fem::NodeId node = joined->second;
    const auto [a, b] = edge.nodes;
    edge_copies_.emplace(std::pair{edge, a}, node);
    const CutNode copy{fem::kInvalidNode, PatternNodeKind::edge_point,
                       {node, fem::kInvalidNode, fem::kInvalidNode}, {1.0, 0.0, 0.0}, b};
    edge_copies_.emplace(std::pair{edge, b},
                         add_node(copy, mesh_.rest_position(node),
                                  grid_.positions()[static_cast<std::size_t>(node)], report));
    joined_.erase(joined);
  }
  for (const auto& [key, tet] : unopened_) {
    const CutState& state = catalog.at(tet.state).state;
    for (int e = 0; e < 6; ++e)
      if (state.edge_is_cut(e) && opening.count(fem::edge_key_of(tet.nodes, e))) relabel.insert(key);
  }

  // 3. Re-label the cut tets whose points opened (same sub-tets, the other side's copies).
  for (int key : relabel) {
    CutTet tet = unopened_.at(key);
    unopened_.erase(key);
    tet.pieces = replace(tet.pieces, mes_pieces(tet.nodes, tet.state, report), report);
    keep_if_unopened(tet);
  }
  // 4. The tets the blade has left: their MES pattern (points joined where a tet still waits).
  for (CutTet& tet : cut_now) {
    tet.pieces = replace(tet.pieces, mes_pieces(tet.nodes, tet.state, report), report);
    keep_if_unopened(tet);
  }
  // 5. Waiting tets split where cut neighbours split their edges.
  refine_waiting_tets(report);

  report.counters.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  totals_ += report.counters;
}

void NonProgressiveCutter::keep_if_unopened(const CutTet& tet) {
  if (!has_joined_edge(tet.nodes, tet.state)) return;  // finished: its pieces are ordinary
  const int key = next_key_++;
  unopened_.emplace(key, tet);
  for (fem::TetId t : tet.pieces) unopened_of_piece_[t] = key;
}

bool NonProgressiveCutter::has_joined_edge(const fem::TetNodes& nodes, StateId state) const {
  const CutState& cut = machine_.catalog().at(state).state;
  for (int e = 0; e < 6; ++e)
    if (cut.edge_is_cut(e) && joined_.count(fem::edge_key_of(nodes, e))) return true;
  return false;
}

void NonProgressiveCutter::refine_waiting_tets(CutStepReport& report) {
  const StateCatalog& catalog = machine_.catalog();
  for (auto& [key, tet] : waiting_) {
    const CutState& state = catalog.at(tet.state).state;
    std::uint8_t mask = 0;
    std::vector<EdgeSplit> splits;
    for (int e = 0; e < 6; ++e) {
      const fem::EdgeKey edge = fem::edge_key_of(tet.nodes, e);
      const auto joined = joined_.find(edge);
      if (!state.edge_is_cut(e) || joined == joined_.end()) continue;
      mask = static_cast<std::uint8_t>(mask | 1u << e);
      splits.push_back({edge, joined->second});
    }
    if (mask == tet.refined_edges) continue;
    if (tet.refined_edges != 0) ++report.counters.temporary_deletions;
    ++report.counters.conformity_refinements;
    tet.pieces = replace(tet.pieces, refine_at_edge_points(tet.nodes, splits), report);
    for (fem::TetId t : tet.pieces) waiting_of_piece_[t] = key;
    tet.refined_edges = mask;
  }
}

std::vector<fem::TetNodes> NonProgressiveCutter::mes_pieces(const fem::TetNodes& nodes,
                                                            StateId end_state,
                                                            CutStepReport& report) {
  const SubdivisionPattern pattern = mes_pattern(machine_.catalog().at(end_state).state, nodes);
  std::vector<fem::TetNodes> pieces;
  for (const auto& sub_tet : pattern.tets) {
    fem::TetNodes ids{};
    for (std::size_t k = 0; k < 4; ++k) ids[k] = node_for(mesh_node(sub_tet[k], nodes), report);
    pieces.push_back(ids);
  }
  return pieces;
}

std::vector<fem::TetId> NonProgressiveCutter::replace(const std::vector<fem::TetId>& old_pieces,
                                                      const std::vector<fem::TetNodes>& new_pieces,
                                                      CutStepReport& report) {
  for (fem::TetId t : old_pieces) {
    waiting_of_piece_.erase(t);
    unopened_of_piece_.erase(t);
    grid_.remove(t);
    mesh_.remove_tet(t);
    report.change.removed_tets.push_back(t);
    ++report.counters.tets_removed;
  }
  std::vector<fem::TetId> pieces;
  for (const fem::TetNodes& ids : new_pieces) {
    const fem::TetId added = mesh_.add_tet(ids);
    grid_.insert(added, ids);
    report.change.added_tets.push_back(added);
    pieces.push_back(added);
    ++report.counters.tets_added;
  }
  return pieces;
}

// By value: `rest` and `current` may be read from the arrays this call appends to.
fem::NodeId NonProgressiveCutter::add_node(const CutNode& placement, fem::Vec3 rest,
                                           fem::Vec3 current, CutStepReport& report) {
  const fem::NodeId id = mesh_.add_node(rest);
  grid_.add_node(current);
  report.change.new_nodes.push_back(placement);
  report.change.new_nodes.back().node = id;
  return id;
}

fem::NodeId NonProgressiveCutter::node_for(const MeshPatternNode& node, CutStepReport& report) {
  switch (node.kind) {
    case PatternNodeKind::vertex:
      return node.vertex;
    case PatternNodeKind::face_point:
      return front_nodes_.at(node.face);
    case PatternNodeKind::edge_point:
      break;
  }
  const bool opened = opened_.count(node.edge) > 0;
  if (opened) {
    if (const auto found = edge_copies_.find({node.edge, node.vertex}); found != edge_copies_.end())
      return found->second;
  } else if (const auto found = joined_.find(node.edge); found != joined_.end()) {
    return found->second;
  }
  // A new point: one copy of an opened edge's point, or the joined point of an edge that waits.
  const double t = edge_parameter_.at(node.edge);
  const auto [a, b] = node.edge.nodes;
  const std::span<const fem::Vec3> current = grid_.positions();
  const CutNode placed{fem::kInvalidNode, PatternNodeKind::edge_point,
                       {a, b, fem::kInvalidNode}, {1 - t, t, 0.0}, node.vertex};
  const fem::NodeId id =
      add_node(placed, (1 - t) * mesh_.rest_position(a) + t * mesh_.rest_position(b),
               (1 - t) * current[static_cast<std::size_t>(a)] +
                   t * current[static_cast<std::size_t>(b)],
               report);
  if (opened)
    edge_copies_.emplace(std::pair{node.edge, node.vertex}, id);
  else
    joined_.emplace(node.edge, id);
  return id;
}

}  // namespace softcut::cutting
