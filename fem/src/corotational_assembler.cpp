#include "softcut/fem/corotational_assembler.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <stdexcept>
#include <thread>
#include <string>

#include "softcut/fem/corotational_tet_batch.h"
#include "softcut/fem/fem_state.h"

namespace softcut::fem {
namespace {
// Threads the row-ownership partition supports (the per-tet owner masks are kept on the stack).
constexpr std::size_t kMaxAssemblyThreads = 64;
}  // namespace

CorotationalAssembler::CorotationalAssembler(const ElasticBody& body)
    : body_(&body), pattern_(body.mesh()) {
  partition();
}

PatternPatch CorotationalAssembler::update_topology(std::span<const TetId> removed_tets,
                                                   std::span<const TetId> added_tets) {
  PatternPatch patch = pattern_.patch(body_->mesh(), removed_tets, added_tets);
  update_partition(removed_tets, added_tets);
  return patch;
}

void CorotationalAssembler::set_num_threads(int num_threads) {
  if (num_threads < 1 || static_cast<std::size_t>(num_threads) > kMaxAssemblyThreads)
    throw std::invalid_argument("CorotationalAssembler::set_num_threads: need 1 to 64 threads (got " +
                                std::to_string(num_threads) + ")");
  num_threads_ = num_threads;
  partition();
}

void CorotationalAssembler::partition() {
  const TetMesh& mesh = body_->mesh();
  const std::size_t num_nodes = mesh.num_nodes();
  // Slabs: the nodes in order along the longest axis of the rest bounding box (ties by id), cut
  // into num_threads runs holding about 1/T of the tet incidences (the kernel work) each.
  const auto threads = static_cast<std::size_t>(num_threads_);
  std::vector<std::size_t> owner(num_nodes, 0);
  std::vector<NodeId> order(num_nodes);
  for (std::size_t node = 0; node < num_nodes; ++node) order[node] = static_cast<NodeId>(node);
  if (threads > 1 && num_nodes > 0) {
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
        std::min(threads - 1, static_cast<std::size_t>(running * static_cast<double>(threads) /
                                                       std::max(total_incidences, 1.0)));
    running += static_cast<double>(mesh.tets_of_node(node).size());
  }
  owner_ = owner;
  shares_.assign(threads, ThreadShare{});
  mesh.for_each_tet([&](TetId tet, const TetNodes& nodes) {
    std::array<std::uint8_t, kMaxAssemblyThreads> masks{};
    for (int a = 0; a < 4; ++a)
      masks[owner[static_cast<std::size_t>(nodes[a])]] |= static_cast<std::uint8_t>(1u << a);
    for (std::size_t t = 0; t < threads; ++t)
      if (masks[t] != 0) {
        shares_[t].tets.push_back(tet);
        shares_[t].owned_nodes.push_back(masks[t]);
      }
  });
}

void CorotationalAssembler::update_partition(std::span<const TetId> removed_tets,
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
  std::vector<char> removed(mesh.tet_slot_count(), 0);
  for (TetId tet : removed_tets) removed[static_cast<std::size_t>(tet)] = 1;
  std::vector<TetId> added(added_tets.begin(), added_tets.end());
  std::sort(added.begin(), added.end());

  std::size_t largest = 0;
  for (std::size_t t = 0; t < shares_.size(); ++t) {
    ThreadShare& share = shares_[t];
    ThreadShare updated;
    updated.tets.reserve(share.tets.size() + added.size());
    updated.owned_nodes.reserve(share.tets.size() + added.size());
    std::size_t next_added = 0;
    const auto merge_added_below = [&](TetId limit) {
      for (; next_added < added.size() && added[next_added] < limit; ++next_added) {
        const TetNodes& nodes = mesh.tet(added[next_added]);
        std::uint8_t mask = 0;
        for (int a = 0; a < 4; ++a)
          if (owner_[static_cast<std::size_t>(nodes[a])] == t) mask |= static_cast<std::uint8_t>(1u << a);
        if (mask != 0) {
          updated.tets.push_back(added[next_added]);
          updated.owned_nodes.push_back(mask);
        }
      }
    };
    for (std::size_t k = 0; k < share.tets.size(); ++k) {
      const TetId tet = share.tets[k];
      merge_added_below(tet);
      if (removed[static_cast<std::size_t>(tet)]) continue;
      updated.tets.push_back(tet);
      updated.owned_nodes.push_back(share.owned_nodes[k]);
    }
    merge_added_below(static_cast<TetId>(mesh.tet_slot_count()));
    share = std::move(updated);
    largest = std::max(largest, share.tets.size());
  }
  // Rebalance when one thread carries much more than its part of the work.
  const double mean = static_cast<double>(mesh.num_tets()) / static_cast<double>(shares_.size());
  if (shares_.size() > 1 && static_cast<double>(largest) > 1.25 * mean + 64.0) partition();
}

void CorotationalAssembler::assemble_forces(const Eigen::VectorXd& positions,
                                            ElasticForces& out) const {
  assemble<false>(positions, StiffnessMode::warped, out, nullptr);
}

void CorotationalAssembler::assemble_tangent(const Eigen::VectorXd& positions, StiffnessMode mode,
                                             ElasticForces& out, SparseMatrix& stiffness) const {
  if (stiffness.rows() != pattern_.num_dofs() || stiffness.nonZeros() != pattern_.num_entries())
    throw std::invalid_argument(
        "CorotationalAssembler::assemble_tangent: stiffness matrix does not have the pattern");
  assemble<true>(positions, mode, out, &stiffness);
}

template <bool with_stiffness>
void CorotationalAssembler::assemble(const Eigen::VectorXd& positions, StiffnessMode mode,
                                     ElasticForces& out, SparseMatrix* stiffness) const {
  const TetMesh& mesh = body_->mesh();
  if (positions.size() != pattern_.num_dofs())
    throw std::invalid_argument("CorotationalAssembler: positions have " +
                                std::to_string(positions.size()) + " entries, expected " +
                                std::to_string(pattern_.num_dofs()));
  if (pattern_.num_dofs() != static_cast<int>(3 * mesh.num_nodes()) ||
      pattern_.num_tet_slots() != mesh.tet_slot_count())
    throw std::logic_error("CorotationalAssembler: the mesh changed since the assembler was built");

  out.forces.setZero(positions.size());
  out.tet_energies.assign(mesh.tet_slot_count(), 0.0);
  double* stiffness_values = nullptr;
  if constexpr (with_stiffness) stiffness_values = stiffness->valuePtr();  // cleared per thread below
  double* forces = out.forces.data();
  double* energies = out.tet_energies.data();
  const std::size_t num_shares = shares_.size();
  std::vector<int> inverted(num_shares, 0), fallbacks(num_shares, 0);

  const auto assemble_share = [&](std::size_t share_index) {
    const ThreadShare& share = shares_[share_index];
    if constexpr (with_stiffness) {
      // Each thread clears the rows it owns (a node's 3 rows are one contiguous block), so the
      // clearing is split like the scatter and touches memory the same thread then writes.
      for (std::size_t node = 0; node < owner_.size(); ++node) {
        if (owner_[node] != share_index) continue;
        const auto id = static_cast<NodeId>(node);
        double* block = stiffness_values + pattern_.node_offset(id);
        std::fill(block, block + 3 * pattern_.node_row_width(id), 0.0);
      }
    }
    TetBatchInput input;
    CorotationalTetBatch batch;
    for (std::size_t first = 0; first < share.tets.size(); first += kTetBatchWidth) {
      input.size = static_cast<int>(std::min<std::size_t>(kTetBatchWidth, share.tets.size() - first));
      for (int lane = 0; lane < input.size; ++lane) {
        const TetId tet = share.tets[first + static_cast<std::size_t>(lane)];
        input.rest[static_cast<std::size_t>(lane)] = &body_->rest_data(tet);
        input.positions[static_cast<std::size_t>(lane)] = gather_tet_positions(mesh.tet(tet), positions);
      }
      if constexpr (with_stiffness)
        corotational_tet_tangent_batch(input, mode, element_model_, batch);
      else
        corotational_tet_forces_batch(input, element_model_, batch);

      // Scatter lane by lane (so every entry still sums its tets in increasing id order). Element
      // entry (3 a + k, 3 b + l) goes to row k of node a's block, at node b's columns.
      for (int lane = 0; lane < input.size; ++lane) {
        const std::size_t k = first + static_cast<std::size_t>(lane);
        const TetId tet = share.tets[k];
        const unsigned owned = share.owned_nodes[k];
        const TetNodes& nodes = mesh.tet(tet);
        if constexpr (with_stiffness) {
          const auto& block_columns = pattern_.tet_block_columns(tet);
          for (int a = 0; a < 4; ++a) {
            if ((owned & (1u << a)) == 0) continue;
            double* rows = stiffness_values + pattern_.node_offset(nodes[a]);
            const int width = pattern_.node_row_width(nodes[a]);
            for (int b = 0; b < 4; ++b) {
              double* block = rows + block_columns[static_cast<std::size_t>(4 * a + b)];
              for (int row = 0; row < 3; ++row)
                for (int column = 0; column < 3; ++column)
                  block[row * width + column] += batch.stiffness[12 * (3 * b + column) + 3 * a + row][lane];
            }
          }
        }
        for (int a = 0; a < 4; ++a)
          if ((owned & (1u << a)) != 0)
            for (int k3 = 0; k3 < 3; ++k3) forces[3 * nodes[a] + k3] += batch.forces[3 * a + k3][lane];
        if ((owned & 1u) != 0) {  // the owner of local node 0 records the per-tet results
          energies[static_cast<std::size_t>(tet)] = batch.elastic_energy[lane];
          inverted[share_index] += batch.deformation_determinant[lane] <= 0.0 ? 1 : 0;
          if constexpr (with_stiffness)
            fallbacks[share_index] += batch.used_warped_fallback[static_cast<std::size_t>(lane)] ? 1 : 0;
        }
      }
    }
  };
  // Plain threads, started per call (tens of microseconds against milliseconds of work) and
  // joined at the end of the scope: no worker spins between calls, which on a shared machine
  // would steal the core the solver runs on. The kernel does not throw.
  {
    std::vector<std::jthread> workers;
    workers.reserve(num_shares - 1);
    for (std::size_t share_index = 1; share_index < num_shares; ++share_index)
      workers.emplace_back(assemble_share, share_index);
    assemble_share(0);
  }

  // Summed serially in slot order so the energy, too, is independent of the thread count.
  double energy = 0.0;
  for (double tet_energy : out.tet_energies) energy += tet_energy;
  out.elastic_energy = energy;
  out.inverted_tets = 0;
  out.warped_fallback_tets = 0;
  for (std::size_t share_index = 0; share_index < num_shares; ++share_index) {
    out.inverted_tets += inverted[share_index];
    out.warped_fallback_tets += fallbacks[share_index];
  }
}

}  // namespace softcut::fem
