#include "softcut/cutting/canonical_form.h"

namespace softcut::cutting {

CanonicalForm canonicalize(const CutState& state) {
  CanonicalForm best{state, TetPermutation(), false};
  std::uint16_t best_code = state.code();
  for (const TetPermutation& p : tet_symmetries()) {
    const CutState candidate = permuted(state, p);
    const std::uint16_t code = candidate.code();
    // Strictly smaller wins; on a tie a rotation replaces a mirror (tet_symmetries() starts with
    // the identity, so the first rotation found is kept among rotations).
    if (code < best_code || (code == best_code && best.mirrored && !p.is_mirror())) {
      best = {candidate, p, p.is_mirror()};
      best_code = code;
    }
  }
  return best;
}

bool is_chiral(const CutState& state) {
  for (const TetPermutation& p : tet_symmetries())
    if (p.is_mirror() && permuted(state, p) == state) return false;
  return true;
}

}  // namespace softcut::cutting
