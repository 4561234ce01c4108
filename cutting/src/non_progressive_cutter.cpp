#include "softcut/cutting/non_progressive_cutter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cut_geometry.h"
#include "cut_pieces.h"
#include "cut_point_placement.h"
#include "opening_prediction.h"
#include "softcut/cutting/edge_refinement.h"
#include "softcut/cutting/snapped_cut_pattern.h"
#include "softcut/fem/tet_quality.h"
#include "softcut/cutting/subdivision_pattern.h"
#include "step_observation.h"

namespace softcut::cutting {

NonProgressiveCutter::NonProgressiveCutter(fem::TetMesh& mesh,
                                           std::span<const fem::Vec3> current_positions,
                                           double snap_threshold, HullCutting hull,
                                           ShortcutMode shortcuts, FaceRule faces)
    : mesh_(mesh),
      grid_(mesh, current_positions.empty() ? mesh.rest_positions() : current_positions),
      grid_at_rest_(current_positions.empty()),
      machine_(cut_state_machine()),
      original_surface_(mesh.surface_node_flags()),
      snap_threshold_(snap_threshold),
      hull_cutting_(hull),
      shortcuts_(shortcuts),
      faces_(faces) {
  if (!(snap_threshold >= 0.0 && snap_threshold < 0.5))
    throw std::invalid_argument("NonProgressiveCutter: snap threshold " +
                                std::to_string(snap_threshold) + " is not in [0, 0.5)");
  // Without a progressive tet there is no SS pattern to make symmetric.
  if (faces == FaceRule::chord_midpoint && hull == HullCutting::non_progressive)
    throw std::invalid_argument(
        "NonProgressiveCutter: face rule chord-midpoint needs progressive tets (HullCutting::progressive "
        "or everywhere)");
}

std::vector<EdgeCrossing> NonProgressiveCutter::crossings() const {
  return detail::edge_crossings(edge_parameter_);
}

std::vector<fem::TetId> NonProgressiveCutter::temporary_tets() const {
  std::vector<fem::TetId> tets;
  for (const auto& [key, tet] : waiting_) {
    if (tet.pieces.size() == 1 && mesh_.tet(tet.pieces.front()) == tet.nodes) continue;  // whole
    tets.insert(tets.end(), tet.pieces.begin(), tet.pieces.end());
  }
  return tets;
}

std::vector<IncisionPoint> NonProgressiveCutter::open_incision() const {
  std::vector<IncisionPoint> points;
  for (const auto& [face, node] : front_nodes_) points.push_back({node, face.nodes});
  for (const auto& [key, node] : edge_copies_)
    points.push_back({node, {key.first.nodes[0], key.first.nodes[1], fem::kInvalidNode}});
  return points;
}

CutStepReport NonProgressiveCutter::step(const BladePose& from, const BladePose& to,
                                         std::span<const fem::Vec3> current_positions) {
  const auto start_time = std::chrono::steady_clock::now();
  SweptSurface surface = sweep(from, to);  // checks the poses first
  const StateCatalog& catalog = machine_.catalog();
  detail::follow_current_positions(mesh_, grid_, grid_at_rest_, current_positions,
                                   "NonProgressiveCutter::step");
  // The back of the blade cuts nothing (blade.h, CuttingDirection).
  detail::CuttingDirectionRollback direction_rollback(cutting_direction_);
  if (!detail::sweep_in_cutting_direction(cutting_direction_, from, to, surface)) {
    direction_rollback.commit();
    return detail::retraction_report(start_time, totals_);
  }

  retire_finished_snaps();
  std::vector<detail::TrackedTet> tracked;
  for (const auto& [key, tet] : waiting_) tracked.push_back({key, tet.nodes, tet.state});
  detail::StepObservation observation = detail::observe_step(
      grid_, surface, tracked, waiting_of_piece_, mesh_, edge_parameter_, catalog, trail_);
  detail::settle_observation(observation, deferred_edges_, machine_, mesh_, waiting_of_piece_, edge_parameter_,
                             grid_.positions(), surface, original_surface_.size());

  // New states, all checked before any edit.
  std::vector<Plan> plans;
  for (const detail::ObservedTet& tet : observation.tets) {
    auto id = catalog.observe(tet.cut);
    // The tissue moved a waiting tet off the blade (no front, no new edge): it keeps waiting.
    if (!id && tet.record >= 0 && tet.cut.front_point_count() == 0 &&
        tet.cut.cut_edges == catalog.at(tet.from).state.cut_edges)
      id = tet.from;
    id = detail::checked_next_state(machine_, tet, id, "NonProgressiveCutter::step");
    if (tet.record < 0 && *id == catalog.start()) continue;  // untouched
    if (tet.record < 0 && unopened_of_piece_.count(tet.ordinary))
      throw std::runtime_error(
          "NonProgressiveCutter::step: the blade crosses tet " + std::to_string(tet.ordinary) +
          ", a piece of a cut whose edge points have not all opened yet (a recursive cut needs "
          "the first cut finished: withdraw the blade first)");
    if (tet.record < 0)
      for (fem::NodeId n : tet.nodes)
        if (snapped_copy_.count(n))
          throw std::runtime_error(
              "NonProgressiveCutter::step: the blade comes back to " + detail::tet_text(tet.nodes) +
              " around vertex " + std::to_string(n) +
              ", which already snapped onto the cut and was duplicated (a blade path that "
              "returns to a finished part of the cut; use a smaller snap threshold or 0)");
    plans.push_back({tet.record, tet.ordinary, tet.nodes, tet.from, *id});
  }

  CutStepReport report;
  report.counters.crossings_reconciled = observation.crossings_reconciled;
  report.counters.excursions_deferred = static_cast<int>(observation.deferred.size());
  for (const auto& [edge, t] : observation.new_edges) {
    edge_parameter_.emplace(edge, t);
    const auto [a, b] = edge.nodes;
    if (snapped_.count(a) || snapped_.count(b)) {
      cut_at_vertex_.insert(edge);  // the cut already passes through that end
    } else if (snap_threshold_ > 0.0) {
      // The hybrid snaps in the core only (paper §2.1): not a vertex of the original surface.
      const auto may_snap = [&](fem::NodeId v) {
        return hull_cutting_ != HullCutting::progressive || !is_hull(std::span(&v, 1));
      };
      // A vertex of a tet whose cut is finished (pieces no longer tracked) cannot move onto
      // the cut: that tet's edge points at it could not be taken back.
      const auto open_to_snap = [&](fem::NodeId v) { return may_snap(v) && !finished_.count(v); };
      if (t < snap_threshold_ && open_to_snap(a)) snap_candidates_[a].emplace_back(edge, t);
      if (1.0 - t < snap_threshold_ && open_to_snap(b)) snap_candidates_[b].emplace_back(edge, 1.0 - t);
    }
  }
  for (const auto& [face, point] : observation.fronts) last_fronts_[face] = point.weights;
  apply(plans, report, start_time, &observation.fronts);
  trail_.add(observation.trail_crossings, surface.moved);
  deferred_edges_ = std::move(observation.deferred);
  direction_rollback.commit();
  return report;
}

CutStepReport NonProgressiveCutter::withdraw() {
  const auto start_time = std::chrono::steady_clock::now();
  cutting_direction_.reset();
  trail_.reset();
  deferred_edges_.clear();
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
    plans.push_back({key, fem::kInvalidTet, tet.nodes, tet.state, *id});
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
  apply(plans, report, start_time, nullptr);
  front_nodes_.clear();  // crack tips now, no longer temporary
  last_fronts_.clear();
  // The cut is finished (withdraw opens every point and decides every snap): its midpoints and
  // centres are ordinary nodes now.
  if (unopened_.empty()) derived_.forget_all();
  return report;
}

void NonProgressiveCutter::apply(const std::vector<Plan>& plans, CutStepReport& report,
                                 std::chrono::steady_clock::time_point start_time,
                                 const std::map<fem::FaceKey, detail::FrontPoint>* fronts) {
  const StateCatalog& catalog = machine_.catalog();
  // 1. Who waits after this step and who is cut now.
  std::vector<CutTet> cut_now;
  std::set<int> hull_rebuild;  // hull tets of the hybrid whose SS pattern changes
  CutterCounters& counters = report.counters;
  for (const Plan& plan : plans) {
    const CutPhase phase = catalog.class_of(plan.to).phase;
    const bool changed = plan.from != plan.to;
    if (phase == CutPhase::cutting) {
      int key = plan.waiting;
      if (key < 0) {
        key = next_key_++;
        const bool progressive = is_progressive(plan.nodes);
        waiting_[key] = {plan.nodes, plan.to, 0, 0, progressive, {plan.ordinary}};
        waiting_of_piece_[plan.ordinary] = key;
      }
      WaitingTet& tet = waiting_.at(key);
      tet.state = plan.to;
      if (tet.progressive) {
        if (changed) {
          hull_rebuild.insert(key);
          counters.transitions +=
              static_cast<int>(machine_.shortest_transitions(plan.from, plan.to)->size());
        } else {
          ++counters.temporary_updates;
        }
      }
      continue;
    }
    std::vector<fem::TetId> pieces{plan.ordinary};
    // A symmetric hull tet ends with its SS pattern, unless it was a shortcut.
    PatternFamily family = PatternFamily::mes;
    if (plan.waiting >= 0) {
      const WaitingTet& tet = waiting_.at(plan.waiting);
      if (tet.progressive && catalog.at(plan.from).state.cut_edges != 0)
        ++counters.temporary_deletions;  // its temporary SS sub-tets give way to the end pattern
      if (tet.progressive && is_symmetric(plan.nodes)) family = PatternFamily::ss;
      pieces = tet.pieces;
      for (fem::TetId t : pieces) waiting_of_piece_.erase(t);
      waiting_.erase(plan.waiting);
    }
    if (phase == CutPhase::start) continue;  // withdrawn before any edge was cut: still whole
    if (plan.waiting < 0 && is_progressive(plan.nodes)) {
      // A progressive tet from start to end within one step: a shortcut (MES at once), or the
      // transitions of its shortest path (its SS end pattern if symmetric).
      if (shortcuts_ == ShortcutMode::on) {
        ++counters.shortcuts;
      } else {
        counters.transitions += static_cast<int>(machine_.shortest_transitions(plan.from, plan.to)->size());
        if (is_symmetric(plan.nodes)) family = PatternFamily::ss;
      }
    }
    cut_now.push_back({plan.nodes, plan.to, pieces, family});
  }

  // 1b. A crack through a face between two progressive tets must open there: a core tet holding
  // a cut edge of such a face (front point on it) is cut progressively too, or the crack would be
  // pinched along the slit from the joined edge point to the front point (README "Hybrid").
  if (hull_cutting_ == HullCutting::progressive) promote_core_tets(hull_rebuild);
  // 2. The edge points that open now (cut edges no waiting tet holds any more, unless opening
  // them would pinch the crack), then the vertices that snap now (their crossed edges lose their
  // points).
  std::set<int> relabel;  // cut tets to build again: a point opened or a vertex snapped
  std::set<fem::EdgeKey> held;  // edges a waiting (non-progressive) tet holds joined
  for (const auto& [key, tet] : waiting_) {
    if (tet.progressive) continue;
    const CutState& state = catalog.at(tet.state).state;
    for (int e = 0; e < 6; ++e)
      if (state.edge_is_cut(e)) held.insert(fem::edge_key_of(tet.nodes, e));
  }
  std::set<fem::EdgeKey> opening;
  for (const auto& [edge, node] : joined_)
    if (!held.count(edge)) opening.insert(edge);
  // Edges the cut tets, and the progressive (hull) tets of the hybrid, cut that no waiting core
  // tet holds open at once.
  const auto open_unheld = [&](const fem::TetNodes& nodes, StateId id) {
    const CutState& state = catalog.at(id).state;
    for (int e = 0; e < 6; ++e) {
      const fem::EdgeKey edge = fem::edge_key_of(nodes, e);
      if (state.edge_is_cut(e) && !held.count(edge) && !opened_.count(edge) &&
          !cut_at_vertex_.count(edge))
        opening.insert(edge);
    }
  };
  for (const CutTet& tet : cut_now) open_unheld(tet.nodes, tet.state);
  for (const auto& [key, tet] : waiting_)
    if (tet.progressive) open_unheld(tet.nodes, tet.state);
  // The hull's front nodes follow the blade (hybrid; not on withdrawal: they become crack tips).
  // Before the openings are chosen: the prediction below reads the front nodes.
  if (fronts && hull_cutting_ != HullCutting::non_progressive) update_hull_fronts(*fronts, report);
  // Points that would pinch the crack wait (not on withdrawal: then everything opens).
  if (fronts) opening = manifold_openings(opening, cut_now, report);
  if (snap_threshold_ > 0.0) {
    decide_snaps(cut_now, opening, relabel, report);
    // A crossed edge at a vertex that snapped now has lost its point (and any joined node made
    // for it, left unused): nothing to open.
    std::erase_if(opening, [&](const fem::EdgeKey& edge) { return cut_at_vertex_.count(edge) > 0; });
  }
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
  for (const auto& [key, tet] : waiting_) {
    if (!tet.progressive) continue;
    const CutState& state = catalog.at(tet.state).state;
    for (int e = 0; e < 6; ++e)
      if (state.edge_is_cut(e) && opening.count(fem::edge_key_of(tet.nodes, e)))
        hull_rebuild.insert(key);
  }

  // 3. Re-label the cut tets whose points opened (same sub-tets, the other side's copies).
  for (int key : relabel) {
    CutTet tet = unopened_.at(key);
    unopened_.erase(key);
    tet.pieces = replace(tet.pieces, cut_pieces(tet, report), report);
    keep_if_unopened(tet);
  }
  // 4. The tets the blade has left: their end pattern (points joined where a tet still waits).
  for (CutTet& tet : cut_now) {
    tet.pieces = replace(tet.pieces, cut_pieces(tet, report), report);
    keep_if_unopened(tet);
  }
  // 5. Hull tets of the hybrid under a new SS pattern, then waiting core tets split where cut
  // neighbours split their edges and hull neighbours their faces.
  for (int key : hull_rebuild) {
    WaitingTet& tet = waiting_.at(key);
    derived_.release_centres(tet.nodes);
    const auto node_of = [&](const MeshPatternNode& node) { return node_for(node, report); };
    const std::vector<fem::TetNodes> pieces =
        derived_.sub_tets(progressive_pattern(tet.nodes, tet.state), tet.nodes, node_of, mesh_, grid_, report.change);
    if (pieces.size() == 1 && pieces.front() == tet.nodes && tet.pieces.size() == 1 &&
        mesh_.tet(tet.pieces.front()) == tet.nodes)
      continue;  // still whole (a notch within one face)
    tet.pieces = replace(tet.pieces, pieces, report);
    for (fem::TetId t : tet.pieces) waiting_of_piece_[t] = key;
  }
  refine_waiting_tets(report);
  release_finished_tets();
  report.counters.points_moved_inside =
      detail::settle_cut_points(mesh_, grid_, front_nodes_, edge_parameter_, edge_copies_, &joined_, derived_, report);

  report.counters.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  totals_ += report.counters;
}

void NonProgressiveCutter::promote_core_tets(std::set<int>& hull_rebuild) {
  const StateCatalog& catalog = machine_.catalog();
  for (bool changed = true; changed;) {
    changed = false;
    std::map<fem::FaceKey, std::vector<int>> tets_of_face;
    std::map<fem::EdgeKey, std::vector<int>> core_tets_of_edge;
    for (const auto& [key, tet] : waiting_) {
      const CutState& state = catalog.at(tet.state).state;
      for (int f = 0; f < 4; ++f) tets_of_face[fem::face_key_of(tet.nodes, f)].push_back(key);
      if (!tet.progressive)
        for (int e = 0; e < 6; ++e)
          if (state.edge_is_cut(e)) core_tets_of_edge[fem::edge_key_of(tet.nodes, e)].push_back(key);
    }
    for (const auto& [face, keys] : tets_of_face) {
      if (keys.size() != 2 || !waiting_.at(keys[0]).progressive || !waiting_.at(keys[1]).progressive)
        continue;
      const WaitingTet& tet = waiting_.at(keys[0]);
      const CutState& state = catalog.at(tet.state).state;
      int local_face = 0;
      while (fem::face_key_of(tet.nodes, local_face) != face) ++local_face;
      if (!state.front_points[static_cast<std::size_t>(local_face)]) continue;
      for (int e = 0; e < 6; ++e) {
        const auto [a, b] = fem::kLocalEdgeVertices[static_cast<std::size_t>(e)];
        if (a == local_face || b == local_face || !state.edge_is_cut(e)) continue;  // not on the face
        const auto holders = core_tets_of_edge.find(fem::edge_key_of(tet.nodes, e));
        if (holders == core_tets_of_edge.end()) continue;
        for (int key : holders->second) {
          WaitingTet& core = waiting_.at(key);
          if (core.progressive) continue;
          core.progressive = true;
          hull_rebuild.insert(key);
          ++promoted_;
          changed = true;
        }
      }
    }
  }
}

bool NonProgressiveCutter::is_hull(std::span<const fem::NodeId> nodes) const {
  return detail::touches_surface(nodes, original_surface_);
}

bool NonProgressiveCutter::is_progressive(std::span<const fem::NodeId> nodes) const {
  return hull_cutting_ == HullCutting::everywhere ||
         (hull_cutting_ == HullCutting::progressive && is_hull(nodes));
}

bool NonProgressiveCutter::is_symmetric(const fem::TetNodes& nodes) const {
  return faces_ == FaceRule::chord_midpoint && is_progressive(nodes);
}

// The hybrid bisects the faces with a vertex on the original surface (only hull tets have them, so
// its core keeps MES); cutting every tet progressively bisects them all, as ProgressiveCutter does.
std::uint8_t NonProgressiveCutter::bisected_faces(const fem::TetNodes& nodes) const {
  if (hull_cutting_ == HullCutting::everywhere) return kAllFaces;
  std::uint8_t faces = 0;
  for (int v = 0; v < 4; ++v)
    if (is_hull(std::span(&nodes[static_cast<std::size_t>(v)], 1)))
      faces = static_cast<std::uint8_t>(faces | (kAllFaces & ~(1u << v)));  // every face but v's opposite
  return faces;
}

const SubdivisionPattern& NonProgressiveCutter::progressive_pattern(const fem::TetNodes& nodes,
                                                                     StateId state) const {
  const CutState& cut = machine_.catalog().at(state).state;
  if (is_symmetric(nodes)) return ss_pattern(cut, nodes, FaceRule::chord_midpoint, bisected_faces(nodes));
  return ss_pattern(cut, nodes);
}

const SubdivisionPattern& NonProgressiveCutter::end_pattern(const fem::TetNodes& nodes, StateId end_state,
                                                             PatternFamily family) const {
  const CutState& cut = machine_.catalog().at(end_state).state;
  if (is_symmetric(nodes)) return pattern(family, cut, nodes, FaceRule::chord_midpoint, bisected_faces(nodes));
  if (family != PatternFamily::mes)
    throw std::logic_error("NonProgressiveCutter: an SS end pattern for " + detail::tet_text(nodes) +
                           ", which is not a symmetric hull tet");
  return mes_pattern(cut, nodes);
}

// The front nodes the hull tets' SS patterns use: made where new, moved with the blade where they
// exist, dropped where no hull tet uses them any more (left unused, as ProgressiveCutter does).
void NonProgressiveCutter::update_hull_fronts(const std::map<fem::FaceKey, detail::FrontPoint>& fronts,
                                              CutStepReport& report) {
  std::set<fem::FaceKey> needed;
  for (const auto& [key, tet] : waiting_) {
    if (!tet.progressive) continue;
    for (const auto& sub_tet : progressive_pattern(tet.nodes, tet.state).tets)
      for (const PatternNode& node : sub_tet)
        if (node.kind == PatternNodeKind::face_point) needed.insert(mesh_node(node, tet.nodes).face);
  }
  std::map<fem::FaceKey, fem::NodeId> kept;
  for (const fem::FaceKey& face : needed) {
    const auto front = fronts.find(face);
    const auto existing = front_nodes_.find(face);
    std::array<double, 3> weights{};
    fem::Vec3 current_point;
    if (front != fronts.end()) {
      weights = front->second.weights;
      current_point = front->second.position;
    } else {
      // A tet the tissue moved off the blade keeps its last front.
      weights = last_fronts_.at(face);
      current_point = detail::interpolate(grid_.positions(), face.nodes, weights);
    }
    const fem::Vec3 rest = detail::interpolate(mesh_.rest_positions(), face.nodes, weights);
    const auto& [a, b, c] = face.nodes;
    CutNode placed{fem::kInvalidNode, PatternNodeKind::face_point, {a, b, c}, weights,
                   fem::kInvalidNode};
    if (existing != front_nodes_.end()) {
      kept.emplace(face, existing->second);
      // Not followed: a tet the tissue moved off the blade, or a front that stays put (the
      // path of the blade's tip, cut_trail.h, or a paused blade).
      if (front == fronts.end() || mesh_.rest_position(existing->second) == rest) continue;
      mesh_.set_rest_position(existing->second, rest);
      grid_.move_node(mesh_, existing->second, current_point);
      placed.node = existing->second;
      report.change.moved_nodes.push_back(placed);
    } else {
      kept.emplace(face, add_node(placed, rest, current_point, report));
    }
  }
  front_nodes_.swap(kept);
}

// Cut tets kept only because a vertex was a snap candidate are finished once the candidate is
// gone (snapped, or refused: refused snaps re-pattern nothing, so no other step would look at
// them again and a later cut through them would be refused as unfinished).
void NonProgressiveCutter::release_finished_tets() {
  for (auto it = unopened_.begin(); it != unopened_.end();) {
    const CutTet& tet = it->second;
    if (is_pending(tet)) {
      ++it;
      continue;
    }
    for (fem::TetId t : tet.pieces) unopened_of_piece_.erase(t);
    if (snap_threshold_ > 0.0) finished_.insert(tet.nodes.begin(), tet.nodes.end());
    it = unopened_.erase(it);
  }
}

// A cut tet is not finished while a point of it is joined or a vertex of it may still snap.
void NonProgressiveCutter::retire_finished_snaps() {
  if (snapped_copy_.empty()) return;
  std::set<fem::NodeId> tracked;
  for (const auto& [key, tet] : waiting_) tracked.insert(tet.nodes.begin(), tet.nodes.end());
  for (const auto& [key, tet] : unopened_) tracked.insert(tet.nodes.begin(), tet.nodes.end());
  // The crossed edges at a retired vertex stay in the cut data (and in cut_at_vertex_): no live
  // tet holds them any more, as every tet around such an edge was re-patterned by the snap,
  // with the copy on the far side.
  for (auto snap = snapped_copy_.begin(); snap != snapped_copy_.end();) {
    const auto [vertex, copy] = *snap;
    if (tracked.count(vertex) || tracked.count(copy)) {
      ++snap;
      continue;
    }
    snapped_.erase(vertex);
    snap = snapped_copy_.erase(snap);
  }
}

bool NonProgressiveCutter::is_pending(const CutTet& tet) const {
  return has_joined_edge(tet.nodes, tet.state) ||
         std::any_of(tet.nodes.begin(), tet.nodes.end(), [&](fem::NodeId n) { return snap_candidates_.count(n) > 0; });
}

void NonProgressiveCutter::keep_if_unopened(const CutTet& tet) {
  if (!is_pending(tet)) {  // finished: its pieces are ordinary
    if (snap_threshold_ > 0.0) finished_.insert(tet.nodes.begin(), tet.nodes.end());
    return;
  }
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
    if (tet.progressive) continue;
    const CutState& state = catalog.at(tet.state).state;
    std::uint8_t mask = 0, face_mask = 0;
    std::vector<EdgeSplit> splits;
    std::vector<FaceSplit> face_splits;
    for (int e = 0; e < 6; ++e) {
      const fem::EdgeKey edge = fem::edge_key_of(tet.nodes, e);
      const auto joined = joined_.find(edge);
      if (!state.edge_is_cut(e) || joined == joined_.end()) continue;
      mask = static_cast<std::uint8_t>(mask | 1u << e);
      splits.push_back({edge, joined->second});
    }
    for (int f = 0; f < 4; ++f) {
      const fem::FaceKey face = fem::face_key_of(tet.nodes, f);
      const auto front = front_nodes_.find(face);
      if (front == front_nodes_.end()) continue;
      face_mask = static_cast<std::uint8_t>(face_mask | 1u << f);
      face_splits.push_back({face, front->second});
    }
    if (mask == tet.refined_edges && face_mask == tet.refined_faces) continue;
    if (tet.refined_edges != 0 || tet.refined_faces != 0) ++report.counters.temporary_deletions;
    ++report.counters.conformity_refinements;
    tet.pieces = replace(tet.pieces, refine_at_points(tet.nodes, face_splits, splits), report);
    for (fem::TetId t : tet.pieces) waiting_of_piece_[t] = key;
    tet.refined_edges = mask;
    tet.refined_faces = face_mask;
  }
}

