#pragma once
// Non-progressive cutting (Zhang et al. 2009 §1-2.1, after Bielser's and Mor & Kanade's
// non-progressive methods): a tet is subdivided once, with the MES pattern of its end class,
// after the blade has left it; while the blade is in it, it shows no cut. The incision lags
// behind the blade (the paper's Fig. 12a, d).
//
// One machinery with ProgressiveCutter: the same observation of each step (step_observation.h),
// the same states and BFS table (a tet's state is tracked through the cutting states; for
// non-progressive cutting only the start and the end state matter, paper §2.2 item 5), the same
// MES patterns and node duplication keyed by (edge, side vertex).
//
// Conformity between steps (cutting/README.md, "Non-progressive"): a tet T that is cut shares
// its cut edges, and faces holding two of them, with tets the blade is still in. So that the
// mesh passes validate() after every step without showing the cut early,
//   - an edge point is *joined* (one node for both sides) while any tet around its edge waits,
//     and *opened* (the second copy made, the tets on that side re-labelled) once every tet
//     around it has been cut: the incision opens behind the last waiting tet;
//   - a waiting tet holding a cut edge that some cut tet already split is refined at those
//     joined points without opening (refine_at_edge_points, whose face rule equals the MES
//     quad rule), and re-refined when more of its edges get split.
// A waiting tet whose edges no cut tet has split stays whole. A tet the tissue moved off the blade
// keeps waiting (it cannot freeze into a partial class alone: its front faces are shared with
// waiting tets that show no front). withdraw() cuts every waiting tet with the MES pattern of its
// partial class (a symmetric hull tet: its SS pattern; its front points become nodes) and opens
// every edge.
//
// Snapping (snap_threshold delta > 0, a fraction of the edge length; the paper uses 5 % and 15 %):
// an edge crossed within delta of an end vertex makes that vertex a snap candidate. Once no tet
// around it waits (all of them cut, so the whole cut near it is known), the vertex is moved onto
// the nearest such crossing and becomes a vertex on the cut: crossed edges at it lose their edge
// points, the tets around it are cut by snapped_cut_pattern.h, and it is duplicated (a copy for
// the side its crossed edges lead to). Accepted only if every tet around it, new sub-tets
// included, stays positive in the rest and the current shape and the smallest mean ratio does not
// fall below min(kSnapQualityFloor, the smallest before); refused for a vertex of a partial cut
// (withdrawn: no pattern has a vertex on a crack front). Counters snapped_vertices, snaps_refused.
// A blade that later comes back into a tet around a snapped, duplicated vertex is refused
// (std::runtime_error, mesh untouched): a monotone blade path never does.
//
// Symmetric subdivision in the hybrid's hull (FaceRule::chord_midpoint, subdivision_pattern.h;
// README "Hybrid"): a hull tet takes the symmetric SS patterns, while the blade is in it and at its
// end (an MES pattern with bisected chords if it was a shortcut), and bisects the chords of its
// faces with a vertex on the original surface only. Only hull tets hold such faces, so a core tet
// never meets a face midpoint and its MES, its waiting refinement and its snapping stay as they
// are; a hull tet around a snapped core vertex takes the snapped pattern with the chords of its
// bisected faces bisected (snapped_chord_halves), as the tets beyond them split them. Face
// midpoints and centres are derived nodes (derived_nodes.h) named by their parents' node ids:
// over joined edge points a midpoint or centre is one node for both sides, and it parts when they
// open.
//
// Limits: as ProgressiveCutter (a tet left in a state no pattern has is refused with
// std::runtime_error and the mesh untouched; the tip of a short blade cuts down to its path,
// cut_trail.h, and tets along that path wait until withdraw()), and a blade crossing a cut whose
// edges have not all opened yet is refused the same way (a recursive cut needs the first cut
// finished).

#include <chrono>
#include <map>
#include <set>
#include <span>
#include <unordered_map>
#include <vector>

#include "softcut/cutting/blade.h"
#include "softcut/cutting/cut_trail.h"
#include "softcut/cutting/derived_nodes.h"
#include "softcut/cutting/incision.h"
#include "softcut/cutting/progressive_cutter.h"
#include "softcut/cutting/state_machine.h"
#include "softcut/cutting/subdivision_pattern.h"
#include "softcut/cutting/topology_change.h"
#include "softcut/cutting/tracking_grid.h"
#include "softcut/fem/tet_mesh.h"

