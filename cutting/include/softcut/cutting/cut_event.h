#pragma once
// The events that move a tet from one cut state to the next: the input alphabet I of the state
// machine (Zhang et al. 2009 §2.2: "a specific intersection occurrence, on edges or faces").
//
// Each event is what the geometric cutter sees between two instants, in the tet's local labels:
//   enter_face f    the blade tip pierces face f: two front points on f (tip path and blade)
//   enter_edge e    the blade first meets the tet across edge e (the generic first contact of a
//                   blade longer than the tet): e is cut, one front point on each face of e
//   cross_edge e,f  the front point on face f slides over the uncut edge e into the other face
//                   of e, cutting e
//   exit_edge e     the two front points, on the two faces of the uncut edge e, meet on e and
//                   vanish: e is cut and the tet is cut through (end classes A, B)
//   withdraw        the tool stops intersecting the tet while the front is inside: the front
//                   freezes as a crack tip (end classes C, D, E); if no edge is cut yet the tet
//                   returns to the start state (the notch lies in one face; nothing to keep)
// Cut edges are never uncut and end states have no outgoing events: a later cut through the
// same tet is a recursive cut of its sub-tets.

#include <optional>
#include <string>
#include <vector>

#include "softcut/cutting/cut_state.h"

namespace softcut::cutting {

enum class CutEventKind { enter_face, enter_edge, cross_edge, exit_edge, withdraw };

struct CutEvent {
  CutEventKind kind = CutEventKind::withdraw;
  int edge = -1;  // enter_edge, cross_edge, exit_edge: the local edge; otherwise -1
  int face = -1;  // enter_face: the face pierced; cross_edge: the face the point leaves; else -1

  static CutEvent enter_face(int local_face);
  static CutEvent enter_edge(int local_edge);
  static CutEvent cross_edge(int local_edge, int from_face);
  static CutEvent exit_edge(int local_edge);
  static CutEvent withdraw();

  friend bool operator==(const CutEvent&, const CutEvent&) = default;
};

// The state after `event`, or nullopt if the event is not legal from `state` (wrong phase, edge
// already cut, no front point on the face it should leave, or a result breaking the consistency
// rule of cut_state.h). Throws std::invalid_argument if `state` itself is invalid.
std::optional<CutState> apply_event(const CutState& state, const CutEvent& event);

// Every labelled event, in a fixed order (the order the state graph lists successors in):
// enter_face f0..f3, enter_edge e0..e5, cross_edge (e0,f) .. (e5,f), exit_edge e0..e5, withdraw.
const std::vector<CutEvent>& all_cut_events();

// The same event after relabelling the tet by `permutation`.
CutEvent permuted(const CutEvent& event, const TetPermutation& permutation);

std::string to_string(CutEventKind kind);
// E.g. "cross e3 from f1", "enter f2", "withdraw".
std::string to_string(const CutEvent& event);

}  // namespace softcut::cutting