bool NonProgressiveCutter::is_crossed(fem::NodeId a, fem::NodeId b) const {
  return edge_parameter_.count(fem::make_edge_key(a, b)) > 0;
}

// Per local vertex: 0 on the cut (snapped), else +1 / -1 by the crossings from the first vertex
// off the cut (a crossed edge joins the two sides).
std::array<int, 4> NonProgressiveCutter::sides_of(const fem::TetNodes& nodes) const {
  std::array<int, 4> side{};
  int reference = -1;
  for (int v = 0; v < 4; ++v) {
    const fem::NodeId n = nodes[static_cast<std::size_t>(v)];
    if (snapped_.count(n)) continue;
    if (reference < 0) reference = v;
    side[static_cast<std::size_t>(v)] =
        v == reference || !is_crossed(nodes[static_cast<std::size_t>(reference)], n) ? 1 : -1;
  }
  return side;
}

namespace {

int local_edge(int a, int b) {
  for (int e = 0; e < 6; ++e) {
    const auto [x, y] = fem::kLocalEdgeVertices[static_cast<std::size_t>(e)];
    if ((x == a && y == b) || (x == b && y == a)) return e;
  }
  throw std::logic_error("local_edge: not an edge");
}

// Corners and edge points of a tet at `positions` (snapped_cut_pattern's layout); `moved` and
// `moved_to` override one node's position (a snap being tried).
std::array<fem::Vec3, 10> pattern_positions(const fem::TetNodes& nodes,
                                            std::span<const fem::Vec3> positions,
                                            const std::map<fem::EdgeKey, double>& edge_parameter,
                                            fem::NodeId moved, const fem::Vec3& moved_to) {
  const auto at = [&](fem::NodeId n) -> fem::Vec3 {
    return n == moved ? moved_to : positions[static_cast<std::size_t>(n)];
  };
  std::array<fem::Vec3, 10> out;
  for (int v = 0; v < 4; ++v) out[static_cast<std::size_t>(v)] = at(nodes[static_cast<std::size_t>(v)]);
  for (int e = 0; e < 6; ++e) {
    const fem::EdgeKey edge = fem::edge_key_of(nodes, e);
    const auto found = edge_parameter.find(edge);
    const double t = found == edge_parameter.end() ? 0.5 : found->second;
    out[static_cast<std::size_t>(4 + e)] = (1 - t) * at(edge.nodes[0]) + t * at(edge.nodes[1]);
  }
  return out;
}

}  // namespace

