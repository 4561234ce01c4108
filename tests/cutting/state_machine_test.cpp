#include "softcut/cutting/state_machine.h"

#include <gtest/gtest.h>

#include <limits>

namespace softcut::cutting {
namespace {

class StateMachineTest : public ::testing::Test {
 protected:
  const CutStateMachine& machine = cut_state_machine();
  const StateCatalog& catalog = machine.catalog();

  StateId id_of(const CutState& s) const {
    const auto id = catalog.find(s);
    EXPECT_TRUE(id.has_value()) << to_string(s);
    return id.value_or(-1);
  }
};

// All-pairs distances by Floyd-Warshall over the graph rebuilt here from apply_event.
std::vector<std::vector<int>> floyd_warshall(const StateCatalog& catalog) {
  const int n = catalog.size();
  constexpr int kInfinity = std::numeric_limits<int>::max() / 4;
  std::vector<std::vector<int>> d(static_cast<std::size_t>(n), std::vector<int>(static_cast<std::size_t>(n), kInfinity));
  for (int s = 0; s < n; ++s) {
    d[static_cast<std::size_t>(s)][static_cast<std::size_t>(s)] = 0;
    for (const CutEvent& event : all_cut_events())
      if (const auto next = apply_event(catalog.at(s).state, event))
        d[static_cast<std::size_t>(s)][static_cast<std::size_t>(*catalog.find(*next))] = 1;
  }
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        auto& dij = d[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
        dij = std::min(dij, d[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)] +
                                d[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)]);
      }
  for (auto& row : d)
    for (int& x : row)
      if (x >= kInfinity) x = CutStateMachine::kUnreachable;
  return d;
}

TEST_F(StateMachineTest, EveryPairIsValidShortestOrUnreachable) {
  const auto reference = floyd_warshall(catalog);
  int reachable_pairs = 0;
  for (StateId from = 0; from < machine.state_count(); ++from)
    for (StateId to = 0; to < machine.state_count(); ++to) {
      const int expected = reference[static_cast<std::size_t>(from)][static_cast<std::size_t>(to)];
      ASSERT_EQ(machine.distance(from, to), expected) << from << " -> " << to;
      const auto events = machine.shortest_transitions(from, to);
      if (expected == CutStateMachine::kUnreachable) {
        EXPECT_FALSE(events.has_value());
        EXPECT_EQ(machine.plan_step(from, to).kind, StepKind::unreachable);
        EXPECT_EQ(machine.predecessor(from, to), -1);
        continue;
      }
      ++reachable_pairs;
      ASSERT_TRUE(events.has_value());
      ASSERT_EQ(static_cast<int>(events->size()), expected);
      CutState s = catalog.at(from).state;
      for (const CutEvent& event : *events) {
        const auto next = apply_event(s, event);
        ASSERT_TRUE(next.has_value()) << to_string(event) << " is illegal from " << to_string(s);
        s = *next;
      }
      EXPECT_EQ(s, catalog.at(to).state);
      if (from != to) {
        const StateId before = machine.predecessor(from, to);
        ASSERT_GE(before, 0);
        EXPECT_EQ(machine.distance(from, before) + 1, expected);
      }
    }
  // Not every pair: cut edges are never uncut and end states are absorbing.
  EXPECT_LT(reachable_pairs, machine.state_count() * machine.state_count());
  EXPECT_GT(reachable_pairs, machine.state_count());
}

TEST_F(StateMachineTest, EveryStateIsReachableFromStartAndEndStatesAreAbsorbing) {
  for (StateId s = 0; s < machine.state_count(); ++s) {
    EXPECT_NE(machine.distance(catalog.start(), s), CutStateMachine::kUnreachable) << to_string(catalog.at(s).state);
    if (machine.is_end_state(s)) {
      EXPECT_TRUE(machine.transitions_from(s).empty());
    } else {
      EXPECT_FALSE(machine.transitions_from(s).empty());
    }
  }
}

// delta commutes with relabelling: the machine has the tet's symmetry.
TEST_F(StateMachineTest, TransitionFunctionIsSymmetric) {
  for (const LabelledState& labelled : catalog.states())
    for (const CutEvent& event : all_cut_events())
      for (const TetPermutation& p : tet_symmetries()) {
        const auto next = apply_event(labelled.state, event);
        const auto image = apply_event(permuted(labelled.state, p), permuted(event, p));
        ASSERT_EQ(next.has_value(), image.has_value());
        if (next) {
          EXPECT_EQ(permuted(*next, p), *image);
        }
      }
}

