#pragma once
// What one blade step does to the tets near it, before any edit: shared by the cutters that keep
// cut state across steps (ProgressiveCutter, NonProgressiveCutter; private to cutting/src).
//
// A step looks at the original tets the cutter is tracking (its records) and the ordinary tets
// the grid finds near the swept strip, decides the new edge crossings and the front points of
// the final cutting edge once per edge and face key (exact predicates), and gives each tet the
// cut it now holds. Mapping that cut to a state and acting on it is the cutter's business.

#include <chrono>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <unordered_map>
#include <utility>
#include <vector>

#include "cut_geometry.h"
#include "softcut/cutting/blade.h"
#include "softcut/cutting/cut_state.h"
#include "softcut/cutting/cut_trail.h"
#include "softcut/cutting/incision.h"
#include "softcut/cutting/progressive_cutter.h"
#include "softcut/cutting/state_catalog.h"
#include "softcut/cutting/state_machine.h"
#include "softcut/cutting/tracking_grid.h"
#include "softcut/fem/tet_mesh.h"

namespace softcut::cutting::detail {

// An original tet the cutter tracks across steps (a penetrated tet).
struct TrackedTet {
  int record = -1;
  fem::TetNodes nodes{};
  StateId state = -1;
};

// One original tet looked at in this step.
struct ObservedTet {
  int record = -1;                         // the cutter's record key, or -1 for an ordinary tet
  fem::TetId ordinary = fem::kInvalidTet;  // the ordinary tet, if record == -1
  fem::TetNodes nodes{};
  StateId from = -1;  // its state before the step (the start state for an ordinary tet)
  CutState cut;       // the cut it holds after the step (old and new edges, this step's fronts)
};

struct StepObservation {
  std::vector<ObservedTet> tets;
  std::map<fem::EdgeKey, double> new_edges;   // edges first crossed in this step
  std::map<fem::FaceKey, FrontPoint> fronts;  // where the crack front pierces faces once
  // Faces the front pierces twice: where the blade's tip has gone through into the next tet and
  // the cutting edge comes back out of it (CutTrail). The tet beyond holds a notch in that one
  // face, whose pattern leaves the face whole; the tet on this side drops the pair and keeps one
  // front arc (the tip's path joined to the blade), so it never holds two.
  std::set<fem::FaceKey> notches;
  // Faces whose front points this step's states leave out, and the edges it holds back, when a
  // short blade's tip goes around an edge (defer_excursions); `deferred` are applied next step.
  std::set<fem::FaceKey> masked;
  std::map<fem::EdgeKey, double> deferred;
  // Faces this step's end paths (and, on a cut's first step, its first pose) pierce: the step's
  // addition to the cut's trail (cut_trail.h), for CutTrail::add once the step is taken.
  std::map<fem::FaceKey, TrailCrossing> trail_crossings;
  int crossings_reconciled = 0;  // edge decisions changed by reconcile_crossings (below)
};

// `record_of_piece` names the record each tracked tet's live sub-tets belong to (a temporary
// sub-tet stands for its original); other tets are ordinary. The crack front after the step is the
// strip's cutting edge, its end paths (and first pose if `trail` has not started) and `trail`. `cut_edges` are the edges cut in
// earlier steps (never uncut). Throws std::runtime_error for a degenerate contact (nothing is
// changed).
StepObservation observe_step(const TrackingGrid& grid, const SweptSurface& surface,
                             std::span<const TrackedTet> records,
                             const std::unordered_map<fem::TetId, int>& record_of_piece,
                             const fem::TetMesh& mesh,
                             const std::map<fem::EdgeKey, double>& cut_edges,
                             const StateCatalog& catalog, const CutTrail& trail);

// A swept surface that bends or twists (a curved blade, a blade turning about its direction of
// travel) is piecewise flat: two strip triangles of one step, or of two steps, can each cross one
// edge, and the line through a nearly parallel edge may cross the bent surface twice. Every
// decision is exact, but an edge keeps one point, so a tet can end up with a cut no state has:
// three cut edges on one face, when the surface really crossed one of them twice (the vertex
// between lies on the same side of the crack as before). The exact answer (take the earlier
// point back) is not possible once that point has been used; instead this step's own decisions
// are changed, as little as possible, until every tet holds a state `machine` can reach:
// for each such tet the cheapest set of its edges not cut before this step is toggled (a new
// crossing dropped, costing its distance to the nearer end; an uncut edge cut near the end
// closest to the surface, costing that distance), the edges toggled are fixed for the rest of
// the step, and the tets around them are checked in turn. The crack then passes a vertex on the
// other side than the flat pieces put it, by about the distance it lay from them. A tet no
// choice mends is left as it is (the cutter refuses the step, naming it). Ordinary tets around
// a toggled edge that the grid did not find are added to `observation.tets`. `observation` is
// observe_step's, unchanged (each tet's cut is read as it made it). An edge with an end
// at or above `first_cut_node` (nodes the cutter made: on the crack) is never cut by implication,
// and at most a dozen edges are toggled in one step.
void reconcile_crossings(StepObservation& observation, const CutStateMachine& machine,
                         const fem::TetMesh& mesh,
                         const std::unordered_map<fem::TetId, int>& record_of_piece,
                         const std::map<fem::EdgeKey, double>& cut_edges,
                         std::span<const fem::Vec3> positions, const SweptSurface& surface,
                         std::size_t first_cut_node);

// Edges a cutter held back in its last step (defer_excursions) join this step's new crossings,
// with the ordinary tets around them the grid did not bring, before the states are read.
void add_deferred_crossings(StepObservation& observation, const std::map<fem::EdgeKey, double>& deferred,
                            const fem::TetMesh& mesh,
                            const std::unordered_map<fem::TetId, int>& record_of_piece,
                            const std::map<fem::EdgeKey, double>& cut_edges, const StateCatalog& catalog);

// A short blade whose tip passes close to an edge E leaves its path and its cutting edge as two
// separate front arcs in a tet of the ring around E: they meet in another tet of the ring, which
// shares only E with it (four front points, one per face; no state has two arcs). The step's
// excursion around E is then held back: E's new crossing waits (`observation.deferred`, applied
// the next step) and the front points on the faces around E are left out of this step's states
// (`observation.masked`; the trail still records where the tip's path pierced them). The crack
// lags by the ring around E for a step; once the tip has moved on, the path through the ring is a
// single arc in every tet. Only if every tet then holds a state reachable from its last one;
// otherwise nothing changes (the cutter refuses the step, naming a tet).
void defer_excursions(StepObservation& observation, const CutStateMachine& machine, const fem::TetMesh& mesh,
                      const std::unordered_map<fem::TetId, int>& record_of_piece,
                      const std::map<fem::EdgeKey, double>& cut_edges);

// What both stateful cutters do with observe_step's observation before reading the states: the
// crossings held back last step join it (add_deferred_crossings), then reconcile_crossings and
// defer_excursions mend what they can.
void settle_observation(StepObservation& observation, const std::map<fem::EdgeKey, double>& deferred,
                        const CutStateMachine& machine, const fem::TetMesh& mesh,
                        const std::unordered_map<fem::TetId, int>& record_of_piece,
                        const std::map<fem::EdgeKey, double>& cut_edges, std::span<const fem::Vec3> positions,
                        const SweptSurface& surface, std::size_t first_cut_node);

// The state `tet` moves to: `observed` (the cutter's reading of tet.cut, after its own rule for
// a tet the tissue moved off the blade). Throws std::runtime_error, naming `where` and the tet,
// when the cut has no state (no pattern) or the state is unreachable from the tet's last one.
StateId checked_next_state(const CutStateMachine& machine, const ObservedTet& tet,
                           std::optional<StateId> observed, const char* where);

// Hull (Zhang et al. 2009 Fig. 4): any of `nodes` lies on the original surface, whose flags per
// node were taken when the cutter started; nodes made later (by cuts) count as surface.
bool touches_surface(std::span<const fem::NodeId> nodes, const std::vector<bool>& original_surface);

// Checks the caller's current positions (std::invalid_argument for a wrong count or a non-finite
// one, naming `where`) and brings the grid to them; empty positions mean the rest shape, whose
// changes the cutter makes itself, so the scan is skipped while the caller stays at rest.
// Returns the positions the step decides at (the grid's).
std::span<const fem::Vec3> follow_current_positions(const fem::TetMesh& mesh, TrackingGrid& grid,
                                                    bool& grid_at_rest,
                                                    std::span<const fem::Vec3> current_positions,
                                                    const char* where);

std::string tet_text(const fem::TetNodes& nodes);

// The step from -> to as `direction` says the blade cuts it (blade.h, CuttingDirection):
// `surface` is sweep(from, to), made first because it checks the poses, and is swept again from
// the pose the blade retracted from when this step passes that pose. False for a retraction,
// which sweeps nothing; the cutter then returns retraction_report. Call it after every other
// check of the step's input, since it moves the direction on (a CuttingDirectionRollback made
// before it puts the direction back if the step is refused later).
bool sweep_in_cutting_direction(CuttingDirection& direction, const BladePose& from,
                                const BladePose& to, SweptSurface& surface);

// Puts the cutting direction back as it was unless the step is committed: a refused step (one
// that throws after sweep_in_cutting_direction) changes nothing, not even the direction the blade
// is known to cut in or the pose it retracted from.
class CuttingDirectionRollback {
 public:
  explicit CuttingDirectionRollback(CuttingDirection& direction) : direction_(direction), saved_(direction) {}
  ~CuttingDirectionRollback() {
    if (!committed_) direction_ = std::move(saved_);
  }
  CuttingDirectionRollback(const CuttingDirectionRollback&) = delete;
  CuttingDirectionRollback& operator=(const CuttingDirectionRollback&) = delete;
  void commit() { committed_ = true; }

 private:
  CuttingDirection& direction_;
  CuttingDirection saved_;
  bool committed_ = false;
};

// A retraction's report: no change, one retraction and the time since `start_time`, also added
// to `totals`.
CutStepReport retraction_report(std::chrono::steady_clock::time_point start_time,
                                CutterCounters& totals);

// The crossings of a cutter's cut edges (edge -> parameter from its first node), for crossings().
std::vector<EdgeCrossing> edge_crossings(const std::map<fem::EdgeKey, double>& edge_parameter);

}  // namespace softcut::cutting::detail
