#pragma once
// Global elastic forces, energy and stiffness of an ElasticBody: gather 4 positions per tet, call
// the batched corotational kernel (corotational_tet_batch.h) on kTetBatchWidth tets at a time,
// scatter into the global vector and the CSR matrix through the pattern's per-tet block
// positions (StiffnessPattern::tet_block_columns).
//
// Threading by row ownership: the nodes are split into num_threads slabs along the longest axis
// of the rest shape, holding about equal numbers of tet incidences; thread t evaluates every tet
// with a node in its slab and clears and writes only the rows (forces and matrix rows) of its own
// nodes. Tets across a slab boundary are evaluated by both threads (a cross-section's worth: on
// two threads, 3.3 / 1.4 / 0.9 % of the tets of the 10 x 1 x 1 beam at 3.8k / 31k / 104k tets,
// where contiguous node id ranges cost 31 / 14 / 9 %), but there is no race and no barrier, so a busy
// second core does not stall the first. Every entry receives its contributions in increasing tet
// id order on any thread count, and a batch lane's result does not depend on its batch: threaded
// results are bitwise equal to the serial ones.

#include <Eigen/Core>

#include <cstdint>
#include <span>
#include <vector>

#include "softcut/fem/corotational_tet.h"
#include "softcut/fem/elastic_body.h"
#include "softcut/fem/stiffness_pattern.h"

namespace softcut::fem {

struct ElasticForces {
  Eigen::VectorXd forces;           // f = -dE/dx, 3 * num_nodes [N]
  double elastic_energy = 0.0;      // [J]
  int inverted_tets = 0;            // tets with det F <= 0
  int warped_fallback_tets = 0;     // exact_tangent only: tets where dR/dx was singular
  std::vector<double> tet_energies; // per tet slot [J] (0 for dead slots)
};

class CorotationalAssembler {
 public:
  // Keeps a reference to `body` (and through it the mesh). Builds the pattern and the thread
  // partition of the mesh as it is now.
  explicit CorotationalAssembler(const ElasticBody& body);

  const ElasticBody& body() const { return *body_; }
  const StiffnessPattern& pattern() const { return pattern_; }

  // After a cut edited the mesh (and the body has rest data for the added tets): patches the
  // pattern in the touched rows (StiffnessPattern::patch) and updates the thread partition: node
  // ranges stay, a new node joins the thread of a lower-id neighbour, removed tets leave their
  // threads' lists and added ones are merged in (lists stay in increasing id order, so results
  // stay bitwise equal to a rebuild's). The partition is redone when a thread has grown 25%
  // above the mean.
  PatternPatch update_topology(std::span<const TetId> removed_tets, std::span<const TetId> added_tets);

  // Threads used by assembly (1 to 64; default 1). Throws std::invalid_argument otherwise.
  void set_num_threads(int num_threads);
  // The element model of every tet (corotational by default).
  void set_element_model(ElementModel model) { element_model_ = model; }
  ElementModel element_model() const { return element_model_; }
  int num_threads() const { return num_threads_; }

  // Forces and energy at `positions` (3 * num_nodes).
  void assemble_forces(const Eigen::VectorXd& positions, ElasticForces& out) const;

  // Forces, energy and K = -df/dx. `stiffness` must have this assembler's pattern (from
  // pattern().make_matrix()); its values are overwritten.
  void assemble_tangent(const Eigen::VectorXd& positions, StiffnessMode mode, ElasticForces& out,
                        SparseMatrix& stiffness) const;

 private:
  template <bool with_stiffness>
  void assemble(const Eigen::VectorXd& positions, StiffnessMode mode, ElasticForces& out,
                SparseMatrix* stiffness) const;

  // The tets one thread evaluates (increasing id) and, per tet, a 4-bit mask of the local nodes
  // whose rows it owns.
  struct ThreadShare {
    std::vector<TetId> tets;
    std::vector<std::uint8_t> owned_nodes;
  };
  void partition();
  void update_partition(std::span<const TetId> removed_tets, std::span<const TetId> added_tets);

  const ElasticBody* body_;
  StiffnessPattern pattern_;
  int num_threads_ = 1;
  ElementModel element_model_ = ElementModel::corotational;
  std::vector<ThreadShare> shares_;
  std::vector<std::size_t> owner_;  // per node: the thread that owns its rows
};

}  // namespace softcut::fem