TEST_F(StateMachineTest, NextStateAgreesWithApplyEvent) {
  for (StateId s = 0; s < machine.state_count(); ++s)
    for (const CutEvent& event : all_cut_events()) {
      const auto next = apply_event(catalog.at(s).state, event);
      const auto id = machine.next_state(s, event);
      ASSERT_EQ(next.has_value(), id.has_value());
      if (next) {
        EXPECT_EQ(catalog.at(*id).state, *next);
      }
    }
}

TEST_F(StateMachineTest, StartToEndStateWithinOneStepTakesTheShortcut) {
  for (StateId s = 0; s < machine.state_count(); ++s) {
    const StepPlan plan = machine.plan_step(catalog.start(), s);
    if (s == catalog.start()) {
      EXPECT_EQ(plan.kind, StepKind::unchanged);
    } else if (machine.is_end_state(s)) {
      EXPECT_EQ(plan.kind, StepKind::shortcut);
      EXPECT_TRUE(plan.events.empty());
    } else {
      EXPECT_EQ(plan.kind, StepKind::transitions);
      EXPECT_EQ(static_cast<int>(plan.events.size()), machine.distance(catalog.start(), s));
    }
  }
}

TEST_F(StateMachineTest, SkippedEventsAreReplayedInOrder) {
  // Cutting with e0 cut and the front on f2, f3, then within one step the blade sweeps over e1
  // and e2 and leaves: vertex 0 is cut off.
  CutState from;
  from.cut_edges = 0b000001;
  from.front_points = {0, 0, 1, 1};
  from.tool_inside = true;
  CutState to;
  to.cut_edges = 0b000111;
  const StepPlan plan = machine.plan_step(id_of(from), id_of(to));
  ASSERT_EQ(plan.kind, StepKind::transitions);
  ASSERT_EQ(plan.events.size(), 2u);
  EXPECT_EQ(plan.events[0].kind, CutEventKind::cross_edge);
  EXPECT_EQ(plan.events[1].kind, CutEventKind::exit_edge);
  EXPECT_EQ(catalog.class_of(id_of(to)).code, "0xA3");
  // An end state cannot change any more.
  EXPECT_EQ(machine.plan_step(id_of(to), id_of(from)).kind, StepKind::unreachable);
}

TEST_F(StateMachineTest, ObservationsMapToLabelledStates) {
  CutState blade_over_e3;  // e3 = (1,2) lies on faces f0 and f3
  blade_over_e3.cut_edges = 0b001000;
  blade_over_e3.front_points = {1, 0, 0, 1};
  blade_over_e3.tool_inside = true;
  const auto id = catalog.observe(blade_over_e3);
  ASSERT_TRUE(id.has_value());
  EXPECT_EQ(catalog.at(*id).state, blade_over_e3);
  EXPECT_EQ(catalog.class_of(*id).code, "0xC1");

  CutState through = {0b000111, {}, true};  // tool flag without front is dropped
  ASSERT_TRUE(catalog.observe(through).has_value());
  EXPECT_EQ(catalog.class_of(*catalog.observe(through)).code, "0xA3");

  CutState notch_left_behind = {0, {0, 0, 2, 0}, false};  // the tip went back out
  EXPECT_EQ(catalog.observe(notch_left_behind), catalog.start());

  CutState tip_and_blade_as_two_arcs = {0, {2, 2, 0, 0}, true};
  EXPECT_FALSE(catalog.observe(tip_and_blade_as_two_arcs).has_value());
  EXPECT_EQ(find_defect(StateCatalog::normalise_observation(tip_and_blade_as_two_arcs)),
            CutDefect::front_point_count);
}

TEST_F(StateMachineTest, BadIdsThrow) {
  EXPECT_THROW(machine.distance(-1, 0), std::out_of_range);
  EXPECT_THROW(machine.plan_step(0, machine.state_count()), std::out_of_range);
  EXPECT_THROW(catalog.at(machine.state_count()), std::out_of_range);
  CutState invalid = {0b000001, {}, false};
  EXPECT_THROW(apply_event(invalid, CutEvent::withdraw()), std::invalid_argument);
  EXPECT_THROW(CutEvent::cross_edge(0, 0), std::invalid_argument);  // e0 lies on f2 and f3
}

}  // namespace
}  // namespace softcut::cutting
