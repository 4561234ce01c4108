#include "step_observation.h"

#include "softcut/cutting/segment_triangle.h"

#include <algorithm>
#include <bit>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>

namespace softcut::cutting::detail {
namespace {

// The cut a tet with `nodes` holds: its edges cut before or in this step, this step's fronts.
CutState held_cut(const fem::TetNodes& nodes, const std::map<fem::EdgeKey, double>& cut_edges,
                  const std::map<fem::EdgeKey, double>& new_edges, const StepObservation& observation) {
  CutState cut;
  for (int e = 0; e < 6; ++e) {
    const fem::EdgeKey edge = fem::edge_key_of(nodes, e);
    if (cut_edges.count(edge) || new_edges.count(edge))
      cut.cut_edges = static_cast<std::uint8_t>(cut.cut_edges | 1u << e);
  }
  for (int f = 0; f < 4; ++f) {
    const fem::FaceKey face = fem::face_key_of(nodes, f);
    if (observation.masked.count(face)) continue;
    if (observation.fronts.count(face)) cut.front_points[static_cast<std::size_t>(f)] = 1;
    if (observation.notches.count(face)) cut.front_points[static_cast<std::size_t>(f)] = 2;
  }
  drop_notches_beside_other_cuts(cut);
  cut.tool_inside = cut.front_point_count() > 0;
  return cut;
}

// Distance from p to the triangle (a, b, c): the closest point by the Voronoi regions of its
// vertices, edges and face (Ericson, Real-Time Collision Detection, 2005, section 5.1.5).
double distance_to_triangle(const fem::Vec3& p, const fem::Vec3& a, const fem::Vec3& b,
                            const fem::Vec3& c) {
  const fem::Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return ap.norm();
  const fem::Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const fem::Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0)
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  const double denominator = va + vb + vc;
  if (!(denominator > 0.0)) return std::min({ap.norm(), bp.norm(), cp.norm()});  // flat triangle
  return (p - (a + vb / denominator * ab + vc / denominator * ac)).norm();
}

double distance_to_surface(const fem::Vec3& p, const SweptSurface& surface) {
  double nearest = std::numeric_limits<double>::infinity();
  for (const auto& [a, b, c] : surface.triangles)
    nearest = std::min(nearest, distance_to_triangle(p, a, b, c));
  return nearest;
}

// An uncut edge cut by reconcile_crossings: where, and what it costs.
struct ImpliedCrossing {
  double t = 0.5;
  double cost = 0.0;
};

ImpliedCrossing implied_crossing(std::span<const fem::Vec3> positions, const fem::EdgeKey& edge,
                                 const SweptSurface& surface) {
  const double d0 = distance_to_surface(positions[static_cast<std::size_t>(edge.nodes[0])], surface);
  const double d1 = distance_to_surface(positions[static_cast<std::size_t>(edge.nodes[1])], surface);
  // Where the line through the two ends would meet a surface at those distances on either side
  // of it: next to the end nearer the surface.
  // Kept kImpliedEndMargin of the edge from either end: the crack only has to pass the vertex on
  // the other side, and a point closer would make slivers for no gain.
  constexpr double kImpliedEndMargin = 0.15;
  const double t = d0 + d1 > 0.0 ? d0 / (d0 + d1) : 0.5;
  return {std::clamp(t, kImpliedEndMargin, 1.0 - kImpliedEndMargin), std::min(d0, d1)};
}

// Ordinary tets around `edge` that `observation` does not hold yet, added to it.
void observe_tets_around(StepObservation& observation, const fem::EdgeKey& edge, const fem::TetMesh& mesh,
                         const std::unordered_map<fem::TetId, int>& record_of_piece, const StateCatalog& catalog) {
  const auto [a, b] = edge.nodes;
  for (fem::TetId t : mesh.tets_of_node(a)) {
    const fem::TetNodes& nodes = mesh.tet(t);
    if (std::find(nodes.begin(), nodes.end(), b) == nodes.end() || record_of_piece.count(t)) continue;
    const bool seen = std::any_of(observation.tets.begin(), observation.tets.end(),
                                  [&](const ObservedTet& tet) { return tet.record < 0 && tet.ordinary == t; });
    if (!seen) observation.tets.push_back({-1, t, nodes, catalog.start(), {}});
  }
}

// The cutters' reading of a tet's cut: a state reachable from its last one; a tracked tet with no
// front and no new edge keeps its state (the tissue moved it off the blade).
bool reachable_from_last(const CutStateMachine& machine, const ObservedTet& tet, const CutState& cut) {
  const StateCatalog& catalog = machine.catalog();
  if (tet.record >= 0 && cut.front_point_count() == 0 && cut.cut_edges == catalog.at(tet.from).state.cut_edges)
    return true;
  const auto id = catalog.observe(cut);
  return id && machine.plan_step(tet.from, *id).kind != StepKind::unreachable;
}

}  // namespace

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
  // The caller's positions are checked; the mesh's own rest positions are finite already (the
  // mesh is validated when read, and cuts only interpolate), and scanning them every step would
  // make a step cost grow with the mesh.
  for (std::size_t n = 0; !at_rest && n < current_positions.size(); ++n)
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
                             const StateCatalog& catalog, const CutTrail& trail) {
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

  // 2. Cut data on the originals' edges and faces, once per key (exact decisions). The front
  // besides the cutting edge: the paths of the blade's ends (and a cut's first pose) near these
  // tets, and the faces the trail pierced in earlier steps.
  Eigen::AlignedBox3d near;
  near.setEmpty();
  for (const ObservedTet& tet : observation.tets)
    for (fem::NodeId n : tet.nodes) near.extend(current[static_cast<std::size_t>(n)]);
  std::vector<std::array<Vec3, 2>> sides = side_front(surface, /*first_pose=*/!trail.started);
  std::erase_if(sides, [&](const std::array<Vec3, 2>& segment) {
    return !Eigen::AlignedBox3d(segment[0].cwiseMin(segment[1]), segment[0].cwiseMax(segment[1])).intersects(near);
  });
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
      const FaceFront blade = front_crossings(current, face, surface.front);
      const FaceFront side = front_crossings(current, face, sides);
      const auto earlier = trail.faces.find(face);
      const int earlier_count = earlier == trail.faces.end() ? 0 : earlier->second.count;
      const int count = blade.crossings + side.crossings + earlier_count;
      if (side.crossings > 0) observation.trail_crossings.emplace(face, TrailCrossing{side.point.weights, side.crossings});
      if (count == 1) {
        FrontPoint point = blade.crossings ? blade.point : side.point;
        if (earlier_count) point = {interpolate(current, face.nodes, earlier->second.weights), earlier->second.weights};
        observation.fronts.emplace(face, point);
      }
      if (count == 2) observation.notches.insert(face);
      if (count > 2)
        throw std::runtime_error("cutting: the crack front pierces " + face_text(face) + " " +
                                 std::to_string(count) + " times");
    }
  }

  // 3. The cut each tet now holds.
  for (ObservedTet& tet : observation.tets)
    tet.cut = held_cut(tet.nodes, cut_edges, observation.new_edges, observation);
  return observation;
}