void NonProgressiveCutter::decide_snaps(const std::vector<CutTet>& cut_now,
                                        const std::set<fem::EdgeKey>& opening, std::set<int>& relabel,
                                        CutStepReport& report) {
  const StateCatalog& catalog = machine_.catalog();
  std::set<fem::NodeId> held, partial;
  for (const auto& [key, tet] : waiting_)
    for (fem::NodeId n : tet.nodes) held.insert(n);
  const auto note_partial = [&](const fem::TetNodes& nodes, StateId state) {
    if (catalog.class_of(state).phase == CutPhase::partial)
      for (fem::NodeId n : nodes) partial.insert(n);
  };
  for (const CutTet& tet : cut_now) note_partial(tet.nodes, tet.state);
  for (const auto& [key, tet] : unopened_) note_partial(tet.nodes, tet.state);

  // Ready: no tet around the vertex waits, and every point of the cut tets around it is open
  // (before or in this step). The snap opens the crack at z at once (z and its copy), so a point
  // still joined in a tet around z would be left between two open crack triangles: a pinch
  // (README "Snapping").
  std::set<fem::NodeId> near_joined;  // vertices of cut tets with a point that stays joined
  const auto note_joined = [&](const fem::TetNodes& nodes, StateId state) {
    const CutState& cut = catalog.at(state).state;
    for (int e = 0; e < 6; ++e) {
      const fem::EdgeKey edge = fem::edge_key_of(nodes, e);
      if (cut.edge_is_cut(e) && !opened_.count(edge) && !opening.count(edge) && !cut_at_vertex_.count(edge)) {
        near_joined.insert(nodes.begin(), nodes.end());
        return;
      }
    }
  };
  for (const CutTet& tet : cut_now) note_joined(tet.nodes, tet.state);
  for (const auto& [key, tet] : unopened_) note_joined(tet.nodes, tet.state);
  std::vector<fem::NodeId> ready;
  for (const auto& [vertex, crossings] : snap_candidates_)
    if (!held.count(vertex) && !near_joined.count(vertex)) ready.push_back(vertex);
  for (const fem::NodeId z : ready) {
    std::vector<std::pair<fem::EdgeKey, double>> crossings = snap_candidates_.at(z);
    snap_candidates_.erase(z);
    std::erase_if(crossings, [&](const auto& crossing) {
      const auto [a, b] = crossing.first.nodes;
      return cut_at_vertex_.count(crossing.first) || snapped_.count(a == z ? b : a);
    });
    if (crossings.empty() || partial.count(z)) {
      ++report.counters.snaps_refused;
      continue;
    }
    const auto nearest = *std::min_element(crossings.begin(), crossings.end(),
                                           [](const auto& x, const auto& y) { return x.second < y.second; });
    const auto [a, b] = nearest.first.nodes;
    const fem::NodeId far = a == z ? b : a;
    const double f = nearest.second;  // from z towards far
    const std::span<const fem::Vec3> current = grid_.positions();
    const fem::Vec3 rest_target = (1 - f) * mesh_.rest_position(z) + f * mesh_.rest_position(far);
    const fem::Vec3 current_target = (1 - f) * current[static_cast<std::size_t>(z)] +
                                     f * current[static_cast<std::size_t>(far)];

    // The tets around z: cut ones (records of this cut and tets cut now) get the snapped
    // pattern, the others keep their nodes with z moved.
    std::vector<std::pair<fem::TetNodes, const CutTet*>> around;  // nodes, the cut tet (or null)
    std::vector<OpeningPrediction::TrackedTet> cut_around;  // the cut ones, for the manifold check
    std::set<fem::TetId> pieces_of_cut;
    const auto note_cut = [&](const CutTet& tet) {
      if (!std::count(tet.nodes.begin(), tet.nodes.end(), z)) return;
      around.emplace_back(tet.nodes, &tet);
      cut_around.push_back({tet.nodes, tet.state, OpeningPrediction::Pattern::cut, tet.pieces, tet.family});
      pieces_of_cut.insert(tet.pieces.begin(), tet.pieces.end());
    };
    for (const auto& [key, tet] : unopened_) note_cut(tet);
    for (const CutTet& tet : cut_now) note_cut(tet);
    for (fem::TetId t : mesh_.tets_of_node(z))
      if (!pieces_of_cut.count(t)) around.emplace_back(mesh_.tet(t), nullptr);
    // A cut tet whose other three vertices are on the cut already would be flat with z there.
    const bool flattens = std::any_of(around.begin(), around.end(), [&](const auto& tet) {
      return tet.second != nullptr && std::count_if(tet.first.begin(), tet.first.end(), [&](fem::NodeId n) {
                             return n != z && snapped_.count(n) > 0;
                           }) == 3;
    });
    if (flattens) {
      ++report.counters.snaps_refused;
      continue;
    }
    // The worst tet around z without the snap (the sub-tets the cut tets get) and with it, in
    // the rest shape; every tet must stay positive in both shapes. The snapped pattern orders each
    // sub-tet's nodes by its sign, so a sub-tet folded over (z moved past a face of its cut tet)
    // would look positive too: a cut tet must also stay positive itself and its sub-tets must
    // fill it exactly (their volumes sum to its volume up to rounding, 1e-9 relative: a fold
    // counts the folded part twice).
    const auto worst = [&](std::span<const fem::Vec3> shape, fem::NodeId moved,
                           const fem::Vec3& moved_to, bool& positive) {
      constexpr double kFillTolerance = 1e-9;
      double quality = 1.0;
      for (const auto& [nodes, cut] : around) {
        const auto positions = pattern_positions(nodes, shape, edge_parameter_, moved, moved_to);
        const fem::TetQuality whole = fem::tet_quality(positions[0], positions[1], positions[2], positions[3]);
        double sub_volume = 0.0;
        for (const auto& c : cut ? sub_tet_corners(*cut, positions)
                                 : std::vector<std::array<fem::Vec3, 4>>{
                                       {positions[0], positions[1], positions[2], positions[3]}}) {
          const fem::TetQuality q = fem::tet_quality(c[0], c[1], c[2], c[3]);
          positive = positive && q.signed_volume > 0.0;
          quality = std::min(quality, q.mean_ratio);
          sub_volume += q.signed_volume;
        }
        positive = positive && whole.signed_volume > 0.0 &&
                   std::abs(sub_volume - whole.signed_volume) <= kFillTolerance * whole.signed_volume;
      }
      return quality;
    };
    bool unused = true;
    const double before = worst(mesh_.rest_positions(), fem::kInvalidNode, rest_target, unused);
    snapped_.insert(z);  // tried: sides and patterns now see z on the cut
    bool accepted = true;
    const double after = worst(mesh_.rest_positions(), z, rest_target, accepted);
    worst(current, z, current_target, accepted);
    accepted = accepted && after >= std::min(kSnapQualityFloor, before);
    if (accepted) {
      // The snap opens the crack at z (z and its copy): refused if that would leave either with
      // boundary faces in two fans, e.g. a surface vertex whose side of the cut is two wedges.
      const auto provisional_copy = static_cast<fem::NodeId>(mesh_.num_nodes());
      // The patterns name z's copy through snapped_copy_: the provisional one is there only
      // while the prediction runs, whichever way it ends.
      struct ProvisionalCopy {
        std::map<fem::NodeId, fem::NodeId>& copies;
        fem::NodeId vertex;
        ~ProvisionalCopy() { copies.erase(vertex); }
      } const provisional{snapped_copy_, z};
      snapped_copy_[z] = provisional_copy;
      OpeningPrediction prediction(*this, std::move(cut_around), z, provisional_copy);
      accepted = prediction.defects_at_nodes(opening, {z, provisional_copy}) == 0;
    }
    if (!accepted) {
      snapped_.erase(z);
      ++report.counters.snaps_refused;
      continue;
    }
    // Commit: z moves onto the cut (rest and current), its crossed edges lose their points, and
    // it gets a copy for the far side, placed like z itself.
    const CutNode placement{z, PatternNodeKind::edge_point, {z, far, fem::kInvalidNode},
                            {1 - f, f, 0.0}, z};
    report.change.moved_nodes.push_back(placement);
    mesh_.set_rest_position(z, rest_target);
    grid_.move_node(mesh_, z, current_target);
    CutNode copy = placement;
    copy.node = fem::kInvalidNode;
    snapped_copy_[z] = add_node(copy, rest_target, current_target, report);
    for (const auto& [edge, parameter] : edge_parameter_) {
      (void)parameter;
      if (edge.nodes[0] != z && edge.nodes[1] != z) continue;
      cut_at_vertex_.insert(edge);
      joined_.erase(edge);  // its node, if made, is left unused
      edge_copies_.erase({edge, edge.nodes[0]});
      edge_copies_.erase({edge, edge.nodes[1]});
    }
    for (const auto& [key, tet] : unopened_)
      if (std::count(tet.nodes.begin(), tet.nodes.end(), z)) relabel.insert(key);
    ++report.counters.snapped_vertices;
  }
}

