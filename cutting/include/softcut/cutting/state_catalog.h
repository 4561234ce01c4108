#pragma once
// Every valid labelled cut state of one tet, grouped into canonical classes with display names.
//
// Class codes follow Zhang et al. 2009 where the paper names them: 0x00 is the start state and
// 0xA3 .. 0xE3 the five end states. The high nibble is the topology class, the low nibble 3 means
// "final". The paper does not list its in-progress codes; ours are 0x01 (tip entered through a
// face, no edge cut) and 0xC1 / 0xD1 / 0xE1 (cutting, with the cut edges and front of the
// partial class of the same letter), so low nibble 1 means "the tool is inside".

#include <optional>
#include <string>
#include <vector>

#include "softcut/cutting/canonical_form.h"
#include "softcut/cutting/cut_state.h"

namespace softcut::cutting {

using StateId = int;  // index into StateCatalog's labelled states

// One canonical class: a state up to the tet's 24 symmetries.
struct StateClass {
  CutState representative;      // canonical form (minimal code)
  CutPhase phase;
  std::string code;             // "0x00", "0x01", "0xC1", ..., "0xA3", ..., "0xE3"
  std::string description;      // one line for tables
  int labelled_state_count = 0;  // size of the orbit under S4
  bool chiral = false;          // needs the mirror operation (see canonical_form.h)
};

// One labelled state with the way to its class's canonical tet.
struct LabelledState {
  CutState state;
  int class_index = -1;
  TetPermutation to_canonical;  // permuted(state, to_canonical) == class representative
  bool mirrored = false;        // to_canonical is odd
};

class StateCatalog {
 public:
  // Enumerates all valid states (cut-edge masks x front-point placements x tool flag) and their
  // classes; classes are ordered by phase (start, cutting, complete, partial), then by code.
  StateCatalog();

  int size() const { return static_cast<int>(states_.size()); }
  const LabelledState& at(StateId id) const;
  const std::vector<LabelledState>& states() const { return states_; }
  const std::vector<StateClass>& classes() const { return classes_; }
  const StateClass& class_of(StateId id) const;
  // Index of the class with this code ("0xA3"); throws std::invalid_argument if there is none.
  int class_index(const std::string& code) const;

  StateId start() const { return start_; }

  // The id of exactly this labelled state, or nullopt if it is not valid.
  std::optional<StateId> find(const CutState& state) const;

  // What the geometric cutter calls every step with the cut it observed on a tet, in the tet's
  // local labels. The observation is normalised first: the tool flag is dropped when there are no
  // front points (the tool overlapping an uncut or cut-through tet changes nothing), and a
  // frozen notch (front points on one face, no cut edge, tool gone) becomes the start state, as
  // the withdraw event does. nullopt if the result still breaks the rule; find_defect(normalised
  // observation) says why.
  std::optional<StateId> observe(const CutState& observed) const;
  static CutState normalise_observation(const CutState& observed);

 private:
  std::vector<LabelledState> states_;
  std::vector<StateClass> classes_;
  std::vector<StateId> id_by_code_;  // indexed by CutState::code(), -1 if invalid
  StateId start_ = -1;
};

}  // namespace softcut::cutting