void reconcile_crossings(StepObservation& observation, const CutStateMachine& machine,
                         const fem::TetMesh& mesh,
                         const std::unordered_map<fem::TetId, int>& record_of_piece,
                         const std::map<fem::EdgeKey, double>& cut_edges,
                         std::span<const fem::Vec3> positions, const SweptSurface& surface,
                         std::size_t first_cut_node) {
  const StateCatalog& catalog = machine.catalog();
  std::vector<ObservedTet>& tets = observation.tets;
  // The step's edge decisions under trial, and the edges toggled to reach them.
  struct Trial {
    std::map<fem::EdgeKey, double> new_edges;
    std::set<fem::EdgeKey> fixed;
  };
  const auto reachable = [&](const ObservedTet& tet, const CutState& cut) {
    return reachable_from_last(machine, tet, cut);
  };
  const auto acceptable = [&](const ObservedTet& tet, const Trial& trial) {
    return reachable(tet, held_cut(tet.nodes, cut_edges, trial.new_edges, observation));
  };
  // The usual step: every tet's observed cut (observe_step's) is reachable; nothing is copied.
  std::vector<int> unsettled;
  for (std::size_t i = 0; i < tets.size(); ++i)
    if (!reachable(tets[i], tets[i].cut)) unsettled.push_back(static_cast<int>(i));
  if (unsettled.empty()) return;

  std::map<fem::EdgeKey, std::vector<int>> tets_of_edge;
  const auto index = [&](std::size_t i) {
    for (int e = 0; e < 6; ++e) tets_of_edge[fem::edge_key_of(tets[i].nodes, e)].push_back(static_cast<int>(i));
  };
  for (std::size_t i = 0; i < tets.size(); ++i) index(i);
  // Ordinary tets around `edge` the grid did not bring (a toggled edge may lie off the strip).
  const auto bring_tets_around = [&](const fem::EdgeKey& edge) {
    const std::size_t before = tets.size();
    observe_tets_around(observation, edge, mesh, record_of_piece, catalog);
    for (std::size_t i = before; i < tets.size(); ++i) index(i);
  };
  // Where an uncut edge would be cut, and what it costs (memoised: the search asks again).
  std::map<fem::EdgeKey, ImpliedCrossing> implied;
  const auto implied_for = [&](const fem::EdgeKey& edge) {
    auto found = implied.find(edge);
    if (found == implied.end()) found = implied.emplace(edge, implied_crossing(positions, edge, surface)).first;
    return found->second;
  };

  // A vertex the bent surface passes on both sides moves to one side with the few edges around
  // it; a search that needs more is moving the crack, not mending it.
  constexpr std::size_t kMostToggles = 12;
  // Depth-first over the cheapest choices, tet by tet, until every tet a toggle touched holds a
  // reachable state; `budget` bounds the tets tried (an unresolvable step stays as observed).
  int budget = 400;
  const auto settle = [&](auto& self, Trial& trial, std::vector<int> pending) -> bool {
    const auto first = std::find_if(pending.begin(), pending.end(), [&](int i) {
      return !acceptable(tets[static_cast<std::size_t>(i)], trial);
    });
    if (first == pending.end()) return true;
    if (--budget < 0) return false;
    const fem::TetNodes nodes = tets[static_cast<std::size_t>(*first)].nodes;
    std::array<int, 6> local{};
    std::array<double, 6> cost{};
    int count = 0;
    for (int e = 0; e < 6; ++e) {
      const fem::EdgeKey edge = fem::edge_key_of(nodes, e);
      if (cut_edges.count(edge) || trial.fixed.count(edge)) continue;
      const auto crossing = trial.new_edges.find(edge);
      // A node a cut made lies on the crack: a point implied next to it would lay a second
      // sheet along the first (a pinched crack).
      const bool on_crack = static_cast<std::size_t>(edge.nodes[0]) >= first_cut_node ||
                            static_cast<std::size_t>(edge.nodes[1]) >= first_cut_node;
      if (crossing == trial.new_edges.end() && on_crack) continue;
      const double length = (positions[static_cast<std::size_t>(edge.nodes[1])] -
                             positions[static_cast<std::size_t>(edge.nodes[0])]).norm();
      cost[static_cast<std::size_t>(count)] =
          crossing != trial.new_edges.end()
              ? std::min(crossing->second, 1.0 - crossing->second) * length
              : implied_for(edge).cost;
      local[static_cast<std::size_t>(count++)] = e;
    }
    struct Choice {
      unsigned edges;
      double cost;
    };
    std::vector<Choice> choices;
    for (unsigned choice = 1; choice < (1u << count); ++choice) {
      Trial toggled{trial.new_edges, {}};
      double total = 0.0;
      for (int k = 0; k < count; ++k)
        if (choice >> k & 1u) {
          const fem::EdgeKey edge = fem::edge_key_of(nodes, local[static_cast<std::size_t>(k)]);
          if (!toggled.new_edges.erase(edge)) toggled.new_edges.emplace(edge, implied_for(edge).t);
          total += cost[static_cast<std::size_t>(k)];
        }
      if (acceptable(tets[static_cast<std::size_t>(*first)], toggled)) choices.push_back({choice, total});
    }
    std::sort(choices.begin(), choices.end(), [](const Choice& a, const Choice& b) {
      return a.cost != b.cost ? a.cost < b.cost : std::popcount(a.edges) < std::popcount(b.edges);
    });
    for (const Choice& choice : choices) {
      if (trial.fixed.size() + static_cast<std::size_t>(std::popcount(choice.edges)) > kMostToggles) continue;
      Trial next = trial;
      std::vector<int> next_pending = pending;
      for (int k = 0; k < count; ++k) {
        if (!(choice.edges >> k & 1u)) continue;
        const fem::EdgeKey edge = fem::edge_key_of(nodes, local[static_cast<std::size_t>(k)]);
        if (!next.new_edges.erase(edge)) next.new_edges.emplace(edge, implied_for(edge).t);
        next.fixed.insert(edge);
        bring_tets_around(edge);
        const auto& around = tets_of_edge[edge];
        next_pending.insert(next_pending.end(), around.begin(), around.end());
      }
      if (self(self, next, std::move(next_pending))) {
        trial = std::move(next);
        return true;
      }
      if (budget < 0) return false;
    }
    return false;
  };
  Trial trial{observation.new_edges, {}};
  if (!settle(settle, trial, unsettled)) return;  // the cutter refuses the step, naming a tet
  observation.crossings_reconciled = static_cast<int>(trial.fixed.size());
  observation.new_edges = std::move(trial.new_edges);
  for (ObservedTet& tet : tets)
    tet.cut = held_cut(tet.nodes, cut_edges, observation.new_edges, observation);
}