namespace softcut::cutting {

namespace detail {
struct FrontPoint;  // cut_geometry.h
}

// How the hull (tets with a vertex on the original surface, Zhang et al. 2009 Fig. 4) is cut:
//   non_progressive: like the core (the mes variant);
//   progressive:     the paper's hybrid: hull tets are cut progressively (their SS pattern while
//                    the blade is in them, front nodes following the blade, edge points opened at
//                    once where no core tet waits), the core non-progressively. A waiting core tet
//                    beside a hull tet is refined, unopened, at the hull tet's front node on their
//                    shared face as well (refine_at_points), so the mesh conforms after every step.
//   everywhere:      every tet as the hybrid's hull tets (nothing waits to be cut after the
//                    blade): progressive cutting with the machinery of this class, which is what
//                    gives the progressive variants their snapping (cutter_variant.h).
enum class HullCutting { non_progressive, progressive, everywhere };

class NonProgressiveCutter {
 public:
  // Cuts `mesh` in place; the mesh must outlive the cutter and be edited only through it.
  // `current_positions`: the deformed shape to build the grid over (empty = rest positions).
  // Throws std::invalid_argument for a snap threshold outside [0, 0.5).
  // `shortcuts`: how a progressive tet cut from start to end within one step is counted (a
  // shortcut, or the transitions of its shortest path); its pattern is the end's MES either way,
  // except under symmetric subdivision without shortcuts (the end's SS pattern).
  // `faces`: chord_midpoint needs progressive tets (HullCutting::progressive: the hybrid's hull in
  // symmetric subdivision; everywhere: every tet); std::invalid_argument for non_progressive.
  explicit NonProgressiveCutter(fem::TetMesh& mesh,
                                std::span<const fem::Vec3> current_positions = {},
                                double snap_threshold = 0.0,
                                HullCutting hull = HullCutting::non_progressive,
                                ShortcutMode shortcuts = ShortcutMode::on,
                                FaceRule faces = FaceRule::quad_diagonal);

  // Mean ratio below which a snap may not push a tet (unless it was already lower): Sandia's
  // krino uses 0.2 for the same decision.
  static constexpr double kSnapQualityFloor = 0.2;

  // As ProgressiveCutter::step.
  CutStepReport step(const BladePose& from, const BladePose& to,
                     std::span<const fem::Vec3> current_positions = {});
  // The tool leaves the tissue: every waiting tet is cut with its partial class (or stays whole
  // if no edge was cut) and every edge point opens.
  CutStepReport withdraw();

  const CutterCounters& totals() const { return totals_; }
  // Original tets the blade is in, not cut yet.
  std::size_t waiting_count() const { return waiting_.size(); }
  // Cut tets with an edge point not opened yet.
  std::size_t unopened_count() const { return unopened_.size(); }
  // Cut edges whose point is still one node.
  std::size_t joined_edge_count() const { return joined_.size(); }
  // Hybrid: core tets cut progressively because a hull crack had to open through their edge.
  int promoted_core_tets() const { return promoted_; }
  // The open incision (incision.h): the copies of opened edge points (joined ones are not open).
  std::vector<IncisionPoint> open_incision() const;
  // Live sub-tets under temporary subdivision (replaced when the blade moves on).
  std::vector<fem::TetId> temporary_tets() const;
  // Every edge the blade has crossed (incision.h).
  std::vector<EdgeCrossing> crossings() const;

 private:
  struct WaitingTet {
    fem::TetNodes nodes{};
    StateId state = -1;
    std::uint8_t refined_edges = 0;  // local edges it is refined at (cut and split elsewhere)
    std::uint8_t refined_faces = 0;  // local faces it is refined at (a hull neighbour's front)
    bool progressive = false;        // a hull tet of the hybrid: its SS pattern
    std::vector<fem::TetId> pieces;  // the tet itself while unrefined
  };
  struct CutTet {
    fem::TetNodes nodes{};
    StateId state = -1;  // an end state
    std::vector<fem::TetId> pieces;
    // Its end pattern: ss for a symmetric hull tet that got there through transitions (its SS end
    // pattern), mes otherwise.
    PatternFamily family = PatternFamily::mes;
  };

