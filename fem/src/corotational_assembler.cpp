#include "softcut/fem/corotational_assembler.h"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <thread>
#include <type_traits>
#include <string>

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
  // Range boundaries: node n belongs to the first thread t with n < first_node[t + 1], chosen so
  // each range holds about 1/T of the tet incidences (the kernel work).
  const auto threads = static_cast<std::size_t>(num_threads_);
  std::vector<std::size_t> owner(num_nodes, 0);
  const double total_incidences = 4.0 * static_cast<double>(mesh.num_tets());
  double running = 0.0;
  for (std::size_t node = 0; node < num_nodes; ++node) {
    owner[node] = std::min(threads - 1, static_cast<std::size_t>(running * static_cast<double>(threads) /
                                                                 std::max(total_incidences, 1.0)));
    running += static_cast<double>(mesh.tets_of_node(static_cast<NodeId>(node)).size());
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
  if constexpr (with_stiffness) {
    stiffness_values = stiffness->valuePtr();
    std::fill(stiffness_values, stiffness_values + pattern_.num_entries(), 0.0);
  }
  double* forces = out.forces.data();
  double* energies = out.tet_energies.data();
  const std::size_t num_shares = shares_.size();
  std::vector<int> inverted(num_shares, 0), fallbacks(num_shares, 0);

  const auto assemble_share = [&](std::size_t share_index) {
    const ThreadShare& share = shares_[share_index];
    for (std::size_t k = 0; k < share.tets.size(); ++k) {
      const TetId tet = share.tets[k];
      const unsigned owned = share.owned_nodes[k];
      const TetNodes& nodes = mesh.tet(tet);
      const TetPositions tet_positions = gather_tet_positions(nodes, positions);
      const TetRestData& rest = body_->rest_data(tet);

      // Built in place (no copy of the 12 x 12 block per tet).
      using ElementResult = std::conditional_t<with_stiffness, CorotationalTetTangent, CorotationalTetForces>;
      const ElementResult result = [&]() -> ElementResult {
        if constexpr (with_stiffness)
          return corotational_tet_tangent(rest, tet_positions, mode, element_model_);
        else
          return corotational_tet_forces(rest, tet_positions, element_model_);
      }();
      if constexpr (with_stiffness) {
        const auto& entries = pattern_.tet_local_entries(tet);
        const double* element = result.stiffness.data();  // column-major, matches entries
        for (int a = 0; a < 4; ++a) {
          if ((owned & (1u << a)) == 0) continue;
          double* block = stiffness_values + pattern_.node_offset(nodes[a]);  // rows of node a
          for (int column = 0; column < 12; ++column)
            for (int row = 3 * a; row < 3 * a + 3; ++row) {
              const auto e = static_cast<std::size_t>(12 * column + row);
              block[entries[e]] += element[e];
            }
        }
      }
      for (int a = 0; a < 4; ++a)
        if ((owned & (1u << a)) != 0)
          for (int k3 = 0; k3 < 3; ++k3) forces[3 * nodes[a] + k3] += result.forces(3 * a + k3);
      if ((owned & 1u) != 0) {  // the owner of local node 0 records the per-tet results
        energies[static_cast<std::size_t>(tet)] = result.elastic_energy;
        inverted[share_index] += result.deformation_determinant <= 0.0 ? 1 : 0;
        if constexpr (with_stiffness) fallbacks[share_index] += result.used_warped_fallback ? 1 : 0;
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