std::vector<std::array<fem::Vec3, 4>> NonProgressiveCutter::sub_tet_corners(
    const CutTet& tet, const std::array<fem::Vec3, 10>& positions) const {
  const fem::TetNodes& nodes = tet.nodes;
  std::vector<std::array<fem::Vec3, 4>> tets;
  if (has_snapped_vertex(nodes)) {
    const SnappedCutPattern pattern =
        snapped_cut_pattern(nodes, sides_of(nodes), std::span<const fem::Vec3, 10>(positions));
    for (const auto& sub_tet : pattern.tets) {
      std::array<fem::Vec3, 4> corners;
      for (std::size_t k = 0; k < 4; ++k) {
        const SnappedNode& node = sub_tet[k];
        corners[k] = node.kind == SnappedNodeKind::edge_point
                         ? positions[static_cast<std::size_t>(4 + local_edge(node.a, node.b))]
                         : positions[static_cast<std::size_t>(node.a)];
      }
      tets.push_back(corners);
    }
    // The chords a symmetric hull tet bisects (cut_pieces), by position: both sides' copies of an
    // edge point lie at one place, and a sub-tet holds one side's.
    for (const ChordHalf& half : snapped_chord_halves(nodes)) {
      const auto place = [&](const MeshPatternNode& end) {
        const auto [a, b] = end.edge.nodes;
        const int la = static_cast<int>(std::find(nodes.begin(), nodes.end(), a) - nodes.begin());
        const int lb = static_cast<int>(std::find(nodes.begin(), nodes.end(), b) - nodes.begin());
        return positions[static_cast<std::size_t>(4 + local_edge(la, lb))];
      };
      const fem::Vec3 a = place(half.ends[0]), b = place(half.ends[1]);
      detail::bisect_tets(tets, a, b, fem::Vec3(0.5 * (a + b)));
    }
    return tets;
  }
  // Its end pattern; face midpoints and centres at the mean of their parents (edge points).
  const SubdivisionPattern& pattern = end_pattern(nodes, tet.state, tet.family);
  const auto cut_point = [&](const PatternNode& node) -> fem::Vec3 {
    if (node.kind == PatternNodeKind::vertex) return positions[static_cast<std::size_t>(node.a)];
    if (node.kind == PatternNodeKind::edge_point) return positions[static_cast<std::size_t>(4 + node.edge())];
    // A face point: a partial cut does not snap.
    throw std::logic_error("NonProgressiveCutter::sub_tet_corners: no place for " + to_string(node));
  };
  const auto place = [&](const PatternNode& node) -> fem::Vec3 {
    for (const DerivedNode& derived : pattern.derived)
      if (derived.node == node) {
        fem::Vec3 mean = fem::Vec3::Zero();
        for (const PatternNode& parent : derived.parents) mean += cut_point(parent);
        return mean / static_cast<double>(derived.parents.size());
      }
    return cut_point(node);
  };
  for (const auto& sub_tet : pattern.tets) {
    std::array<fem::Vec3, 4> corners;
    for (std::size_t k = 0; k < 4; ++k) corners[k] = place(sub_tet[k]);
    tets.push_back(corners);
  }
  return tets;
}