  // What a step (or withdraw) does to one original tet, decided before any edit.
  struct Plan {
    int waiting = -1;                        // key into waiting_, or -1 for an ordinary tet
    fem::TetId ordinary = fem::kInvalidTet;  // the ordinary tet, if waiting == -1
    fem::TetNodes nodes{};
    StateId from = -1;
    StateId to = -1;
  };

  // The local mesh a set of edge openings would give, predicted without editing, and its
  // boundary defects (opening_prediction.cpp).
  class OpeningPrediction;

  void apply(const std::vector<Plan>& plans, CutStepReport& report,
             std::chrono::steady_clock::time_point start_time,
             const std::map<fem::FaceKey, detail::FrontPoint>* fronts);
  void update_hull_fronts(const std::map<fem::FaceKey, detail::FrontPoint>& fronts,
                          CutStepReport& report);
  bool is_hull(std::span<const fem::NodeId> nodes) const;
  // Cut progressively (SS pattern while the blade is in it): the hull's tets in the hybrid, every
  // tet with HullCutting::everywhere.
  bool is_progressive(std::span<const fem::NodeId> nodes) const;
  void promote_core_tets(std::set<int>& hull_rebuild);
  fem::NodeId add_node(const CutNode& placement, fem::Vec3 rest, fem::Vec3 current,
                       CutStepReport& report);
  fem::NodeId node_for(const MeshPatternNode& node, CutStepReport& report);
  std::vector<fem::TetId> replace(const std::vector<fem::TetId>& old_pieces,
                                  const std::vector<fem::TetNodes>& new_pieces,
                                  CutStepReport& report);
  // The sub-tets a cut tet gets in mesh nodes (made where new): the snapped pattern if one of its
  // vertices snapped, else its end pattern.
  std::vector<fem::TetNodes> cut_pieces(const CutTet& tet, CutStepReport& report);
  // The same sub-tets with every corner named by `node_for` (a MeshPatternNode of kind vertex, edge
  // point or face point -> its node) and every derived node by `derive` (its key and its parents'
  // nodes -> its node), as resolve_sub_tets (derived_nodes.h) names them: cut_pieces makes the
  // nodes, the opening prediction gives provisional ids. Defined in src/cut_pieces.h.
  template <class NodeFor, class Derive>
  std::vector<fem::TetNodes> resolve_cut_pieces(const fem::TetNodes& nodes, StateId end_state,
                                                PatternFamily family, NodeFor&& node_for, Derive&& derive) const;
  // Whether a vertex of the tet snapped (its cut takes snapped_cut_pattern.h).
  bool has_snapped_vertex(const fem::TetNodes& nodes) const;
  // The snapped pattern of a cut tet, named by mesh data (edge points not yet resolved to nodes).
  std::vector<std::array<MeshPatternNode, 4>> snapped_pattern(const fem::TetNodes& nodes) const;
  // The end pattern of a cut tet without a snapped vertex: `family`'s pattern of its end state
  // under the tet's face rule.
  const SubdivisionPattern& end_pattern(const fem::TetNodes& nodes, StateId end_state,
                                        PatternFamily family) const;
  // The SS pattern of a progressive tet the blade is in.
  const SubdivisionPattern& progressive_pattern(const fem::TetNodes& nodes, StateId state) const;
  // A hull tet under symmetric subdivision (FaceRule::chord_midpoint).
  bool is_symmetric(const fem::TetNodes& nodes) const;
  // Its local faces with a vertex on the original surface: those that bisect their chords.
  std::uint8_t bisected_faces(const fem::TetNodes& nodes) const;
  // Of the edge points that may open this step, those that open now: all of them unless that
  // would pinch the crack (opening_order.cpp; README "Non-progressive").
  std::set<fem::EdgeKey> manifold_openings(const std::set<fem::EdgeKey>& candidates,
                                           const std::vector<CutTet>& cut_now,
                                           CutStepReport& report) const;
  bool has_joined_edge(const fem::TetNodes& nodes, StateId state) const;
  bool is_crossed(fem::NodeId a, fem::NodeId b) const;
  // The corners of the sub-tets a cut tet gets (snapped pattern if a vertex is snapped, else its
  // end pattern), at `positions` (pattern_positions' layout).
  std::vector<std::array<fem::Vec3, 4>> sub_tet_corners(const CutTet& tet,
                                                        const std::array<fem::Vec3, 10>& positions) const;
  std::array<int, 4> sides_of(const fem::TetNodes& nodes) const;
  // One side of a chord a symmetric hull tet bisects: its two edge-point copies and the midpoint.
  struct ChordHalf {
    std::array<MeshPatternNode, 2> ends;
    MeshPatternNode midpoint;
  };
  // The chords of the bisected faces of a symmetric hull tet with a snapped vertex: the snapped
  // pattern (no face midpoints of its own) is bisected there as the tets beyond those faces are.
  std::vector<ChordHalf> snapped_chord_halves(const fem::TetNodes& nodes) const;
  void decide_snaps(const std::vector<CutTet>& cut_now, const std::set<fem::EdgeKey>& opening,
                    std::set<int>& relabel, CutStepReport& report);
  void keep_if_unopened(const CutTet& tet);
  void release_finished_tets();
  // A snap belongs to the cut it was made for: once no tet of that cut around the vertex (or
  // its copy) is tracked, waiting or unopened, both are ordinary vertices of the crack's
  // boundary, and a later cut through their tets (a crossing second cut) cuts them as any other.
  void retire_finished_snaps();
  bool is_pending(const CutTet& tet) const;
  void refine_waiting_tets(CutStepReport& report);