namespace {

bool has_edge(const fem::TetNodes& nodes, const fem::EdgeKey& edge) {
  return std::find(nodes.begin(), nodes.end(), edge.nodes[0]) != nodes.end() &&
         std::find(nodes.begin(), nodes.end(), edge.nodes[1]) != nodes.end();
}

bool face_has_edge(const fem::FaceKey& face, const fem::EdgeKey& edge) {
  const auto& n = face.nodes;
  return std::find(n.begin(), n.end(), edge.nodes[0]) != n.end() &&
         std::find(n.begin(), n.end(), edge.nodes[1]) != n.end();
}

}  // namespace

void add_deferred_crossings(StepObservation& observation, const std::map<fem::EdgeKey, double>& deferred,
                            const fem::TetMesh& mesh,
                            const std::unordered_map<fem::TetId, int>& record_of_piece,
                            const std::map<fem::EdgeKey, double>& cut_edges, const StateCatalog& catalog) {
  if (deferred.empty()) return;
  for (const auto& [edge, t] : deferred) {
    if (cut_edges.count(edge)) continue;
    observation.new_edges.emplace(edge, t);
    observe_tets_around(observation, edge, mesh, record_of_piece, catalog);
  }
  for (ObservedTet& tet : observation.tets)
    tet.cut = held_cut(tet.nodes, cut_edges, observation.new_edges, observation);
}