bool NonProgressiveCutter::has_snapped_vertex(const fem::TetNodes& nodes) const {
  return std::any_of(nodes.begin(), nodes.end(), [&](fem::NodeId n) { return snapped_.count(n) > 0; });
}

std::vector<std::array<MeshPatternNode, 4>> NonProgressiveCutter::snapped_pattern(const fem::TetNodes& nodes) const {
  std::vector<std::array<MeshPatternNode, 4>> tets;
  const auto positions = pattern_positions(nodes, mesh_.rest_positions(), edge_parameter_,
                                           fem::kInvalidNode, fem::Vec3::Zero());
  const SnappedCutPattern pattern =
      snapped_cut_pattern(nodes, sides_of(nodes), std::span<const fem::Vec3, 10>(positions));
  for (const auto& sub_tet : pattern.tets) {
    std::array<MeshPatternNode, 4> named;
    for (std::size_t k = 0; k < 4; ++k) {
      const SnappedNode& node = sub_tet[k];
      const fem::NodeId a = nodes[static_cast<std::size_t>(node.a)];
      switch (node.kind) {
        case SnappedNodeKind::vertex:
          named[k] = {PatternNodeKind::vertex, a, {}, {}};
          break;
        case SnappedNodeKind::vertex_on_cut:
          // The copy for the side its crossed edges lead to; z itself on its own side.
          named[k] = {PatternNodeKind::vertex,
                      is_crossed(a, nodes[static_cast<std::size_t>(node.b)]) ? snapped_copy_.at(a) : a,
                      {}, {}};
          break;
        case SnappedNodeKind::edge_point:
          named[k] = {PatternNodeKind::edge_point, a,
                      fem::make_edge_key(a, nodes[static_cast<std::size_t>(node.b)]), {}};
          break;
      }
    }
    tets.push_back(named);
  }
  return tets;
}

