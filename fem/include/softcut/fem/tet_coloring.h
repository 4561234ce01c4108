#pragma once
// A colouring of the live tets such that no two tets of one colour share a node, so the tets of a
// colour can be scattered into global arrays by several threads at once without races. Assembly
// visits colours in order and tets in increasing id within a colour, on any number of threads, so
// every global entry receives its additions in the same order: threaded and serial results are
// bitwise equal.

#include <vector>

#include "softcut/fem/tet_mesh.h"

namespace softcut::fem {

struct TetColoring {
  std::vector<std::vector<TetId>> tets_of_color;  // each list in increasing tet id
  std::vector<int> color_of_tet;                  // per slot, -1 for dead slots
};

// Greedy first-fit in increasing tet id: each tet gets the smallest colour no earlier tet sharing
// one of its nodes has. Uses at most (max tets sharing one tet's nodes) + 1 colours.
TetColoring color_tets(const TetMesh& mesh);

}  // namespace softcut::fem
