#pragma once
// Global elastic forces, energy and stiffness of an ElasticBody: gather 4 positions per tet, call
// the batched corotational kernel (corotational_tet_batch.h) on kTetBatchWidth tets at a time,
// scatter into the global vector and the CSR matrix through the pattern's per-tet block
// positions (StiffnessPattern::tet_block_columns).
//
// Work split by row ownership: the nodes are cut into chunks, slabs along the longest axis of
// the rest shape holding about equal numbers of tet incidences; a chunk evaluates every tet with
// a node in its slab and writes only the rows (forces and matrix rows) of its own nodes. Tets
// across a slab boundary are evaluated by both chunks (a cross-section's worth per boundary), but
// there is no race and no lock. With one thread there is one chunk; with T threads, T chunks on
// small meshes and 4 T on large ones, claimed by the members of a team of threads kept across
// calls (worker_team.h): on a shared machine a member that is descheduled takes fewer chunks
// instead of holding the caller at a join.
//
// A node's rows (and its force) are cleared by the chunk that owns them just before its first
// tet adds to them, while they are in cache, instead of in a pass over the whole matrix first.
//
// Every entry receives its contributions in increasing tet id order whatever the chunks, and a
// batch lane's result does not depend on its batch: results are bitwise equal on any number of
// threads.

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "softcut/fem/corotational_tet.h"
#include "softcut/fem/elastic_body.h"
#include "softcut/fem/stiffness_pattern.h"

namespace softcut::fem {

namespace detail {
class WorkerTeam;
}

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
  ~CorotationalAssembler();
  // Copies share the thread team (a call that finds it busy runs its chunks on the caller).
  CorotationalAssembler(const CorotationalAssembler&) = default;
  CorotationalAssembler(CorotationalAssembler&&) noexcept = default;
  CorotationalAssembler& operator=(const CorotationalAssembler&) = default;
  CorotationalAssembler& operator=(CorotationalAssembler&&) noexcept = default;

  const ElasticBody& body() const { return *body_; }
  const StiffnessPattern& pattern() const { return pattern_; }

  // After a cut edited the mesh (and the body has rest data for the added tets): patches the
  // pattern in the touched rows (StiffnessPattern::patch) and updates the chunks: node ranges
  // stay, a new node joins the chunk of a lower-id neighbour, removed tets leave their chunks'
  // lists and added ones are merged in (lists stay in increasing id order, so results stay
  // bitwise equal to a rebuild's), and the first tet of every node whose tets changed is found
  // anew. The partition is redone when a chunk has grown 25% above the mean.
  PatternPatch update_topology(std::span<const TetId> removed_tets, std::span<const TetId> added_tets);

  // Threads used by assembly (1 to 64; default 1). Throws std::invalid_argument otherwise.
  void set_num_threads(int num_threads);
  // Chunks the work is cut into (see the top of this file): 1 with one thread.
  int num_chunks() const { return static_cast<int>(chunks_.size()); }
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
  // The same into a matrix of pattern().make_matrix(storage): with lower_triangle only the
  // entries at or below the diagonal are written (78 of a tet's 144), bitwise those of the full
  // assembly.
  void assemble_tangent(const Eigen::VectorXd& positions, StiffnessMode mode, ElasticForces& out,
                        SymmetricStorage storage, SparseMatrix& stiffness) const;

  // What the linearised implicit step needs of K, made in the same pass: writes W = weight K
  // (not K) into `weighted_stiffness` (of pattern().make_matrix()) and W velocity into
  // `weighted_stiffness_times_velocity`, both summed element by element (w K_e and (w K_e) v_e
  // come from the kernel, the product read back from the element matrix in cache), so that no
  // pass over the matrix follows the assembly. The same as weight * assemble_tangent's K and its
  // product with velocity, to rounding; bitwise the same on any number of threads. Throws
  // std::invalid_argument if a size does not match.
  void assemble_weighted_tangent(const Eigen::VectorXd& positions, const Eigen::VectorXd& velocity,
                                 StiffnessMode mode, double weight, ElasticForces& out,
                                 SparseMatrix& weighted_stiffness,
                                 Eigen::VectorXd& weighted_stiffness_times_velocity) const;
  // The same into a matrix of pattern().make_matrix(storage) (see assemble_tangent); W v is the
  // product with the whole W whatever the storage (it comes from the element matrices).
  void assemble_weighted_tangent(const Eigen::VectorXd& positions, const Eigen::VectorXd& velocity,
                                 StiffnessMode mode, double weight, ElasticForces& out, SymmetricStorage storage,
                                 SparseMatrix& weighted_stiffness,
                                 Eigen::VectorXd& weighted_stiffness_times_velocity) const;

 private:
  // The matrix outputs of one call: `values` of the pattern's entries get W = weight K; with
  // `velocity` set, stiffness_times_velocity (3 * num_nodes) gets W velocity.
  struct TangentOutputs {
    double* values = nullptr;
    double weight = 1.0;
    const double* velocity = nullptr;
    double* stiffness_times_velocity = nullptr;
  };
  template <bool with_stiffness, SymmetricStorage storage = SymmetricStorage::full>
  void assemble(const Eigen::VectorXd& positions, StiffnessMode mode, ElasticForces& out,
                const TangentOutputs& tangent) const;

  // The tets one chunk evaluates (increasing id) and, per tet, a 4-bit mask of the local nodes
  // whose rows it owns.
  struct AssemblyChunk {
    std::vector<TetId> tets;
    std::vector<std::uint8_t> owned_nodes;
  };
  struct AssemblyTeam;  // a WorkerTeam and the lock that makes one call at a time use it
  void partition();
  void update_partition(std::span<const NodeId> touched_nodes, std::span<const TetId> removed_tets,
                        std::span<const TetId> added_tets);
  int chunk_count() const;
  // first_tet_ of `nodes` (of every node if nullopt) from the mesh's node-to-tet incidence; then
  // idle_nodes_ anew.
  void update_first_tets(std::optional<std::span<const NodeId>> nodes);

  const ElasticBody* body_;
  StiffnessPattern pattern_;
  int num_threads_ = 1;
  ElementModel element_model_ = ElementModel::corotational;
  std::vector<AssemblyChunk> chunks_;
  std::vector<std::size_t> owner_;  // per node: the chunk that owns its rows
  std::vector<TetId> first_tet_;    // per node: its live tet of lowest id (kInvalidTet if none)
  std::vector<NodeId> idle_nodes_;  // nodes no live tet uses: rows and force set to zero serially
  std::shared_ptr<AssemblyTeam> team_;  // null with one thread
};

}  // namespace softcut::fem