std::vector<NonProgressiveCutter::ChordHalf> NonProgressiveCutter::snapped_chord_halves(
    const fem::TetNodes& nodes) const {
  std::vector<ChordHalf> halves;
  if (!is_symmetric(nodes)) return halves;
  const std::uint8_t bisected = bisected_faces(nodes);
  // An edge at a snapped vertex has no point (also while a snap is tried, before its crossed
  // edges move to cut_at_vertex_).
  const auto has_point = [&](int a, int b) {
    const fem::NodeId na = nodes[static_cast<std::size_t>(a)], nb = nodes[static_cast<std::size_t>(b)];
    const fem::EdgeKey edge = fem::make_edge_key(na, nb);
    return edge_parameter_.count(edge) > 0 && !cut_at_vertex_.count(edge) && !snapped_.count(na) &&
           !snapped_.count(nb);
  };
  for (int f = 0; f < 4; ++f) {
    if ((bisected >> f & 1u) == 0) continue;
    std::array<int, 3> face{};
    for (int v = 0, k = 0; v < 4; ++v)
      if (v != f) face[static_cast<std::size_t>(k++)] = v;
    for (int k = 0; k < 3; ++k) {
      const int c = face[static_cast<std::size_t>(k)], p = face[static_cast<std::size_t>((k + 1) % 3)],
                q = face[static_cast<std::size_t>((k + 2) % 3)];
      if (!has_point(c, p) || !has_point(c, q) || has_point(p, q)) continue;
      const auto id = [&](int v) { return nodes[static_cast<std::size_t>(v)]; };
      const fem::FaceKey key = fem::face_key_of(nodes, f);
      const fem::EdgeKey cp = fem::make_edge_key(id(c), id(p)), cq = fem::make_edge_key(id(c), id(q));
      const auto copy = [&](int side, const fem::EdgeKey& edge) {
        return MeshPatternNode{PatternNodeKind::edge_point, id(side), edge, {}};
      };
      const auto midpoint = [&](fem::NodeId side) {
        return MeshPatternNode{PatternNodeKind::face_midpoint, side, {}, key};
      };
      halves.push_back({{copy(c, cp), copy(c, cq)}, midpoint(id(c))});
      halves.push_back({{copy(p, cp), copy(q, cq)}, midpoint(std::min(id(p), id(q)))});
    }
  }
  return halves;
}

std::vector<fem::TetNodes> NonProgressiveCutter::cut_pieces(const CutTet& tet, CutStepReport& report) {
  derived_.release_centres(tet.nodes);  // its old pattern's, if it had any
  return resolve_cut_pieces(
      tet.nodes, tet.state, tet.family, [&](const MeshPatternNode& node) { return node_for(node, report); },
      [&](const MeshPatternNode& key, std::span<const fem::NodeId> parents) {
        return derived_.make(key, parents, mesh_, grid_, report.change);
      });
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
    case PatternNodeKind::face_midpoint:
    case PatternNodeKind::centre:
      throw std::logic_error("NonProgressiveCutter::node_for: derived nodes are named by DerivedNodes::sub_tets");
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
