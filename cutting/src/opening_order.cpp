// NonProgressiveCutter::manifold_openings: which of the edge points a step may open do open
// (README "Non-progressive", "Opening order"), decided on OpeningPrediction's defect counts.

#include <set>
#include <vector>

#include "opening_prediction.h"

namespace softcut::cutting {

// All candidates open if that adds no defect (the usual case). Otherwise they are taken one at a
// time, in edge order, and each opens only if it adds no defect around it; the others stay joined
// and are tried again in the next step. Keeping a point joined never breaks conformity (a joined
// point is one node). In `mes` a mesh without defects stays without them while points wait (a
// tet cut now has only joined points, so its crack triangles are closed), so a choice without
// defects exists; in the hybrid, whose progressive tets re-pattern every step, it may not, and
// the greedy keeps the fewest (README "Opening order"). At the withdrawal everything opens
// (nothing is held any more).
std::set<fem::EdgeKey> NonProgressiveCutter::manifold_openings(const std::set<fem::EdgeKey>& candidates,
                                                               const std::vector<CutTet>& cut_now,
                                                               CutStepReport& report) const {
  if (candidates.empty()) return candidates;
  OpeningPrediction prediction(*this, cut_now, candidates);
  const int all_open = prediction.defects(candidates, candidates);
  if (all_open == 0) return candidates;
  std::set<fem::EdgeKey> accepted;
  for (const fem::EdgeKey& edge : candidates) {
    const std::set<fem::EdgeKey> region{edge};
    std::set<fem::EdgeKey> trial = accepted;
    trial.insert(edge);
    if (prediction.defects(trial, region) <= prediction.defects(accepted, region)) accepted.swap(trial);
  }
  // Never worse than opening everything.
  if (prediction.defects(accepted, candidates) > all_open) return candidates;
  report.counters.openings_deferred += static_cast<int>(candidates.size() - accepted.size());
  return accepted;
}

}  // namespace softcut::cutting
