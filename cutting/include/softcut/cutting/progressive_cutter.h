#pragma once
// Progressive cutting across steps, driven by the state machine (Zhang et al. 2009 §2.2-2.3):
// a tet the blade is in is subdivided temporarily (its SS pattern, the front points as
// temporary nodes), and at every step
//   - a tet whose state did not change only has its temporary nodes moved (an "update");
//   - a tet whose state changed has its temporary sub-tets replaced from the original tet (a
//     "deletion" + new sub-tets), after replaying the shortest event sequence of the BFS table;
//   - with shortcuts on, a tet going from the start state to an end state within one step gets
//     its MES pattern directly (a shortcut transition).
// The penetrated list holds the original tets being cut; their temporary sub-tets form the
// keep-back list and are never subdivided themselves. Once a tet reaches an end state its
// sub-tets become ordinary tets: a later cut through them is a recursive cut.
//
// Every tet with a cut edge or a front point is subdivided at every step, so the mesh conforms
// (and passes validate()) after each step.
//
// Patterns (subdivision_pattern.h): with FaceRule::chord_midpoint (the progressive variants,
// cutter_variant.h) the SS patterns are the symmetric subdivision, a cone from a centre node with
// every chord bisected at a face midpoint, and shortcuts take the MES pattern with bisected
// chords; with FaceRule::quad_diagonal both take the minimal topology. Midpoints and centres are
// new nodes at the mean of their parents (edge-point copies on their side, or the two front
// nodes); they follow their parents when these move (a centre follows the blade with the front).
// A centre belongs to its tet: a state change moves it to its new parents' mean.
//
// Deformed configuration: step() may be given the current node positions (one per node of the
// mesh as it is, i.e. including the nodes earlier steps created, which the FEM carries with the
// TopologyChange weights). Candidates, crossings and degeneracy decisions are taken there; edge
// parameters and barycentric weights place new and moved nodes in the rest shape. The grid
// follows the positions by refitting only around nodes that moved far (tracking_grid.h). A tet
// being cut that the tissue's motion took off the blade (no front point, no new cut edge)
// freezes into its partial class, as on withdraw().
//
// Same limits as cut_through (mes_through_cut.h): a tet left in a state the machine cannot
// represent is refused (std::runtime_error, mesh untouched). A blade shorter than the tissue cuts
// down to its tip, whose path stays crack front until withdraw() (cut_trail.h). An edge crossed
// again by a later step (blade reversal) keeps its first point.

#include <chrono>
#include <map>
#include <span>
#include <unordered_map>
#include <vector>

#include "softcut/cutting/blade.h"
#include "softcut/cutting/cut_trail.h"
#include "softcut/cutting/derived_nodes.h"
#include "softcut/cutting/incision.h"
#include "softcut/cutting/mes_through_cut.h"
#include "softcut/cutting/spatial_grid.h"
#include "softcut/cutting/tracking_grid.h"
#include "softcut/cutting/state_machine.h"
#include "softcut/cutting/subdivision_pattern.h"
#include "softcut/cutting/topology_change.h"
#include "softcut/fem/tet_mesh.h"

namespace softcut::cutting {

struct CutterCounters {
  int tets_added = 0;
  int tets_removed = 0;
  int temporary_deletions = 0;  // temporary sub-tets replaced after a state change
  int temporary_updates = 0;    // tets being cut whose state did not change (nodes moved only)
  int transitions = 0;          // state-machine events replayed
  int shortcuts = 0;            // start -> end within one step, MES pattern applied directly
  int frozen_fronts = 0;        // core front nodes left in place instead of following (hybrid)
  int conformity_refinements = 0;  // non-progressive: tets the blade is in refined, unopened,
                                   // to match a cut neighbour (edge_refinement.h)
  int edges_opened = 0;         // non-progressive: edge points duplicated once every tet around
                                // the edge was cut
  int openings_deferred = 0;    // non-progressive: edge points that could open but stay joined
                                // this step, as opening them would pinch the crack
  int snapped_vertices = 0;     // non-progressive with snapping: vertices moved onto the cut
  int snaps_refused = 0;        // snap candidates refused (quality floor, inversion, partial cut)
  int points_moved_inside = 0;  // front nodes and cut edges whose points moved toward their
                                // face's centroid / edge's middle to keep the tets around them
                                // positive (near-degenerate contacts: cut_point_placement.h)
  int retractions = 0;          // steps that took the blade back along its cut (blade.h,
                                // CuttingDirection): nothing swept
  int crossings_reconciled = 0;  // edge decisions changed so that a tet a bending or twisting
                                 // blade crossed twice keeps a state (step_observation.h)
  int excursions_deferred = 0;  // crossings held back a step because a short blade's tip went
                                // around that edge (step_observation.h, defer_excursions)
  double seconds = 0.0;         // wall time spent in step() / withdraw()

