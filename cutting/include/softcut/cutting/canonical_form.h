#pragma once
// Canonical form of a cut state under the 24 symmetries of the tet.
//
// Each topological pattern is stored once, on a canonical tet; a real tet's state maps onto it by
// a vertex permutation (Bielser et al. 2004's "rotation" and "mirror" operations). The canonical
// representative is the relabelling with the smallest CutState::code(). Among the permutations
// reaching it an even one (a rotation) is preferred, so `mirrored` is true only for chiral
// classes, whose mirror image no rotation reaches.

#include "softcut/cutting/cut_state.h"
#include "softcut/cutting/tet_symmetry.h"

namespace softcut::cutting {

struct CanonicalForm {
  CutState state;               // the canonical representative
  TetPermutation to_canonical;  // permuted(labelled, to_canonical) == state
  bool mirrored = false;        // to_canonical is odd: flip sub-tets carried back from templates
};

CanonicalForm canonicalize(const CutState& state);

// True if no rotation maps the state onto its mirror image, i.e. every symmetry fixing the state
// is a rotation: the class splits into two rotation classes and needs the mirror operation.
bool is_chiral(const CutState& state);

}  // namespace softcut::cutting
