#include "state_tables_markdown.h"

#include "softcut/cutting/subdivision_pattern.h"

#include <algorithm>
#include <map>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace softcut::cutting {
namespace {

std::string edge_list(std::uint8_t mask) {
  std::string text;
  for (int e = 0; e < kTetEdgeCount; ++e)
    if (mask >> e & 1u) text += (text.empty() ? "e" : " e") + std::to_string(e);
  return text.empty() ? "-" : text;
}

std::string face_list(const CutState& state) {
  std::string text;
  for (int f = 0; f < kTetFaceCount; ++f)
    for (int k = 0; k < state.front_points[static_cast<std::size_t>(f)]; ++k)
      text += (text.empty() ? "f" : " f") + std::to_string(f);
  return text.empty() ? "-" : text;
}

std::string mask_bits(std::uint8_t mask) {
  std::string bits;
  for (int e = kTetEdgeCount - 1; e >= 0; --e) bits += (mask >> e & 1u) ? '1' : '0';
  return bits;
}

std::string sequence_text(const std::vector<CutEvent>& events) {
  if (events.empty()) return "-";
  std::string text;
  for (const CutEvent& event : events) text += (text.empty() ? "" : ", ") + to_string(event);
  return text;
}

// The labelled id of each class's canonical representative.
std::vector<StateId> representative_ids(const StateCatalog& catalog) {
  std::vector<StateId> ids;
  for (const StateClass& c : catalog.classes()) ids.push_back(*catalog.find(c.representative));
  return ids;
}

void write_state_table(std::ostream& out, const StateCatalog& catalog) {
  out << "### Canonical states\n\n"
      << catalog.size() << " labelled states in " << catalog.classes().size()
      << " classes under the 24 symmetries. Edges and faces are those of the canonical tet; the "
         "mask lists e5 .. e0.\n\n"
      << "| code | phase | cut edges | mask | front points | labelled | chiral | description |\n"
      << "|---|---|---|---|---|---|---|---|\n";
  for (const StateClass& c : catalog.classes())
    out << "| " << c.code << " | " << to_string(c.phase) << " | "
        << edge_list(c.representative.cut_edges) << " | `" << mask_bits(c.representative.cut_edges)
        << "` | " << face_list(c.representative) << " | " << c.labelled_state_count << " | "
        << (c.chiral ? "yes" : "no") << " | " << c.description << " |\n";
  out << "\n";
}

void write_transition_table(std::ostream& out, const CutStateMachine& machine,
                            const std::vector<StateId>& representatives) {
  const StateCatalog& catalog = machine.catalog();
  out << "### Transitions\n\n"
      << "From each class's canonical state: the legal events grouped by kind and target class, "
         "how many labelled events of the group there are, and the first one (canonical labels).\n\n"
      << "| from | event | to | events | example |\n"
      << "|---|---|---|---|---|\n";
  int transition_count = 0;
  for (std::size_t c = 0; c < catalog.classes().size(); ++c) {
    // Group by (event kind, target class) in first-seen order.
    std::vector<std::tuple<CutEventKind, int, int, CutEvent>> groups;
    for (const Transition& t : machine.transitions_from(representatives[c])) {
      const int target_class = catalog.at(t.target).class_index;
      bool merged = false;
      for (auto& [kind, target, count, example] : groups)
        if (kind == t.event.kind && target == target_class) {
          ++count;
          merged = true;
        }
      if (!merged) groups.emplace_back(t.event.kind, target_class, 1, t.event);
    }
    for (const auto& [kind, target, count, example] : groups)
      out << "| " << catalog.classes()[c].code << " | " << to_string(kind) << " | "
          << catalog.classes()[static_cast<std::size_t>(target)].code << " | " << count << " | "
          << to_string(example) << " |\n";
  }
  for (StateId s = 0; s < machine.state_count(); ++s)
    transition_count += static_cast<int>(machine.transitions_from(s).size());
  out << "\nThe labelled graph has " << transition_count
      << " transitions; end states have none.\n\n";
}

void write_start_sequences(std::ostream& out, const CutStateMachine& machine,
                           const std::vector<StateId>& representatives) {
  const StateCatalog& catalog = machine.catalog();
  out << "### Shortest sequences from the start state\n\n"
      << "To each class's canonical state, as read from the BFS predecessor matrix. Within one "
         "step, start to an end state takes the shortcut (the MES pattern) instead.\n\n"
      << "| to | events | sequence |\n|---|---|---|\n";
  for (std::size_t c = 0; c < catalog.classes().size(); ++c) {
    const auto events = machine.shortest_transitions(catalog.start(), representatives[c]);
    out << "| " << catalog.classes()[c].code << " | "
        << (events ? std::to_string(events->size()) : std::string("unreachable")) << " | "
        << (events ? sequence_text(*events) : std::string("-")) << " |\n";
  }
  out << "\n";
}

void write_distance_matrix(std::ostream& out, const CutStateMachine& machine,
                           const std::vector<StateId>& representatives) {
  const StateCatalog& catalog = machine.catalog();
  const auto& classes = catalog.classes();
  out << "### Class distances\n\n"
      << "Row: from the canonical state of a class; column: fewest events to any labelled state "
         "of that class; `-` unreachable.\n\n| from \\ to |";
  for (const StateClass& c : classes) out << " " << c.code << " |";
  out << "\n|---|";
  for (std::size_t i = 0; i < classes.size(); ++i) out << "---|";
  out << "\n";
  for (std::size_t c = 0; c < classes.size(); ++c) {
    std::vector<int> best(classes.size(), CutStateMachine::kUnreachable);
    for (StateId s = 0; s < machine.state_count(); ++s) {
      const int d = machine.distance(representatives[c], s);
      int& slot = best[static_cast<std::size_t>(catalog.at(s).class_index)];
      if (d != CutStateMachine::kUnreachable && (slot == CutStateMachine::kUnreachable || d < slot))
        slot = d;
    }
    out << "| " << classes[c].code << " |";
    for (int d : best) out << " " << (d == CutStateMachine::kUnreachable ? std::string("-") : std::to_string(d)) << " |";
    out << "\n";
  }
}

std::string pattern_text(const SubdivisionPattern& pattern) {
  std::string text;
  for (const auto& tet : pattern.tets) {
    if (!text.empty()) text += "; ";
    for (std::size_t k = 0; k < tet.size(); ++k) {
      if (k > 0) text += ' ';
      text += to_string(tet[k]);
    }
  }
  return text;
}

void write_pattern_table(std::ostream& out, const StateCatalog& catalog) {
  out << "### Subdivision patterns\n\n"
      << "Per class, on its canonical tet: the family that uses it, the sub-tets over all 24 "
         "orders of the vertices' global ids (which decide face diagonals), the new nodes "
         "(edge-point copies `xa/b`, on the side of vertex a of edge {a,b}, and face points `fN`), "
         "and the sub-tets when the ids rise with the local index (v0 lowest). Each sub-tet is "
         "positively oriented.\n\n"
      << "| code | used as | sub-tets | new nodes | sub-tets, ids rising with the index |\n"
      << "|---|---|---|---|---|\n";
  std::array<int, 4> order{0, 1, 2, 3};
  for (const StateClass& c : catalog.classes()) {
    if (c.phase == CutPhase::start) continue;
    const bool end = c.phase == CutPhase::complete || c.phase == CutPhase::partial;
    const PatternFamily family = end ? PatternFamily::mes : PatternFamily::ss;
    int fewest = 1 << 20, most = 0;
    std::array<int, 4> rank{0, 1, 2, 3};
    do {
      const int n = static_cast<int>(canonical_pattern(family, c.representative, rank).tets.size());
      fewest = std::min(fewest, n);
      most = std::max(most, n);
    } while (std::next_permutation(rank.begin(), rank.end()));
    const SubdivisionPattern rising = canonical_pattern(family, c.representative, order);
    const std::string use = end ? "MES; SS final state"
                                : rising.new_node_count() == 0 ? "SS (tet kept whole)" : "SS temporary";
    out << "| " << c.code << " | " << use << " | "
        << (fewest == most ? std::to_string(fewest)
                           : std::to_string(fewest) + "-" + std::to_string(most))
        << " | " << rising.new_node_count() << " | " << pattern_text(rising) << " |\n";
  }
  out << "\n";
}

// The derived nodes of a pattern: "m3/0 = (x0/1 + x0/2) / 2; ...".
std::string derived_text(const SubdivisionPattern& pattern) {
  std::string text;
  for (const DerivedNode& d : pattern.derived) {
    if (!text.empty()) text += "; ";
    text += to_string(d.node) + " = (";
    for (std::size_t k = 0; k < d.parents.size(); ++k) text += (k > 0 ? " + " : "") + to_string(d.parents[k]);
    text += ") / " + std::to_string(d.parents.size());
  }
  return text;
}

// The sub-tet counts of a family under a face rule over all 24 id orders: "n" or "fewest-most".
std::string count_range(PatternFamily family, const CutState& representative, FaceRule faces) {
  int fewest = 1 << 20, most = 0;
  std::array<int, 4> rank{0, 1, 2, 3};
  do {
    const int n = static_cast<int>(canonical_pattern(family, representative, rank, faces).tets.size());
    fewest = std::min(fewest, n);
    most = std::max(most, n);
  } while (std::next_permutation(rank.begin(), rank.end()));
  return fewest == most ? std::to_string(fewest) : std::to_string(fewest) + "-" + std::to_string(most);
}

void write_symmetric_pattern_table(std::ostream& out, const StateCatalog& catalog) {
  out << "### Symmetric subdivision patterns (face rule chord-midpoint)\n\n"
      << "The progressive variants' default (subdivision_pattern.h): per class, the SS sub-tets "
         "and new nodes, the MES sub-tets when its chords are bisected (a shortcut beside SS "
         "tets; over the 24 id orders), the derived nodes (face midpoints `mF/v`, the copy on "
         "the side of vertex v of face F's chord midpoint; centres `c`, joined, or `cv`, the copy "
         "on the side of vertex v) with their parents, and the SS sub-tets when the ids rise with "
         "the local index.\n\n"
      << "| code | SS sub-tets | new nodes | MES sub-tets | derived nodes | SS sub-tets, ids rising with the index |\n"
      << "|---|---|---|---|---|---|\n";
  const std::array<int, 4> order{0, 1, 2, 3};
  for (const StateClass& c : catalog.classes()) {
    if (c.phase == CutPhase::start) continue;
    const bool end = c.phase == CutPhase::complete || c.phase == CutPhase::partial;
    const SubdivisionPattern rising =
        canonical_pattern(PatternFamily::ss, c.representative, order, FaceRule::chord_midpoint);
    out << "| " << c.code << " | " << rising.tets.size() << " | " << rising.new_node_count() << " | "
        << (end ? count_range(PatternFamily::mes, c.representative, FaceRule::chord_midpoint) : "-")
        << " | " << derived_text(rising) << " | " << pattern_text(rising) << " |\n";
  }
  out << "\n";
}

}  // namespace

