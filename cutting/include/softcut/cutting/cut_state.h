#pragma once
// The cut state of one tetrahedron, in the tet's own local numbering (a "labelled" state), and
// the consistency rule that decides whether it describes a cut the machine can represent.
//
// Model (cutting/README.md, "State encoding"). Inside one tet the cut surface swept so far is a
// disk. Its boundary is one closed loop made of
//   - arcs on the tet's faces, whose ends are edge points (where the cut crosses an edge; at most
//     one per edge) or front points (see below), and
//   - one front arc inside the tet: the crack front. While the tool is inside it is the blade
//     (plus the path of the blade tip if the tip is inside); after the tool has left it is the
//     frozen crack tip of a partial cut.
// Front points are where the front arc meets the faces: 0 (no front: uncut, or cut through) or 2.
//
// Consistency rule (verified by brute force and by random planar cuts in tests/cutting):
//   1. 0 or 2 front points;
//   2. every face holds 0 or 2 boundary points (its cut edges plus its front points): an arc on a
//      face has two ends, and a face crossed by two arcs (only possible for a cut surface that is
//      curved within one tet) has no pattern;
//   3. the boundary points form a single loop (one disk, not two pieces).
// Rule 2 makes every boundary point have exactly two neighbours on the loop, so rule 3 reduces to
// connectivity.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "softcut/cutting/tet_symmetry.h"

namespace softcut::cutting {

struct CutState {
  std::uint8_t cut_edges = 0;                      // bit e set: local edge e holds an edge point
  std::array<std::uint8_t, 4> front_points{};      // front_points[f]: front points on local face f
  bool tool_inside = false;                        // the blade still intersects the tet

  bool edge_is_cut(int local_edge) const;
  int cut_edge_count() const;
  int front_point_count() const;
  // Cut edges of face f plus front points on face f.
  int boundary_points_on_face(int local_face) const;
  // A code unique per state: bits 8..13 the cut-edge mask, bits 2f..2f+1 the front points on
  // face f, bit 14 the tool flag. Canonical forms minimise it, so fewer and lower-numbered cut
  // edges win first.
  std::uint16_t code() const;

  friend bool operator==(const CutState&, const CutState&) = default;
};

// Where a valid state stands in the life of a tet.
enum class CutPhase {
  start,     // nothing cut, no front
  cutting,   // front points present and the tool inside: the front moves with the blade
  complete,  // cut through: edge points only, no front (end classes A, B)
  partial,   // front points frozen after the tool left (end classes C, D, E)
};

// Why a state is not representable; `none` for a valid one.
enum class CutDefect {
  none,
  front_point_count,   // not 0 or 2 front points (e.g. the blade and its tip's path as two arcs)
  face_crossed_twice,  // a face holds more than 2 boundary points
  face_count_odd,      // a face holds exactly 1 boundary point: an arc with a loose end
  tool_without_front,  // tool flag set but no front points (normalise observations first)
  frozen_notch,        // front points on one face, no cut edge, tool gone (normalises to start)
  disconnected,        // the boundary points form two loops
};

std::string_view to_string(CutDefect defect);
std::string_view to_string(CutPhase phase);

// The first rule the state breaks, in the order of the enum.
CutDefect find_defect(const CutState& state);
inline bool is_valid(const CutState& state) { return find_defect(state) == CutDefect::none; }

// Phase of a valid state; throws std::invalid_argument (naming the defect) for an invalid one.
CutPhase phase_of(const CutState& state);

// The same cut seen after relabelling the tet's vertices by `permutation`.
CutState permuted(const CutState& state, const TetPermutation& permutation);

// E.g. "E{e0,e3} F{f1,f2} tool-inside"; "uncut" for the start state.
std::string to_string(const CutState& state);

}  // namespace softcut::cutting
