#include "softcut/cutting/state_machine.h"

#include <algorithm>
#include <deque>
#include <stdexcept>
#include <string>

namespace softcut::cutting {

CutStateMachine::CutStateMachine() {
  const int n = catalog_.size();
  transitions_.resize(static_cast<std::size_t>(n));
  for (StateId s = 0; s < n; ++s)
    for (const CutEvent& event : all_cut_events())
      if (const auto next = apply_event(catalog_.at(s).state, event)) {
        const auto target = catalog_.find(*next);
        if (!target)
          throw std::logic_error("CutStateMachine: event " + to_string(event) + " from " +
                                 to_string(catalog_.at(s).state) + " leaves the catalog");
        transitions_[static_cast<std::size_t>(s)].push_back({event, *target});
      }

  const auto cells = static_cast<std::size_t>(n) * static_cast<std::size_t>(n);
  distance_.assign(cells, kUnreachable);
  predecessor_.assign(cells, -1);
  predecessor_event_.assign(cells, -1);
  for (StateId from = 0; from < n; ++from) {
    std::deque<StateId> queue{from};
    distance_[cell(from, from)] = 0;
    while (!queue.empty()) {
      const StateId s = queue.front();
      queue.pop_front();
      const auto& out = transitions_[static_cast<std::size_t>(s)];
      for (std::size_t k = 0; k < out.size(); ++k) {
        const StateId t = out[k].target;
        if (distance_[cell(from, t)] != kUnreachable) continue;
        distance_[cell(from, t)] = distance_[cell(from, s)] + 1;
        predecessor_[cell(from, t)] = s;
        predecessor_event_[cell(from, t)] = static_cast<int>(k);
        queue.push_back(t);
      }
    }
  }
}

void CutStateMachine::check_id(StateId id, const char* where) const {
  if (id < 0 || id >= state_count())
    throw std::out_of_range(std::string(where) + ": state id " + std::to_string(id) +
                            " is not in 0.." + std::to_string(state_count() - 1));
}

std::size_t CutStateMachine::cell(StateId from, StateId to) const {
  return static_cast<std::size_t>(from) * static_cast<std::size_t>(state_count()) +
         static_cast<std::size_t>(to);
}

std::span<const Transition> CutStateMachine::transitions_from(StateId state) const {
  check_id(state, "CutStateMachine::transitions_from");
  return transitions_[static_cast<std::size_t>(state)];
}

std::optional<StateId> CutStateMachine::next_state(StateId state, const CutEvent& event) const {
  for (const Transition& t : transitions_from(state))
    if (t.event == event) return t.target;
  return std::nullopt;
}

int CutStateMachine::distance(StateId from, StateId to) const {
  check_id(from, "CutStateMachine::distance");
  check_id(to, "CutStateMachine::distance");
  return distance_[cell(from, to)];
}

StateId CutStateMachine::predecessor(StateId from, StateId to) const {
  check_id(from, "CutStateMachine::predecessor");
  check_id(to, "CutStateMachine::predecessor");
  return predecessor_[cell(from, to)];
}

std::optional<std::vector<CutEvent>> CutStateMachine::shortest_transitions(StateId from,
                                                                           StateId to) const {
  if (distance(from, to) == kUnreachable) return std::nullopt;
  std::vector<CutEvent> events;
  for (StateId s = to; s != from;) {
    const StateId before = predecessor_[cell(from, s)];
    const int k = predecessor_event_[cell(from, s)];
    events.push_back(transitions_[static_cast<std::size_t>(before)][static_cast<std::size_t>(k)].event);
    s = before;
  }
  std::reverse(events.begin(), events.end());
  return events;
}

bool CutStateMachine::is_end_state(StateId state) const {
  check_id(state, "CutStateMachine::is_end_state");
  const CutPhase phase = catalog_.class_of(state).phase;
  return phase == CutPhase::complete || phase == CutPhase::partial;
}

StepPlan CutStateMachine::plan_step(StateId from, StateId to) const {
  check_id(from, "CutStateMachine::plan_step");
  check_id(to, "CutStateMachine::plan_step");
  if (from == to) return {StepKind::unchanged, {}};
  if (distance(from, to) == kUnreachable) return {StepKind::unreachable, {}};
  if (from == catalog_.start() && is_end_state(to)) return {StepKind::shortcut, {}};
  return {StepKind::transitions, *shortest_transitions(from, to)};
}

const CutStateMachine& cut_state_machine() {
  static const CutStateMachine machine;
  return machine;
}

}  // namespace softcut::cutting