void write_state_tables_markdown(std::ostream& out, const CutStateMachine& machine) {
  const auto representatives = representative_ids(machine.catalog());
  write_state_table(out, machine.catalog());
  write_transition_table(out, machine, representatives);
  write_start_sequences(out, machine, representatives);
  write_distance_matrix(out, machine, representatives);
  out << "\n";
  write_pattern_table(out, machine.catalog());
  write_symmetric_pattern_table(out, machine.catalog());
}

std::string state_tables_markdown(const CutStateMachine& machine) {
  std::ostringstream out;
  write_state_tables_markdown(out, machine);
  return out.str();
}

std::string with_tables_replaced(const std::string& document, const CutStateMachine& machine) {
  const std::string begin = kTablesBeginMarker;
  const std::string end = kTablesEndMarker;
  const auto begin_at = document.find(begin);
  const auto end_at = document.find(end);
  if (begin_at == std::string::npos || end_at == std::string::npos || end_at < begin_at)
    throw std::invalid_argument("with_tables_replaced: the document lacks the markers '" + begin +
                                "' ... '" + end + "' in that order");
  const auto body_at = begin_at + begin.size();
  return document.substr(0, body_at) + "\n" + state_tables_markdown(machine) +
         document.substr(end_at);
}

}  // namespace softcut::cutting
