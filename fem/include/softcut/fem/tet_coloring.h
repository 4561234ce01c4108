#pragma once
// A colouring of the live tets such that no two tets of one colour share a node: the tets of a
// colour can be scattered into global arrays by several workers at once without races. The CPU
// assembler does not need it (it threads by row ownership, see corotational_assembler.h, which
// needs no barrier between colours); it is kept for schemes that process race-free batches,
// e.g. vectorised or GPU scatters.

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
