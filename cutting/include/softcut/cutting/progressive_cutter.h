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
// (and passes validate()) after each step. Same limits as cut_through (mes_through_cut.h): rest
// configuration, degenerate contacts refused (std::runtime_error, mesh untouched), no blade tip
// inside a tet. An edge crossed again by a later step (blade reversal) keeps its first point.

#include <chrono>
#include <map>
#include <unordered_map>
#include <vector>

#include "softcut/cutting/blade.h"
#include "softcut/cutting/mes_through_cut.h"
#include "softcut/cutting/spatial_grid.h"
#include "softcut/cutting/state_machine.h"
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
  double seconds = 0.0;         // wall time spent in step() / withdraw()

  CutterCounters& operator+=(const CutterCounters& other);
};

struct CutStepReport {
  TopologyChange change;
  CutterCounters counters;  // of this step
};

enum class ShortcutMode { off, on };

class ProgressiveCutter {
 public:
  // Cuts `mesh` in place; the mesh must outlive the cutter and be edited only through it.
  ProgressiveCutter(fem::TetMesh& mesh, ShortcutMode shortcuts);

  // One blade step from pose `from` to pose `to`.
  CutStepReport step(const BladePose& from, const BladePose& to);
  // The tool leaves the tissue: tets still being cut freeze into partial end states (or go back
  // to uncut if no edge was cut).
  CutStepReport withdraw();

  const CutterCounters& totals() const { return totals_; }
  // Original tets (their nodes) currently being cut.
  std::vector<fem::TetNodes> penetrated() const;
  // Live sub-tets under temporary subdivision.
  std::size_t keep_back_size() const { return record_of_piece_.size(); }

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

  void apply(const std::vector<Change>& changes, CutStepReport& report,
             std::chrono::steady_clock::time_point start_time);
  fem::NodeId node_for(const MeshPatternNode& node, CutStepReport& report);

  fem::TetMesh& mesh_;
  SpatialGrid grid_;
  ShortcutMode shortcuts_;
  const CutStateMachine& machine_;
  std::map<int, CutRecord> records_;
  int next_record_ = 0;
  std::unordered_map<fem::TetId, int> record_of_piece_;
  std::map<fem::EdgeKey, double> edge_parameter_;  // cut edges, never uncut
  std::map<std::pair<fem::EdgeKey, fem::NodeId>, fem::NodeId> edge_copies_;
  std::map<fem::FaceKey, fem::NodeId> front_nodes_;  // current temporary front nodes
  CutterCounters totals_;
};

}  // namespace softcut::cutting
