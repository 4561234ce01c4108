#include "softcut/cutting/tracking_grid.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

namespace softcut::cutting {

TrackingGrid::TrackingGrid(const fem::TetMesh& mesh, std::span<const fem::Vec3> positions,
                           double margin_fraction)
    : grid_(SpatialGrid::mean_edge_length(mesh, positions)),
      margin_(margin_fraction * grid_.cell_size()),
      current_(positions.begin(), positions.end()),
      reference_(positions.begin(), positions.end()) {
  if (!(margin_fraction > 0 && margin_fraction <= 1))
    throw std::invalid_argument("TrackingGrid: margin_fraction " + std::to_string(margin_fraction) +
                                " must be in (0, 1]");
  if (positions.size() != mesh.num_nodes())
    throw std::invalid_argument("TrackingGrid: " + std::to_string(positions.size()) +
                                " positions for " + std::to_string(mesh.num_nodes()) + " nodes");
  mesh.for_each_tet([&](fem::TetId id, const fem::TetNodes& tet) { insert(id, tet); });
}

Eigen::AlignedBox3d TrackingGrid::fitted_box(const fem::TetNodes& nodes) const {
  Eigen::AlignedBox3d box = SpatialGrid::tet_box(nodes, reference_);
  box.min().array() -= margin_;
  box.max().array() += margin_;
  return box;
}

void TrackingGrid::insert(fem::TetId tet, const fem::TetNodes& nodes) {
  grid_.insert(tet, fitted_box(nodes));
}

void TrackingGrid::refit(const fem::TetMesh& mesh, fem::TetId tet) {
  if (!grid_.contains(tet)) return;
  grid_.remove(tet);
  grid_.insert(tet, fitted_box(mesh.tet(tet)));
}

std::size_t TrackingGrid::follow(const fem::TetMesh& mesh, std::span<const fem::Vec3> positions) {
  if (positions.size() != current_.size() || positions.size() != mesh.num_nodes())
    throw std::invalid_argument("TrackingGrid::follow: " + std::to_string(positions.size()) +
                                " positions for " + std::to_string(mesh.num_nodes()) +
                                " nodes (grid knows " + std::to_string(current_.size()) + ")");
  std::vector<fem::NodeId> far;
  for (std::size_t n = 0; n < positions.size(); ++n) {
    current_[n] = positions[n];
    if ((positions[n] - reference_[n]).lpNorm<Eigen::Infinity>() > margin_) {
      reference_[n] = positions[n];
      far.push_back(static_cast<fem::NodeId>(n));
    }
  }
  // A refit (remove + insert) costs more than an insert into a fresh grid (measured,
  // cutting_benchmarks grid_update): when more than a third of the nodes moved far, rebuild with
  // every reference renewed instead.
  if (3 * far.size() > current_.size()) {
    reference_ = current_;
    grid_ = SpatialGrid(grid_.cell_size());
    mesh.for_each_tet([&](fem::TetId id, const fem::TetNodes& tet) { insert(id, tet); });
    return grid_.size();
  }
  // Refit after all references are renewed, each tet once around all its far nodes.
  std::vector<fem::TetId> tets;
  for (fem::NodeId n : far)
    for (fem::TetId tet : mesh.tets_of_node(n)) tets.push_back(tet);
  std::sort(tets.begin(), tets.end());
  tets.erase(std::unique(tets.begin(), tets.end()), tets.end());
  for (fem::TetId tet : tets) refit(mesh, tet);
  return tets.size();
}

void TrackingGrid::add_node(const fem::Vec3& current) {
  current_.push_back(current);
  reference_.push_back(current);
}

void TrackingGrid::move_node(const fem::TetMesh& mesh, fem::NodeId node, const fem::Vec3& current) {
  const auto n = static_cast<std::size_t>(node);
  current_.at(n) = current;
  if ((current - reference_[n]).lpNorm<Eigen::Infinity>() > margin_) {
    reference_[n] = current;
    for (fem::TetId tet : mesh.tets_of_node(node)) refit(mesh, tet);
  }
}

}  // namespace softcut::cutting
