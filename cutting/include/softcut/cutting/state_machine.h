#pragma once
// The per-tet cut state machine of Zhang et al. 2009 §2.2: states S (state_catalog.h), start
// state s0 = uncut, inputs I (cut_event.h), transition function delta, end states F (phases
// complete and partial). The graph is built once over the labelled states, so every event in a
// returned sequence is in the tet's own local labels and can be applied as it stands; BFS from
// every state fills the all-pairs predecessor matrix the paper uses as its lookup table.
//
// Use per tet and step: map the observed cut to a state (StateCatalog::observe), then
// plan_step(previous, observed) says whether nothing changed, a shortcut applies (start -> end
// state within one step: apply that end class's MES pattern directly), or which shortest event
// sequence to replay (one SS pattern change per event).

#include <optional>
#include <span>
#include <vector>

#include "softcut/cutting/cut_event.h"
#include "softcut/cutting/state_catalog.h"

namespace softcut::cutting {

struct Transition {
  CutEvent event;
  StateId target = -1;
};

enum class StepKind {
  unchanged,    // same state: only temporary nodes move (an "update")
  shortcut,     // start -> end state: subdivide once with the end class's MES pattern
  transitions,  // replay `events`, a shortest sequence from the previous state
  unreachable,  // no event sequence leads there (e.g. a cut edge would be uncut): a cutter bug
};

struct StepPlan {
  StepKind kind = StepKind::unchanged;
  std::vector<CutEvent> events;  // only for StepKind::transitions
};

class CutStateMachine {
 public:
  inline static constexpr int kUnreachable = -1;

  // Builds the catalog, the transition graph and the all-pairs BFS table.
  CutStateMachine();

  const StateCatalog& catalog() const { return catalog_; }
  int state_count() const { return catalog_.size(); }

  // delta(state, .): the legal events from `state`, in all_cut_events() order.
  std::span<const Transition> transitions_from(StateId state) const;
  // delta(state, event), or nullopt if the event is not legal there.
  std::optional<StateId> next_state(StateId state, const CutEvent& event) const;

  // Number of events on a shortest path, or kUnreachable.
  int distance(StateId from, StateId to) const;
  // The predecessor matrix: the state before `to` on the shortest path from `from` that BFS
  // found first, or -1 if `to` is `from` or unreachable from it.
  StateId predecessor(StateId from, StateId to) const;

  // A shortest event sequence from `from` to `to` (empty if equal), read back from the
  // predecessor matrix; nullopt if `to` is unreachable from `from`.
  std::optional<std::vector<CutEvent>> shortest_transitions(StateId from, StateId to) const;

  StepPlan plan_step(StateId from, StateId to) const;

  bool is_end_state(StateId state) const;

 private:
  void check_id(StateId id, const char* where) const;
  std::size_t cell(StateId from, StateId to) const;

  StateCatalog catalog_;
  std::vector<std::vector<Transition>> transitions_;
  std::vector<int> distance_;              // state_count^2, row = from
  std::vector<StateId> predecessor_;       // state_count^2
  std::vector<int> predecessor_event_;     // index into transitions_[predecessor] of the last step
};

// The machine shared by all cutters: built on first use, immutable afterwards.
const CutStateMachine& cut_state_machine();

}  // namespace softcut::cutting
