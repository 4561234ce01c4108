#include "softcut/fem/corotational_assembler.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>

#include "softcut/fem/corotational_tet_batch.h"
#include "softcut/fem/fem_state.h"
#include "worker_team.h"

namespace softcut::fem {
namespace {
constexpr int kMaxAssemblyThreads = 64;
// With more than one thread, kChunksPerThread chunks per thread once every chunk would still
// hold kMinTetsPerChunk tets: a member that starts late or is descheduled then leaves only a
// small part of the work to wait for. Every chunk boundary adds a cross-section of tets that two
// chunks evaluate (on the 10 x 1 x 1 beam with 8 chunks: 8.7 % of the tets at 31k tets, 5.8 % at
// 104k); below the threshold, one chunk per thread.
constexpr int kChunksPerThread = 4;
constexpr std::size_t kMinTetsPerChunk = 2048;

// The lower-triangle part of one lane's element matrix (layout in StiffnessPattern), for the
// local nodes in `owned` (bit a: node a's rows are this chunk's): the full 3 x 3 blocks of the
// pairs of distinct nodes, in the rows of the node with the larger id, and the lower halves of
// the 4 diagonal blocks: 78 of the 144 entries. The nodes are visited in increasing id order
// (ranks from branch-free comparisons), so that the node at rank p has exactly the nodes of
// ranks 0 .. p - 1 below it: the loops have fixed trip counts instead of a data-dependent branch
// per block, and each block's entries sit at constant offsets from one address. Rows of the
// nodes in `first_use` are cleared first. Each entry still receives the tets in increasing id
// order, and the values added are those the full scatter adds to the same entries: the result is
// bitwise the lower triangle of the full assembly's.
inline void scatter_lower_triangle(const StiffnessPattern& pattern, double* values, const CorotationalTetBatch& batch,
                                   int lane, const TetNodes& nodes, unsigned owned, unsigned first_use,
                                   const std::array<int, 16>& block_columns) {
  std::array<int, 4> sorted{};  // local nodes in increasing id order
  for (int b = 0; b < 4; ++b) {
    int rank = 0;
    for (int c = 0; c < 4; ++c) rank += nodes[c] < nodes[b] ? 1 : 0;
    sorted[static_cast<std::size_t>(rank)] = b;
  }
  const double* const lane_entries = &batch.stiffness[0][lane];
  for (int p = 0; p < 4; ++p) {
    const int a = sorted[static_cast<std::size_t>(p)];
    if ((owned & (1u << a)) == 0) continue;
    const NodeId node = nodes[a];
    double* const row0 = values + pattern.lower_node_offset(node);
    const std::ptrdiff_t width = pattern.lower_block_width(node);
    double* const row1 = row0 + width + 1;
    double* const row2 = row1 + width + 2;
    if ((first_use & (1u << a)) != 0) std::fill(row0, row0 + 3 * width + 6, 0.0);
    // Element entry (3 a + k, 3 b + l) of the lane is at lane_entries[(12 (3 b + l) + 3 a + k) W]
    // (W = kTetBatchWidth): one address per block, then constant offsets.
    constexpr std::ptrdiff_t kW = kTetBatchWidth;
    for (int q = 0; q < p; ++q) {
      const int b = sorted[static_cast<std::size_t>(q)];
      const std::ptrdiff_t column = block_columns[static_cast<std::size_t>(4 * a + b)];
      const double* const block = lane_entries + (36 * b + 3 * a) * kW;
      for (int l = 0; l < 3; ++l) {
        row0[column + l] += block[(12 * l) * kW];
        row1[column + l] += block[(12 * l + 1) * kW];
        row2[column + l] += block[(12 * l + 2) * kW];
      }
    }
    // Diagonal block (column 3 s_i = width): entry (k, l) for l <= k.
    const double* const diagonal = lane_entries + (39 * a) * kW;  // element entry (3 a, 3 a)
    row0[width] += diagonal[0];
    row1[width] += diagonal[kW];
    row1[width + 1] += diagonal[13 * kW];
    row2[width] += diagonal[2 * kW];
    row2[width + 1] += diagonal[14 * kW];
    row2[width + 2] += diagonal[26 * kW];
  }
}
}  // namespace

struct CorotationalAssembler::AssemblyTeam {
  explicit AssemblyTeam(int threads) : team(threads) {}
  detail::WorkerTeam team;
  std::mutex busy;  // held by the call running a loop on the team
};

CorotationalAssembler::CorotationalAssembler(const ElasticBody& body)
    : body_(&body), pattern_(body.mesh()) {
  update_first_tets(std::nullopt);
  partition();
}

CorotationalAssembler::~CorotationalAssembler() = default;

PatternPatch CorotationalAssembler::update_topology(std::span<const TetId> removed_tets,
                                                   std::span<const TetId> added_tets) {
  // The nodes whose set of live tets changed, read before the patch re-indexes re-used slots.
  std::vector<NodeId> touched;
  for (TetId tet : removed_tets)
    if (tet >= 0 && static_cast<std::size_t>(tet) < pattern_.num_tet_slots())
      for (NodeId node : pattern_.tet_nodes(tet)) touched.push_back(node);
  PatternPatch patch = pattern_.patch(body_->mesh(), removed_tets, added_tets);
  for (TetId tet : added_tets)
    for (NodeId node : body_->mesh().tet(tet)) touched.push_back(node);
  for (std::size_t node = first_tet_.size(); node < body_->mesh().num_nodes(); ++node)
    touched.push_back(static_cast<NodeId>(node));
  std::sort(touched.begin(), touched.end());
  touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
  update_partition(touched, removed_tets, added_tets);
  return patch;
}

void CorotationalAssembler::set_num_threads(int num_threads) {
  if (num_threads < 1 || num_threads > kMaxAssemblyThreads)
    throw std::invalid_argument("CorotationalAssembler::set_num_threads: need 1 to 64 threads (got " +
                                std::to_string(num_threads) + ")");
  num_threads_ = num_threads;
  team_ = num_threads > 1 ? std::make_shared<AssemblyTeam>(num_threads) : nullptr;
  partition();
}

int CorotationalAssembler::chunk_count() const {
  if (num_threads_ == 1) return 1;
  const std::size_t many = static_cast<std::size_t>(kChunksPerThread * num_threads_);
  return body_->mesh().num_tets() >= many * kMinTetsPerChunk ? static_cast<int>(many) : num_threads_;
}

void CorotationalAssembler::update_first_tets(std::optional<std::span<const NodeId>> nodes) {
  const TetMesh& mesh = body_->mesh();
  first_tet_.resize(mesh.num_nodes(), kInvalidTet);
  const auto update = [&](NodeId node) {
    const auto tets = mesh.tets_of_node(node);
    first_tet_[static_cast<std::size_t>(node)] = tets.empty() ? kInvalidTet : *std::min_element(tets.begin(), tets.end());
  };
  if (nodes) {
    for (NodeId node : *nodes) update(node);
  } else {
    for (std::size_t node = 0; node < mesh.num_nodes(); ++node) update(static_cast<NodeId>(node));
  }
  idle_nodes_.clear();
  for (std::size_t node = 0; node < first_tet_.size(); ++node)
    if (first_tet_[node] == kInvalidTet) idle_nodes_.push_back(static_cast<NodeId>(node));
}

void CorotationalAssembler::partition() {
  const TetMesh& mesh = body_->mesh();
  const std::size_t num_nodes = mesh.num_nodes();
  // Slabs: the nodes in order along the longest axis of the rest bounding box (ties by id), cut
  // into runs holding about equal numbers of tet incidences (the kernel and scatter work).
  const auto chunks = static_cast<std::size_t>(chunk_count());
  std::vector<std::size_t> owner(num_nodes, 0);
  std::vector<NodeId> order(num_nodes);
  for (std::size_t node = 0; node < num_nodes; ++node) order[node] = static_cast<NodeId>(node);
  if (chunks > 1 && num_nodes > 0) {
    Eigen::AlignedBox3d box;
    for (const Vec3& p : mesh.rest_positions()) box.extend(p);
    Eigen::Index axis = 0;
    box.diagonal().maxCoeff(&axis);
    std::stable_sort(order.begin(), order.end(), [&](NodeId a, NodeId b) {
      return mesh.rest_position(a)(axis) < mesh.rest_position(b)(axis);
    });
  }
  const double total_incidences = 4.0 * static_cast<double>(mesh.num_tets());
  double running = 0.0;
  for (NodeId node : order) {
    owner[static_cast<std::size_t>(node)] =
        std::min(chunks - 1, static_cast<std::size_t>(running * static_cast<double>(chunks) /
                                                      std::max(total_incidences, 1.0)));
    running += static_cast<double>(mesh.tets_of_node(node).size());
  }
  owner_ = owner;
  chunks_.assign(chunks, AssemblyChunk{});
  mesh.for_each_tet([&](TetId tet, const TetNodes& nodes) {
    // The distinct owners of the tet's nodes, each with the mask of the local nodes it owns.
    std::array<std::size_t, 4> owners{};
    std::array<std::uint8_t, 4> masks{};
    int distinct = 0;
    for (int a = 0; a < 4; ++a) {
      const std::size_t chunk = owner[static_cast<std::size_t>(nodes[a])];
      int k = 0;
      while (k < distinct && owners[static_cast<std::size_t>(k)] != chunk) ++k;
      if (k == distinct) owners[static_cast<std::size_t>(distinct++)] = chunk;
      masks[static_cast<std::size_t>(k)] |= static_cast<std::uint8_t>(1u << a);
    }
    for (int k = 0; k < distinct; ++k) {
      AssemblyChunk& chunk = chunks_[owners[static_cast<std::size_t>(k)]];
      chunk.tets.push_back(tet);
      chunk.owned_nodes.push_back(masks[static_cast<std::size_t>(k)]);
    }
  });
}

void CorotationalAssembler::update_partition(std::span<const NodeId> touched_nodes,
                                             std::span<const TetId> removed_tets,
                                             std::span<const TetId> added_tets) {
  const TetMesh& mesh = body_->mesh();
  const std::size_t old_nodes = owner_.size();
  owner_.resize(mesh.num_nodes(), 0);
  for (std::size_t node = old_nodes; node < mesh.num_nodes(); ++node) {
    NodeId lowest = static_cast<NodeId>(node);
    for (TetId tet : mesh.tets_of_node(static_cast<NodeId>(node)))
      for (NodeId other : mesh.tet(tet)) lowest = std::min(lowest, other);
    owner_[node] = owner_[static_cast<std::size_t>(lowest)];  // itself (0) for an orphan
  }
  update_first_tets(touched_nodes);
  std::vector<char> removed(mesh.tet_slot_count(), 0);
  for (TetId tet : removed_tets) removed[static_cast<std::size_t>(tet)] = 1;
  std::vector<TetId> added(added_tets.begin(), added_tets.end());
  std::sort(added.begin(), added.end());

  std::size_t largest = 0;
  for (std::size_t c = 0; c < chunks_.size(); ++c) {
    AssemblyChunk& chunk = chunks_[c];
    AssemblyChunk updated;
    updated.tets.reserve(chunk.tets.size() + added.size());
    updated.owned_nodes.reserve(chunk.tets.size() + added.size());
    std::size_t next_added = 0;
    const auto merge_added_below = [&](TetId limit) {
      for (; next_added < added.size() && added[next_added] < limit; ++next_added) {
        const TetNodes& nodes = mesh.tet(added[next_added]);
        std::uint8_t mask = 0;
        for (int a = 0; a < 4; ++a)
          if (owner_[static_cast<std::size_t>(nodes[a])] == c) mask |= static_cast<std::uint8_t>(1u << a);
        if (mask != 0) {
          updated.tets.push_back(added[next_added]);
          updated.owned_nodes.push_back(mask);
        }
      }
    };
    for (std::size_t k = 0; k < chunk.tets.size(); ++k) {
      const TetId tet = chunk.tets[k];
      merge_added_below(tet);
      if (removed[static_cast<std::size_t>(tet)]) continue;
      updated.tets.push_back(tet);
      updated.owned_nodes.push_back(chunk.owned_nodes[k]);
    }
    merge_added_below(static_cast<TetId>(mesh.tet_slot_count()));
    chunk = std::move(updated);
    largest = std::max(largest, chunk.tets.size());
  }
  // Rebalance when one chunk carries much more than its part of the work, or when the mesh
  // crossed the size at which the number of chunks changes.
  const double mean = static_cast<double>(mesh.num_tets()) / static_cast<double>(chunks_.size());
  if ((chunks_.size() > 1 && static_cast<double>(largest) > 1.25 * mean + 64.0) ||
      static_cast<int>(chunks_.size()) != chunk_count())
    partition();
}

void CorotationalAssembler::assemble_forces(const Eigen::VectorXd& positions,
                                            ElasticForces& out) const {
  assemble<false>(positions, StiffnessMode::warped, out, TangentOutputs{});
}

void CorotationalAssembler::assemble_tangent(const Eigen::VectorXd& positions, StiffnessMode mode,
                                             ElasticForces& out, SparseMatrix& stiffness) const {
  assemble_tangent(positions, mode, out, SymmetricStorage::full, stiffness);
}

void CorotationalAssembler::assemble_tangent(const Eigen::VectorXd& positions, StiffnessMode mode,
                                             ElasticForces& out, SymmetricStorage storage,
                                             SparseMatrix& stiffness) const {
  if (stiffness.rows() != pattern_.num_dofs() || stiffness.nonZeros() != pattern_.num_entries(storage))
    throw std::invalid_argument(
        "CorotationalAssembler::assemble_tangent: stiffness matrix does not have the pattern");
  const TangentOutputs tangent{.values = stiffness.valuePtr()};
  if (storage == SymmetricStorage::full)
    assemble<true, SymmetricStorage::full>(positions, mode, out, tangent);
  else
    assemble<true, SymmetricStorage::lower_triangle>(positions, mode, out, tangent);
}

void CorotationalAssembler::assemble_weighted_tangent(const Eigen::VectorXd& positions,
                                                      const Eigen::VectorXd& velocity, StiffnessMode mode,
                                                      double weight, ElasticForces& out,
                                                      SparseMatrix& weighted_stiffness,
                                                      Eigen::VectorXd& weighted_stiffness_times_velocity) const {
  assemble_weighted_tangent(positions, velocity, mode, weight, out, SymmetricStorage::full, weighted_stiffness,
                            weighted_stiffness_times_velocity);
}

void CorotationalAssembler::assemble_weighted_tangent(const Eigen::VectorXd& positions,
                                                      const Eigen::VectorXd& velocity, StiffnessMode mode,
                                                      double weight, ElasticForces& out, SymmetricStorage storage,
                                                      SparseMatrix& weighted_stiffness,
                                                      Eigen::VectorXd& weighted_stiffness_times_velocity) const {
  if (weighted_stiffness.rows() != pattern_.num_dofs() ||
      weighted_stiffness.nonZeros() != pattern_.num_entries(storage))
    throw std::invalid_argument(
        "CorotationalAssembler::assemble_weighted_tangent: matrix does not have the pattern");
  if (velocity.size() != pattern_.num_dofs())
    throw std::invalid_argument("CorotationalAssembler::assemble_weighted_tangent: velocity has " +
                                std::to_string(velocity.size()) + " entries, expected " +
                                std::to_string(pattern_.num_dofs()));
  weighted_stiffness_times_velocity.resize(pattern_.num_dofs());  // every entry written by assemble
  const TangentOutputs tangent{.values = weighted_stiffness.valuePtr(), .weight = weight,
                               .velocity = velocity.data(),
                               .stiffness_times_velocity = weighted_stiffness_times_velocity.data()};
  if (storage == SymmetricStorage::full)
    assemble<true, SymmetricStorage::full>(positions, mode, out, tangent);
  else
    assemble<true, SymmetricStorage::lower_triangle>(positions, mode, out, tangent);
}

template <bool with_stiffness, SymmetricStorage storage>
void CorotationalAssembler::assemble(const Eigen::VectorXd& positions, StiffnessMode mode,
                                     ElasticForces& out, const TangentOutputs& tangent) const {
  const TetMesh& mesh = body_->mesh();
  if (positions.size() != pattern_.num_dofs())
    throw std::invalid_argument("CorotationalAssembler: positions have " +
                                std::to_string(positions.size()) + " entries, expected " +
                                std::to_string(pattern_.num_dofs()));
  if (pattern_.num_dofs() != static_cast<int>(3 * mesh.num_nodes()) ||
      pattern_.num_tet_slots() != mesh.tet_slot_count())
    throw std::logic_error("CorotationalAssembler: the mesh changed since the assembler was built");

  // Every force entry and every stored matrix entry is written below: the rows of a node with
  // tets are cleared by its first tet, those of an idle node here.
  out.forces.resize(positions.size());
  out.tet_energies.assign(mesh.tet_slot_count(), 0.0);
  double* const stiffness_values = tangent.values;
  double* const stiffness_times_velocity = tangent.stiffness_times_velocity;
  const bool with_velocity = with_stiffness && tangent.velocity != nullptr;
  double* forces = out.forces.data();
  double* energies = out.tet_energies.data();
  for (NodeId node : idle_nodes_) {
    std::fill(forces + 3 * node, forces + 3 * node + 3, 0.0);
    if (with_velocity) std::fill(stiffness_times_velocity + 3 * node, stiffness_times_velocity + 3 * node + 3, 0.0);
    if constexpr (with_stiffness && storage == SymmetricStorage::full) {
      double* rows = stiffness_values + pattern_.node_offset(node);
      std::fill(rows, rows + 3 * pattern_.node_row_width(node), 0.0);
    } else if constexpr (with_stiffness) {
      double* rows = stiffness_values + pattern_.lower_node_offset(node);
      std::fill(rows, rows + 3 * pattern_.lower_block_width(node) + 6, 0.0);
    }
  }
  const std::size_t num_chunks = chunks_.size();
  std::vector<int> inverted(num_chunks, 0), fallbacks(num_chunks, 0);

  auto assemble_chunk = [&](int chunk_index) {
    const AssemblyChunk& chunk = chunks_[static_cast<std::size_t>(chunk_index)];
    TetBatchInput input;
    input.stiffness_weight = tangent.weight;
    input.with_velocities = with_velocity;
    CorotationalTetBatch batch;
    // Counted locally and stored once: counters of different threads side by side in one vector
    // would share a cache line, bounced between the cores at every tet.
    int chunk_inverted = 0, chunk_fallbacks = 0;
    for (std::size_t first = 0; first < chunk.tets.size(); first += kTetBatchWidth) {
      input.size = static_cast<int>(std::min<std::size_t>(kTetBatchWidth, chunk.tets.size() - first));
      for (int lane = 0; lane < input.size; ++lane) {
        const TetId tet = chunk.tets[first + static_cast<std::size_t>(lane)];
        input.rest[static_cast<std::size_t>(lane)] = &body_->rest_data(tet);
        const TetNodes& nodes = pattern_.tet_nodes(tet);  // = mesh.tet(tet), without its check
        input.positions[static_cast<std::size_t>(lane)] = gather_tet_positions(nodes, positions);
        if (with_velocity)
          for (int a = 0; a < 4; ++a)
            for (int k3 = 0; k3 < 3; ++k3)
              input.velocities[static_cast<std::size_t>(lane)](3 * a + k3) = tangent.velocity[3 * nodes[a] + k3];
      }
      if constexpr (with_stiffness)
        corotational_tet_tangent_batch(input, mode, element_model_, batch);
      else
        corotational_tet_forces_batch(input, element_model_, batch);

      // Scatter lane by lane (so every entry still sums its tets in increasing id order). Element
      // entry (3 a + k, 3 b + l), at batch.stiffness[12 (3 b + l) + 3 a + k][lane], goes to row k
      // of node a's block, at node b's columns. Pointers and a pointer-sized row width let every
      // entry be one load-add-store at a constant offset.
      for (int lane = 0; lane < input.size; ++lane) {
        const std::size_t k = first + static_cast<std::size_t>(lane);
        const TetId tet = chunk.tets[k];
        const unsigned owned = chunk.owned_nodes[k];
        const TetNodes& nodes = pattern_.tet_nodes(tet);  // = mesh.tet(tet), without its check
        [[maybe_unused]] unsigned first_uses = 0;  // lower triangle: nodes whose rows this tet clears
        for (int a = 0; a < 4; ++a) {
          if ((owned & (1u << a)) == 0) continue;
          const NodeId node = nodes[a];
          const bool first_use = first_tet_[static_cast<std::size_t>(node)] == tet;
          double* node_forces = forces + 3 * node;
          if (first_use) std::fill(node_forces, node_forces + 3, 0.0);
          for (int k3 = 0; k3 < 3; ++k3) node_forces[k3] += batch.forces[3 * a + k3][lane];
          if (with_velocity) {
            double* node_product = stiffness_times_velocity + 3 * node;
            if (first_use) std::fill(node_product, node_product + 3, 0.0);
            for (int k3 = 0; k3 < 3; ++k3) node_product[k3] += batch.stiffness_times_velocity[3 * a + k3][lane];
          }
          if constexpr (with_stiffness && storage == SymmetricStorage::lower_triangle) {
            if (first_use) first_uses |= 1u << a;  // rows cleared by scatter_lower_triangle below
          } else if constexpr (with_stiffness) {
            const auto& block_columns = pattern_.tet_block_columns(tet);
            double* const row0 = stiffness_values + pattern_.node_offset(node);
            const std::ptrdiff_t width = pattern_.node_row_width(node);
            double* const row1 = row0 + width;
            double* const row2 = row1 + width;
            if (first_use) std::fill(row0, row0 + 3 * width, 0.0);
            for (int b = 0; b < 4; ++b) {
              const std::ptrdiff_t column = block_columns[static_cast<std::size_t>(4 * a + b)];
              for (int l = 0; l < 3; ++l) {
                const int element_column = 12 * (3 * b + l) + 3 * a;
                row0[column + l] += batch.stiffness[element_column][lane];
                row1[column + l] += batch.stiffness[element_column + 1][lane];
                row2[column + l] += batch.stiffness[element_column + 2][lane];
              }
            }
          }
        }
        if constexpr (with_stiffness && storage == SymmetricStorage::lower_triangle)
          scatter_lower_triangle(pattern_, stiffness_values, batch, lane, nodes, owned, first_uses,
                                 pattern_.tet_block_columns(tet));
        if ((owned & 1u) != 0) {  // the owner of local node 0 records the per-tet results
          energies[static_cast<std::size_t>(tet)] = batch.elastic_energy[lane];
          chunk_inverted += batch.deformation_determinant[lane] <= 0.0 ? 1 : 0;
          if constexpr (with_stiffness)
            chunk_fallbacks += batch.used_warped_fallback[static_cast<std::size_t>(lane)] ? 1 : 0;
        }
      }
    }
    inverted[static_cast<std::size_t>(chunk_index)] = chunk_inverted;
    fallbacks[static_cast<std::size_t>(chunk_index)] = chunk_fallbacks;
  };
  // The team's members claim chunks; a call that finds the team busy (another thread using a
  // copy of this assembler) runs them itself. The kernel does not throw.
  std::unique_lock<std::mutex> team_lock;
  if (team_ && num_chunks > 1) team_lock = std::unique_lock(team_->busy, std::try_to_lock);
  if (team_lock.owns_lock()) {
    team_->team.for_each_chunk(static_cast<int>(num_chunks), assemble_chunk);
  } else {
    for (std::size_t chunk = 0; chunk < num_chunks; ++chunk) assemble_chunk(static_cast<int>(chunk));
  }

  // Summed serially in slot order so the energy, too, is independent of the thread count.
  double energy = 0.0;
  for (double tet_energy : out.tet_energies) energy += tet_energy;
  out.elastic_energy = energy;
  out.inverted_tets = 0;
  out.warped_fallback_tets = 0;
  for (std::size_t chunk = 0; chunk < num_chunks; ++chunk) {
    out.inverted_tets += inverted[chunk];
    out.warped_fallback_tets += fallbacks[chunk];
  }
}

}  // namespace softcut::fem
