#pragma once
// NonProgressiveCutter::resolve_cut_pieces (non_progressive_cutter.h), for its two users: the
// cutter's cut_pieces, which makes the nodes, and its opening prediction, which names them with
// provisional ids.

#include <cstddef>
#include <vector>

#include "cut_geometry.h"
#include "softcut/cutting/derived_nodes.h"
#include "softcut/cutting/non_progressive_cutter.h"

namespace softcut::cutting {

template <class NodeFor, class Derive>
std::vector<fem::TetNodes> NonProgressiveCutter::resolve_cut_pieces(const fem::TetNodes& nodes, StateId end_state,
                                                                    PatternFamily family, NodeFor&& node_for,
                                                                    Derive&& derive) const {
  if (!has_snapped_vertex(nodes)) return resolve_sub_tets(end_pattern(nodes, end_state, family), nodes, node_for, derive);
  std::vector<fem::TetNodes> pieces;
  for (const auto& sub_tet : snapped_pattern(nodes)) {
    fem::TetNodes ids{};
    for (std::size_t k = 0; k < 4; ++k) ids[k] = node_for(sub_tet[k]);
    pieces.push_back(ids);
  }
  // A symmetric hull tet bisects its bisected faces' chords as its neighbours there do.
  detail::bisect_chord_halves(pieces, snapped_chord_halves(nodes), node_for, derive);
  return pieces;
}

}  // namespace softcut::cutting
