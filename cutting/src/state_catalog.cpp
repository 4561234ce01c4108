#include "softcut/cutting/state_catalog.h"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <tuple>

namespace softcut::cutting {
namespace {

constexpr int kCodeCount = 1 << 15;

// The front-point placements with 0 or 2 points: none, or a multiset {f, g} with f <= g.
std::vector<std::array<std::uint8_t, 4>> front_placements() {
  std::vector<std::array<std::uint8_t, 4>> placements{{0, 0, 0, 0}};
  for (int f = 0; f < kTetFaceCount; ++f)
    for (int g = f; g < kTetFaceCount; ++g) {
      std::array<std::uint8_t, 4> counts{};
      ++counts[static_cast<std::size_t>(f)];
      ++counts[static_cast<std::size_t>(g)];
      placements.push_back(counts);
    }
  return placements;
}

// The paper's letter for a class: complete cuts A (3 cut edges), B (4); partial cuts and the
// cutting states that freeze into them C (1), D (2), E (3).
char class_letter(CutPhase phase, int cut_edges) {
  if (phase == CutPhase::complete) {
    if (cut_edges == 3) return 'A';
    if (cut_edges == 4) return 'B';
  } else if (phase == CutPhase::partial || phase == CutPhase::cutting) {
    if (cut_edges >= 1 && cut_edges <= 3) return static_cast<char>('C' + (cut_edges - 1));
  }
  throw std::logic_error("StateCatalog: no class letter for a " + std::string(to_string(phase)) +
                         " state with " + std::to_string(cut_edges) + " cut edges");
}

std::string class_code(const CutState& representative, CutPhase phase) {
  const int cut = representative.cut_edge_count();
  switch (phase) {
    case CutPhase::start: return "0x00";
    case CutPhase::cutting:
      return cut == 0 ? std::string("0x01") : std::string("0x") + class_letter(phase, cut) + "1";
    case CutPhase::complete:
    case CutPhase::partial: return std::string("0x") + class_letter(phase, cut) + "3";
  }
  return "?";
}

std::string class_description(const CutState& representative, CutPhase phase) {
  const int cut = representative.cut_edge_count();
  switch (phase) {
    case CutPhase::start: return "start: uncut";
    case CutPhase::cutting:
      switch (cut) {
        case 0: return "cutting: blade tip entered through one face, no edge cut yet";
        case 1: return "cutting: 1 edge cut, front on its two faces";
        case 2: return "cutting: 2 edges of one face cut";
        case 3: return "cutting: 3 edges forming a path cut";
        default: break;
      }
      break;
    case CutPhase::complete:
      if (cut == 3) return "A: complete, one vertex cut off (3-star)";
      if (cut == 4) return "B: complete, 2 + 2 vertices separated (4-cycle)";
      break;
    case CutPhase::partial:
      switch (cut) {
        case 1: return "C: partial, 1 cut edge";
        case 2: return "D: partial, 2 cut edges of one face";
        case 3: return "E: partial, 3 cut edges forming a path";
        default: break;
      }
      break;
  }
  throw std::logic_error("StateCatalog: unexpected " + std::string(to_string(phase)) +
                         " class " + to_string(representative));
}

}  // namespace

StateCatalog::StateCatalog() : id_by_code_(kCodeCount, -1) {
  // Enumerate labelled states, canonicalise, and collect classes keyed by canonical code.
  std::vector<std::pair<CutState, CanonicalForm>> found;
  std::map<std::uint16_t, CutState> representatives;
  for (unsigned mask = 0; mask < 64; ++mask)
    for (const auto& placement : front_placements())
      for (bool tool : {false, true}) {
        const CutState state{static_cast<std::uint8_t>(mask), placement, tool};
        if (!is_valid(state)) continue;
        const CanonicalForm canonical = canonicalize(state);
        found.emplace_back(state, canonical);
        representatives.emplace(canonical.state.code(), canonical.state);
      }

  for (const auto& [code, representative] : representatives) {
    const CutPhase phase = phase_of(representative);
    classes_.push_back({representative, phase, class_code(representative, phase),
                        class_description(representative, phase), 0, is_chiral(representative)});
  }
  std::sort(classes_.begin(), classes_.end(), [](const StateClass& a, const StateClass& b) {
    return std::tuple(static_cast<int>(a.phase), a.code) < std::tuple(static_cast<int>(b.phase), b.code);
  });
  for (std::size_t i = 0; i + 1 < classes_.size(); ++i)
    if (classes_[i].code == classes_[i + 1].code)
      throw std::logic_error("StateCatalog: two classes share the code " + classes_[i].code);

  std::map<std::uint16_t, int> class_by_code;
  for (std::size_t i = 0; i < classes_.size(); ++i)
    class_by_code[classes_[i].representative.code()] = static_cast<int>(i);

  // Labelled states in the order of their classes, then of their own codes.
  for (const auto& [state, canonical] : found) {
    const int class_index = class_by_code.at(canonical.state.code());
    states_.push_back({state, class_index, canonical.to_canonical, canonical.mirrored});
    ++classes_[static_cast<std::size_t>(class_index)].labelled_state_count;
  }
  std::sort(states_.begin(), states_.end(), [](const LabelledState& a, const LabelledState& b) {
    return std::tuple(a.class_index, a.state.code()) < std::tuple(b.class_index, b.state.code());
  });
  for (std::size_t i = 0; i < states_.size(); ++i)
    id_by_code_[states_[i].state.code()] = static_cast<StateId>(i);
  start_ = id_by_code_[CutState{}.code()];
}

const LabelledState& StateCatalog::at(StateId id) const {
  if (id < 0 || id >= size())
    throw std::out_of_range("StateCatalog::at: state id " + std::to_string(id) + " is not in 0.." +
                            std::to_string(size() - 1));
  return states_[static_cast<std::size_t>(id)];
}

const StateClass& StateCatalog::class_of(StateId id) const {
  return classes_[static_cast<std::size_t>(at(id).class_index)];
}

int StateCatalog::class_index(const std::string& code) const {
  for (std::size_t i = 0; i < classes_.size(); ++i)
    if (classes_[i].code == code) return static_cast<int>(i);
  throw std::invalid_argument("StateCatalog::class_index: no class has the code " + code);
}

std::optional<StateId> StateCatalog::find(const CutState& state) const {
  if ((state.cut_edges & ~0x3Fu) != 0) return std::nullopt;
  for (std::uint8_t count : state.front_points)
    if (count > 2) return std::nullopt;
  const StateId id = id_by_code_[state.code()];
  if (id < 0) return std::nullopt;
  return id;
}

CutState StateCatalog::normalise_observation(const CutState& observed) {
  CutState state = observed;
  if (state.front_point_count() == 0) state.tool_inside = false;
  const bool notch = state.cut_edges == 0 && state.front_point_count() == 2 &&
                     std::count(state.front_points.begin(), state.front_points.end(), 2) == 1;
  if (notch && !state.tool_inside) state = CutState{};
  return state;
}

std::optional<StateId> StateCatalog::observe(const CutState& observed) const {
  return find(normalise_observation(observed));
}

}  // namespace softcut::cutting