  fem::TetMesh& mesh_;
  TrackingGrid grid_;
  bool grid_at_rest_ = false;
  const CutStateMachine& machine_;
  std::vector<bool> original_surface_;  // per node at construction; later nodes count as surface
  std::map<int, WaitingTet> waiting_;
  std::map<int, CutTet> unopened_;
  int next_key_ = 0;
  std::unordered_map<fem::TetId, int> waiting_of_piece_;
  std::unordered_map<fem::TetId, int> unopened_of_piece_;
  std::map<fem::EdgeKey, double> edge_parameter_;      // cut edges, never uncut
  std::map<fem::EdgeKey, fem::NodeId> joined_;  // split by a cut tet, not opened: the one node
  std::set<fem::EdgeKey> opened_;               // edges whose point is two nodes
  std::map<std::pair<fem::EdgeKey, fem::NodeId>, fem::NodeId> edge_copies_;  // opened edges
  std::map<fem::FaceKey, std::array<double, 3>> last_fronts_;  // weights, for withdraw()
  std::map<fem::FaceKey, fem::NodeId> front_nodes_;  // hull fronts (hybrid), and withdraw()'s
  double snap_threshold_ = 0.0;
  HullCutting hull_cutting_ = HullCutting::non_progressive;
  ShortcutMode shortcuts_ = ShortcutMode::on;
  FaceRule faces_ = FaceRule::quad_diagonal;
  DerivedNodes derived_;  // face midpoints and centres of the symmetric hull tets
  // Snap candidates: vertex -> crossed edges at it and the crossing's distance from it (fraction).
  std::map<fem::NodeId, std::vector<std::pair<fem::EdgeKey, double>>> snap_candidates_;
  std::set<fem::NodeId> snapped_;                  // vertices on the cut
  std::map<fem::NodeId, fem::NodeId> snapped_copy_;  // their copy for the side across the cut
  std::set<fem::EdgeKey> cut_at_vertex_;           // crossed edges whose crossing is a snapped end
  std::set<fem::NodeId> finished_;                 // vertices of cut tets no longer tracked
  int promoted_ = 0;
  CutterCounters totals_;
  CuttingDirection cutting_direction_;  // a step back along the cut sweeps nothing
  CutTrail trail_;                      // the crack front the blade left behind (cut_trail.h)
  std::map<fem::EdgeKey, double> deferred_edges_;  // crossings held back a step (step_observation.h)
};

}  // namespace softcut::cutting