void defer_excursions(StepObservation& observation, const CutStateMachine& machine, const fem::TetMesh& mesh,
                      const std::unordered_map<fem::TetId, int>& record_of_piece,
                      const std::map<fem::EdgeKey, double>& cut_edges) {
  const StateCatalog& catalog = machine.catalog();
  const auto reachable = [&](const ObservedTet& tet) { return reachable_from_last(machine, tet, tet.cut); };
  // The edges E to hold back: a new crossing of an unsettled tet with four front points whose
  // two faces around E both hold one.
  std::map<fem::EdgeKey, double> held;
  for (const ObservedTet& tet : observation.tets) {
    if (tet.cut.front_point_count() != 4 || reachable(tet)) continue;
    for (int e = 0; e < 6; ++e) {
      const fem::EdgeKey edge = fem::edge_key_of(tet.nodes, e);
      const auto crossing = observation.new_edges.find(edge);
      if (crossing == observation.new_edges.end()) continue;
      int fronted = 0;
      for (int f = 0; f < 4; ++f)
        if (face_has_edge(fem::face_key_of(tet.nodes, f), edge) &&
            tet.cut.front_points[static_cast<std::size_t>(f)] == 1)
          ++fronted;
      if (fronted == 2) held.emplace(*crossing);
    }
  }
  if (held.empty()) return;
  // Which of the candidates the excursion goes around (each face of such a tet holds one of its
  // two opposite cut edges, so both qualify): each alone first, then as many as lower the count
  // of tets left without a reachable state.
  const auto unsettled_count = [&](const StepObservation& candidate) {
    return std::count_if(candidate.tets.begin(), candidate.tets.end(),
                         [&](const ObservedTet& tet) { return !reachable(tet); });
  };
  const auto held_back = [&](StepObservation candidate, const fem::EdgeKey& edge) {
    candidate.new_edges.erase(edge);
    observe_tets_around(candidate, edge, mesh, record_of_piece, catalog);
    for (const ObservedTet& tet : candidate.tets) {
      if (!has_edge(tet.nodes, edge)) continue;
      for (int f = 0; f < 4; ++f)
        if (const fem::FaceKey face = fem::face_key_of(tet.nodes, f); face_has_edge(face, edge))
          candidate.masked.insert(face);
    }
    for (ObservedTet& tet : candidate.tets) tet.cut = held_cut(tet.nodes, cut_edges, candidate.new_edges, candidate);
    return candidate;
  };
  std::optional<StepObservation> settled;
  std::map<fem::EdgeKey, double> kept;
  for (const auto& [edge, t] : held) {
    StepObservation alone = held_back(observation, edge);
    if (unsettled_count(alone) > 0) continue;
    settled = std::move(alone);
    kept = {{edge, t}};
    break;
  }
  if (!settled) {
    StepObservation trial = observation;
    auto unsettled = unsettled_count(trial);
    for (const auto& [edge, t] : held) {
      StepObservation next = held_back(trial, edge);
      const auto left = unsettled_count(next);
      if (left >= unsettled) continue;
      trial = std::move(next);
      unsettled = left;
      kept.emplace(edge, t);
    }
    if (unsettled > 0) return;  // refused as observed
    settled = std::move(trial);
  }
  StepObservation& trial = *settled;
  for (const fem::FaceKey& face : trial.masked) {
    trial.fronts.erase(face);
    trial.notches.erase(face);
  }
  trial.deferred.insert(kept.begin(), kept.end());
  observation = std::move(trial);
}

