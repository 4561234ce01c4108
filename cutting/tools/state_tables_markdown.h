#pragma once
// Markdown tables of the cut state machine, generated from its own data for cutting/README.md.

#include <ostream>
#include <string>

#include "softcut/cutting/state_machine.h"

namespace softcut::cutting {

// The generated block of cutting/README.md (everything between kTablesBeginMarker and
// kTablesEndMarker): canonical states, class transitions, shortest sequences from the start
// state, the class distance matrix, and the subdivision pattern of every class.
void write_state_tables_markdown(std::ostream& out, const CutStateMachine& machine);
std::string state_tables_markdown(const CutStateMachine& machine);

inline constexpr const char* kTablesBeginMarker = "<!-- BEGIN cutting_tables output -->";
inline constexpr const char* kTablesEndMarker = "<!-- END cutting_tables output -->";

// Replaces the text between the markers in `document` by the tables; throws
// std::invalid_argument if the markers are missing or out of order.
std::string with_tables_replaced(const std::string& document, const CutStateMachine& machine);

}  // namespace softcut::cutting
