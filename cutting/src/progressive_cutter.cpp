#include "softcut/cutting/progressive_cutter.h"

#include <chrono>
#include <set>
#include <stdexcept>
#include <string>

#include "cut_geometry.h"
#include "cut_point_placement.h"
#include "step_observation.h"
#include "softcut/cutting/subdivision_pattern.h"

namespace softcut::cutting {
namespace {

bool is_cutting(const StateCatalog& catalog, StateId id) {
  return catalog.class_of(id).phase == CutPhase::cutting;
}

}  // namespace

CutterCounters& CutterCounters::operator+=(const CutterCounters& other) {
  tets_added += other.tets_added;
  tets_removed += other.tets_removed;
  temporary_deletions += other.temporary_deletions;
  temporary_updates += other.temporary_updates;
  transitions += other.transitions;
  shortcuts += other.shortcuts;
  frozen_fronts += other.frozen_fronts;
  conformity_refinements += other.conformity_refinements;
  edges_opened += other.edges_opened;
  openings_deferred += other.openings_deferred;
  snapped_vertices += other.snapped_vertices;
  snaps_refused += other.snaps_refused;
  points_moved_inside += other.points_moved_inside;
  crossings_reconciled += other.crossings_reconciled;
  excursions_deferred += other.excursions_deferred;
  retractions += other.retractions;
  seconds += other.seconds;
  return *this;
}

ProgressiveCutter::ProgressiveCutter(fem::TetMesh& mesh, ShortcutMode shortcuts,
                                     std::span<const fem::Vec3> current_positions,
                                     CoreFronts core_fronts, FaceRule faces)
    : mesh_(mesh),
      grid_(mesh, current_positions.empty() ? mesh.rest_positions() : current_positions),
      grid_at_rest_(current_positions.empty()),
      shortcuts_(shortcuts),
      core_fronts_(core_fronts),
      original_surface_(mesh.surface_node_flags()),
      machine_(cut_state_machine()),
      faces_(faces) {}

std::vector<fem::TetNodes> ProgressiveCutter::penetrated() const {
  std::vector<fem::TetNodes> tets;
  for (const auto& [key, record] : records_) tets.push_back(record.nodes);
  return tets;
}

bool ProgressiveCutter::is_hull(std::span<const fem::NodeId> nodes) const {
  return detail::touches_surface(nodes, original_surface_);
}

std::vector<EdgeCrossing> ProgressiveCutter::crossings() const {
  return detail::edge_crossings(edge_parameter_);
}

std::vector<fem::TetId> ProgressiveCutter::temporary_tets() const {
  std::vector<fem::TetId> tets;
  for (const auto& [tet, record] : record_of_piece_) tets.push_back(tet);
  return tets;
}

std::vector<IncisionPoint> ProgressiveCutter::open_incision() const {
  std::vector<IncisionPoint> points;
  for (const auto& [key, node] : edge_copies_)
    points.push_back({node, {key.first.nodes[0], key.first.nodes[1], fem::kInvalidNode}});
  for (const auto& [face, node] : front_nodes_) points.push_back({node, face.nodes});
  // Crack tips a withdrawal or the tissue's motion left behind are not tracked (their faces are
  // forgotten); they lie behind the blade, so the farthest open point is still found.
  return points;
}

CutStepReport ProgressiveCutter::step(const BladePose& from, const BladePose& to,
                                      std::span<const fem::Vec3> current_positions) {
  const auto start_time = std::chrono::steady_clock::now();
  SweptSurface surface = sweep(from, to);  // checks the poses first
  const StateCatalog& catalog = machine_.catalog();
  detail::follow_current_positions(mesh_, grid_, grid_at_rest_, current_positions,
                                   "ProgressiveCutter::step");
  // The back of the blade cuts nothing (blade.h, CuttingDirection).
  detail::CuttingDirectionRollback direction_rollback(cutting_direction_);
  if (!detail::sweep_in_cutting_direction(cutting_direction_, from, to, surface)) {
    direction_rollback.commit();
    return detail::retraction_report(start_time, totals_);
  }

  // 1-2. The penetrated tets and those near the strip, with the cut each now holds.
  std::vector<detail::TrackedTet> tracked;
  for (const auto& [key, record] : records_) tracked.push_back({key, record.nodes, record.state});
  detail::StepObservation observation = detail::observe_step(
      grid_, surface, tracked, record_of_piece_, mesh_, edge_parameter_, catalog, trail_);
  detail::settle_observation(observation, deferred_edges_, machine_, mesh_, record_of_piece_, edge_parameter_,
                             grid_.positions(), surface, original_surface_.size());
  const auto& new_edges = observation.new_edges;
  const auto& fronts = observation.fronts;
  std::vector<Change> changes;
  for (const detail::ObservedTet& tet : observation.tets)
    changes.push_back({tet.record, tet.ordinary, tet.nodes, tet.from, -1});

  // 3. New states and their plans, all checked before any edit.
  std::vector<Change> effective;
  for (std::size_t i = 0; i < changes.size(); ++i) {
    Change& change = changes[i];
    const CutState& state = observation.tets[i].cut;
    auto id = catalog.observe(state);
    // The blade no longer meets a tet it was cutting, and crossed none of its edges this step,
    // yet the tet's cut is not complete: the tissue moved the tet off the blade (deformed
    // configuration). The blade has left it, so it freezes into its partial class as on
    // withdraw() (same sub-tets, its front nodes stay as crack tips).
    if (!id && change.record >= 0 && state.front_point_count() == 0 &&
        state.cut_edges == catalog.at(change.from).state.cut_edges) {
      CutState frozen = catalog.at(change.from).state;
      frozen.tool_inside = false;
      id = catalog.observe(frozen);
    }
    change.to = detail::checked_next_state(machine_, observation.tets[i], id, "ProgressiveCutter::step");
    if (change.record < 0 && change.to == catalog.start()) continue;  // untouched
    effective.push_back(change);
  }

  // 4. Edit: commit the cut data, move or create the temporary front nodes, re-subdivide.
  CutStepReport report;
  report.counters.crossings_reconciled = observation.crossings_reconciled;
  report.counters.excursions_deferred = static_cast<int>(observation.deferred.size());
  for (const auto& [edge, t] : new_edges) edge_parameter_.emplace(edge, t);
  // Faces held by a hull tet (one with a vertex on the original surface, or a node a cut made):
  // their front nodes always follow the blade.
  std::set<fem::FaceKey> hull_faces;
  if (core_fronts_ == CoreFronts::frozen)
    for (const Change& change : changes)
      if (is_hull(change.nodes))
        for (int f = 0; f < 4; ++f) hull_faces.insert(fem::face_key_of(change.nodes, f));
  std::map<fem::FaceKey, fem::NodeId> front_nodes;
  for (const auto& [face, point] : fronts) {
    const fem::Vec3 rest = detail::interpolate(mesh_.rest_positions(), face.nodes, point.weights);
    const auto& [a, b, c] = face.nodes;
    const CutNode placed{fem::kInvalidNode, PatternNodeKind::face_point, {a, b, c}, point.weights,
                         fem::kInvalidNode};
    if (const auto found = front_nodes_.find(face); found != front_nodes_.end()) {
      front_nodes.emplace(face, found->second);
      if (core_fronts_ == CoreFronts::frozen && !hull_faces.count(face)) {
        ++report.counters.frozen_fronts;
        continue;
      }
      // A front that stays put (the path of the blade's tip, cut_trail.h, or a paused blade)
      // moves no node.
      if (mesh_.rest_position(found->second) == rest) continue;
      mesh_.set_rest_position(found->second, rest);
      grid_.move_node(mesh_, found->second, point.position);
      report.change.moved_nodes.push_back(placed);
      report.change.moved_nodes.back().node = found->second;
    } else {
      const fem::NodeId id = mesh_.add_node(rest);
      grid_.add_node(point.position);
      report.change.new_nodes.push_back(placed);
      report.change.new_nodes.back().node = id;
      front_nodes.emplace(face, id);
    }
  }
  front_nodes_.swap(front_nodes);
  apply(effective, report, start_time);
  trail_.add(observation.trail_crossings, surface.moved);
  deferred_edges_ = std::move(observation.deferred);
  direction_rollback.commit();
  return report;
}

CutStepReport ProgressiveCutter::withdraw() {
  const auto start_time = std::chrono::steady_clock::now();
  cutting_direction_.reset();
  trail_.reset();
  deferred_edges_.clear();
  const StateCatalog& catalog = machine_.catalog();
  std::vector<Change> changes;
  for (const auto& [key, record] : records_) {
    CutState frozen = catalog.at(record.state).state;
    frozen.tool_inside = false;
    const auto id = catalog.observe(frozen);
    if (!id)
      throw std::logic_error("ProgressiveCutter::withdraw: no frozen state for " +
                             to_string(frozen));
    changes.push_back({key, fem::kInvalidTet, record.nodes, record.state, *id});
  }
  CutStepReport report;
  apply(changes, report, start_time);
  front_nodes_.clear();  // the front points stay as crack tips, no longer temporary
  derived_.forget_all();
  return report;
}

fem::NodeId ProgressiveCutter::node_for(const MeshPatternNode& node, CutStepReport& report) {
  switch (node.kind) {
    case PatternNodeKind::vertex:
      return node.vertex;
    case PatternNodeKind::face_point:
      return front_nodes_.at(node.face);
    case PatternNodeKind::face_midpoint:
    case PatternNodeKind::centre:
      throw std::logic_error("ProgressiveCutter::node_for: derived nodes are named by DerivedNodes::sub_tets");
    case PatternNodeKind::edge_point:
      break;
  }
  const auto key = std::pair{node.edge, node.vertex};
  if (const auto found = edge_copies_.find(key); found != edge_copies_.end()) return found->second;
  const double t = edge_parameter_.at(node.edge);
  const auto [a, b] = node.edge.nodes;
  const fem::NodeId id = mesh_.add_node((1 - t) * mesh_.rest_position(a) + t * mesh_.rest_position(b));
  const std::span<const fem::Vec3> current = grid_.positions();
  grid_.add_node((1 - t) * current[static_cast<std::size_t>(a)] +
                 t * current[static_cast<std::size_t>(b)]);
  edge_copies_.emplace(key, id);
  report.change.new_nodes.push_back({id,
                                     PatternNodeKind::edge_point,
                                     {node.edge.nodes[0], node.edge.nodes[1], fem::kInvalidNode},
                                     {1 - t, t, 0.0},
                                     node.vertex});
  return id;
}

void ProgressiveCutter::apply(const std::vector<Change>& changes, CutStepReport& report,
                              std::chrono::steady_clock::time_point start_time) {
  const StateCatalog& catalog = machine_.catalog();
  CutterCounters& counters = report.counters;
  for (const Change& change : changes) {
    const bool was_temporary = change.record >= 0 && is_cutting(catalog, change.from);
    if (change.from == change.to) {
      // Only the front nodes moved (the grid refitted their tets if they moved far).
      if (was_temporary) ++counters.temporary_updates;
      continue;
    }
    const StepPlan plan = machine_.plan_step(change.from, change.to);
    PatternFamily family = PatternFamily::ss;
    if (plan.kind == StepKind::shortcut && shortcuts_ == ShortcutMode::on) {
      family = PatternFamily::mes;
      ++counters.shortcuts;
    } else {
      const auto events = machine_.shortest_transitions(change.from, change.to);
      counters.transitions += static_cast<int>(events->size());
    }
    const CutState& target = catalog.at(change.to).state;
    const SubdivisionPattern& next = pattern(family, target, change.nodes, faces_);

    std::vector<fem::TetId> old_pieces = change.record >= 0
                                             ? records_.at(change.record).pieces
                                             : std::vector<fem::TetId>{change.ordinary};
    // A state change that keeps the sub-tets (e.g. freezing a cutting state into its partial
    // class) is no deletion: the pieces stay.
    const bool same_pieces =
        change.record >= 0 && catalog.at(change.from).state.cut_edges != 0 &&
        pattern(PatternFamily::ss, catalog.at(change.from).state, change.nodes, faces_).tets == next.tets;
    std::vector<fem::TetId> pieces;
    if (same_pieces) {
      pieces = old_pieces;
    } else {
      if (was_temporary) ++counters.temporary_deletions;
      for (fem::TetId t : old_pieces) {
        grid_.remove(t);
        mesh_.remove_tet(t);
        record_of_piece_.erase(t);
        report.change.removed_tets.push_back(t);
        ++counters.tets_removed;
      }
      derived_.release_centres(change.nodes);
      const auto node_of = [&](const MeshPatternNode& node) { return node_for(node, report); };
      for (const fem::TetNodes& ids : derived_.sub_tets(next, change.nodes, node_of, mesh_, grid_, report.change)) {
        const fem::TetId added = mesh_.add_tet(ids);
        grid_.insert(added, ids);
        report.change.added_tets.push_back(added);
        pieces.push_back(added);
        ++counters.tets_added;
      }
    }
    // Still being cut: keep (or start) its record; otherwise its pieces become ordinary tets.
    if (is_cutting(catalog, change.to)) {
      const int key = change.record >= 0 ? change.record : next_record_++;
      CutRecord& record = records_[key];
      record.nodes = change.nodes;
      record.state = change.to;
      record.pieces = pieces;
      for (fem::TetId t : pieces) record_of_piece_[t] = key;
    } else if (change.record >= 0) {
      for (fem::TetId t : records_.at(change.record).pieces) record_of_piece_.erase(t);
      records_.erase(change.record);
    }
  }
  counters.points_moved_inside =
      detail::settle_cut_points(mesh_, grid_, front_nodes_, edge_parameter_, edge_copies_, nullptr, derived_, report);
  counters.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  totals_ += counters;
}

}  // namespace softcut::cutting