void settle_observation(StepObservation& observation, const std::map<fem::EdgeKey, double>& deferred,
                        const CutStateMachine& machine, const fem::TetMesh& mesh,
                        const std::unordered_map<fem::TetId, int>& record_of_piece,
                        const std::map<fem::EdgeKey, double>& cut_edges, std::span<const fem::Vec3> positions,
                        const SweptSurface& surface, std::size_t first_cut_node) {
  add_deferred_crossings(observation, deferred, mesh, record_of_piece, cut_edges, machine.catalog());
  reconcile_crossings(observation, machine, mesh, record_of_piece, cut_edges, positions, surface, first_cut_node);
  defer_excursions(observation, machine, mesh, record_of_piece, cut_edges);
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

bool sweep_in_cutting_direction(CuttingDirection& direction, const BladePose& from,
                                const BladePose& to, SweptSurface& surface) {
  const std::optional<BladePose> start = direction.sweep_start(from, to);
  if (!start) return false;
  if (start->points != from.points) surface = sweep(*start, to);  // back past a retraction
  return true;
}

CutStepReport retraction_report(std::chrono::steady_clock::time_point start_time,
                                CutterCounters& totals) {
  CutStepReport report;
  report.counters.retractions = 1;
  report.counters.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  totals += report.counters;
  return report;
}

bool touches_surface(std::span<const fem::NodeId> nodes, const std::vector<bool>& original_surface) {
  for (fem::NodeId n : nodes)
    if (static_cast<std::size_t>(n) >= original_surface.size() ||
        original_surface[static_cast<std::size_t>(n)])
      return true;
  return false;
}

}  // namespace softcut::cutting::detail
