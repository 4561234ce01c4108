#pragma once
// Private to the library: how the implicit integrators pass a topology change on to their linear
// solver with the rows it altered (LinearSystemChange), shared by the built-in implicit
// integrators and the SUNDIALS one.

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <vector>

#include "softcut/fem/fem_system.h"
#include "softcut/fem/linear_solver.h"

namespace softcut::fem::detail {

// Passes topology changes on to the linear solver with the rows they altered, so that it can
// modify its factor in place. Integrators hear of a change without the system
// (Integrator::notify_topology_change(bool)), so the news waits for the next step, which reads
// from the system the dofs the changes since the last step touched (FemSystem::
// dofs_changed_since) and adds the dofs whose Dirichlet state changed (new constrained nodes
// are new dofs anyway). Several changes between two steps reach the solver as one.
class TopologyChangeForwarder {
 public:
  void note(bool pattern_changed) {
    pending_ = true;
    pattern_changed_ = pattern_changed_ || pattern_changed;
  }

  // Call at the start of each step, before the first LinearSolver::setup().
  void forward(const FemSystem& system, const std::vector<int>& constrained, LinearSolver& solver) {
    if (pending_) {
      LinearSystemChange change;
      change.pattern_changed = pattern_changed_;
      change.num_rows = static_cast<int>(system.num_dofs());
      // Without a step on this system since the last change, or without a change the system
      // recorded, nothing is known of the rows.
      if (&system != system_ || system.topology_revision() == revision_) {
        change.all_rows_changed = true;
      } else {
        change.changed_rows = system.dofs_changed_since(revision_);
        std::vector<int> dirichlet_changed;
        std::set_symmetric_difference(constrained_.begin(), constrained_.end(), constrained.begin(),
                                      constrained.end(), std::back_inserter(dirichlet_changed));
        std::vector<int> rows;
        std::set_union(change.changed_rows.begin(), change.changed_rows.end(), dirichlet_changed.begin(),
                       dirichlet_changed.end(), std::back_inserter(rows));
        change.changed_rows = std::move(rows);
      }
      solver.notify_topology_change(change);
    }
    pending_ = false;
    pattern_changed_ = false;
    system_ = &system;
    revision_ = system.topology_revision();
    constrained_ = constrained;
  }

 private:
  bool pending_ = false;
  bool pattern_changed_ = false;
  const FemSystem* system_ = nullptr;  // identity only: the system of the last step
  std::uint64_t revision_ = 0;         // its topology revision then
  std::vector<int> constrained_;       // its constrained dofs then (sorted)
};

}  // namespace softcut::fem::detail