  CutterCounters& operator+=(const CutterCounters& other);
};

struct CutStepReport {
  TopologyChange change;
  CutterCounters counters;  // of this step
};

enum class ShortcutMode { off, on };

// What the temporary front nodes do in the core (tets with no vertex on the original surface,
// Zhang et al. 2009 Fig. 4) while a tet's state does not change:
//   follow: they follow the blade every step, as in the hull (progressive everywhere);
//   frozen: they stay where the blade first pierced their face until the tet's state changes
//           (the "hybrid" variant: the core is not seen, so it costs no node motion and no
//           rest-data update in the FEM between events; README "Hybrid").
// A front node on a face that any hull tet holds always follows.
enum class CoreFronts { follow, frozen };

class ProgressiveCutter {
 public:
  // Cuts `mesh` in place; the mesh must outlive the cutter and be edited only through it.
  // `current_positions`: the deformed shape to build the grid over (empty = rest positions).
  ProgressiveCutter(fem::TetMesh& mesh, ShortcutMode shortcuts,
                    std::span<const fem::Vec3> current_positions = {},
                    CoreFronts core_fronts = CoreFronts::follow,
                    FaceRule faces = FaceRule::quad_diagonal);

  // One blade step from pose `from` to pose `to`, cutting the shape at `current_positions` (one
  // per node, mesh.num_nodes() of them; empty = the rest positions). Throws
  // std::invalid_argument for a wrong count or a non-finite position (nothing changed).
  CutStepReport step(const BladePose& from, const BladePose& to,
                     std::span<const fem::Vec3> current_positions = {});
  // The tool leaves the tissue: tets still being cut freeze into partial end states (or go back
  // to uncut if no edge was cut).
  CutStepReport withdraw();

  const CutterCounters& totals() const { return totals_; }
  const TrackingGrid& grid() const { return grid_; }
  // Original tets (their nodes) currently being cut.
  std::vector<fem::TetNodes> penetrated() const;
  // Live sub-tets under temporary subdivision.
  std::size_t keep_back_size() const { return record_of_piece_.size(); }
  // The open incision (incision.h): every edge-point copy and the current front nodes.
  std::vector<IncisionPoint> open_incision() const;
  // Live sub-tets under temporary subdivision (replaced when the blade moves on).
  std::vector<fem::TetId> temporary_tets() const;
  // Every edge the blade has crossed (incision.h).
  std::vector<EdgeCrossing> crossings() const;

 private:
  // An original tet under temporary subdivision (a penetrated tet).
  struct CutRecord {
    fem::TetNodes nodes{};
    StateId state = -1;
    std::vector<fem::TetId> pieces;  // its live temporary sub-tets (the keep-back list)
  };
  // One original tet's new state, decided before any edit.
  struct Change {
    int record = -1;                         // key into records_, or -1 for an ordinary tet
    fem::TetId ordinary = fem::kInvalidTet;  // the ordinary tet, if record == -1
    fem::TetNodes nodes{};
    StateId from = -1;
    StateId to = -1;
  };

  bool is_hull(std::span<const fem::NodeId> nodes) const;
  void apply(const std::vector<Change>& changes, CutStepReport& report,
             std::chrono::steady_clock::time_point start_time);
  // A vertex, edge-point copy or front node (derived nodes: DerivedNodes::sub_tets).
  fem::NodeId node_for(const MeshPatternNode& node, CutStepReport& report);

  fem::TetMesh& mesh_;
  TrackingGrid grid_;  // over the current positions of the last step
  bool grid_at_rest_ = false;  // the grid was last fitted to the rest positions
  ShortcutMode shortcuts_;
  CoreFronts core_fronts_;
  std::vector<bool> original_surface_;  // per node at construction; later nodes count as surface
  const CutStateMachine& machine_;
  std::map<int, CutRecord> records_;
  int next_record_ = 0;
  std::unordered_map<fem::TetId, int> record_of_piece_;
  std::map<fem::EdgeKey, double> edge_parameter_;  // cut edges, never uncut
  std::map<std::pair<fem::EdgeKey, fem::NodeId>, fem::NodeId> edge_copies_;
  std::map<fem::FaceKey, fem::NodeId> front_nodes_;  // current temporary front nodes
  FaceRule faces_;
  DerivedNodes derived_;  // face midpoints and the current centres (symmetric subdivision)
  CutterCounters totals_;
  CuttingDirection cutting_direction_;  // a step back along the cut sweeps nothing
  CutTrail trail_;                      // the crack front the blade left behind (cut_trail.h)
  std::map<fem::EdgeKey, double> deferred_edges_;  // crossings held back a step (step_observation.h)
};

}  // namespace softcut::cutting
