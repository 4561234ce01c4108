#include "softcut/fem/mesh_quality.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace softcut::fem {
namespace {

void check_positions(const TetMesh& mesh, std::span<const Vec3> positions, const char* where) {
  if (positions.size() < mesh.num_nodes())
    throw std::invalid_argument(std::string(where) + ": positions has " +
                                std::to_string(positions.size()) + " entries but the mesh has " +
                                std::to_string(mesh.num_nodes()) + " nodes");
}

TetQuality quality_of(const TetNodes& nodes, std::span<const Vec3> positions) {
  const auto at = [&](std::size_t local) -> const Vec3& {
    return positions[static_cast<std::size_t>(nodes[local])];
  };
  return tet_quality(at(0), at(1), at(2), at(3));
}

}  // namespace

std::vector<TetQuality> per_tet_quality(const TetMesh& mesh, std::span<const Vec3> positions) {
  check_positions(mesh, positions, "per_tet_quality");
  std::vector<TetQuality> quality(mesh.tet_slot_count());
  mesh.for_each_tet([&](TetId tet, const TetNodes& nodes) {
    quality[static_cast<std::size_t>(tet)] = quality_of(nodes, positions);
  });
  return quality;
}

MeshQualityReport measure_mesh_quality(const TetMesh& mesh, std::span<const Vec3> positions) {
  check_positions(mesh, positions, "measure_mesh_quality");
  MeshQualityReport report;
  if (mesh.num_tets() == 0) return report;

  std::vector<double> abs_volume;
  abs_volume.reserve(mesh.num_tets());
  double sum_signed_volume = 0.0;
  double sum_abs_volume = 0.0;
  double sum_quotient = 0.0;
  bool first = true;
  mesh.for_each_tet([&](TetId, const TetNodes& nodes) {
    const TetQuality q = quality_of(nodes, positions);
    if (first) {
      report.min_dihedral_deg = q.min_dihedral_deg;
      report.max_dihedral_deg = q.max_dihedral_deg;
      report.min_mean_ratio = q.mean_ratio;
      report.volume_min = q.signed_volume;
      report.volume_max = q.signed_volume;
      first = false;
    }
    report.min_dihedral_deg = std::min(report.min_dihedral_deg, q.min_dihedral_deg);
    report.max_dihedral_deg = std::max(report.max_dihedral_deg, q.max_dihedral_deg);
    report.max_edge_ratio = std::max(report.max_edge_ratio, q.edge_ratio);
    report.max_radius_ratio = std::max(report.max_radius_ratio, q.radius_ratio);
    report.max_aspect_ratio = std::max(report.max_aspect_ratio, q.aspect_ratio);
    report.min_mean_ratio = std::min(report.min_mean_ratio, q.mean_ratio);
    report.volume_min = std::min(report.volume_min, q.signed_volume);
    report.volume_max = std::max(report.volume_max, q.signed_volume);
    if (q.signed_volume <= 0.0) ++report.inverted;
    for (std::size_t k = 0; k < kSliverDihedralThresholdsDeg.size(); ++k)
      if (q.min_dihedral_deg < kSliverDihedralThresholdsDeg[k])
        ++report.tets_with_min_dihedral_below[k];
    for (std::size_t k = 0; k < kPoorMeanRatioThresholds.size(); ++k)
      if (q.mean_ratio < kPoorMeanRatioThresholds[k]) ++report.tets_with_mean_ratio_below[k];

    sum_signed_volume += q.signed_volume;
    sum_abs_volume += std::abs(q.signed_volume);
    sum_quotient += q.max_aspect_ratio_quotient;
    abs_volume.push_back(std::abs(q.signed_volume));
  });

  const auto n = static_cast<double>(abs_volume.size());
  report.tets = abs_volume.size();
  report.qar = sum_quotient / n;
  report.volume_mean = sum_signed_volume / n;

  // AvgD = (1/n) sum |v_avg - v_i| / v_avg = sum |v_avg - v_i| / sum v_i.
  const double mean_abs_volume = sum_abs_volume / n;
  if (mean_abs_volume > 0.0) {
    double sum_deviation = 0.0;
    for (double v : abs_volume) sum_deviation += std::abs(mean_abs_volume - v);
    report.avg_d = sum_deviation / sum_abs_volume;
  }
  return report;
}

}  // namespace softcut::fem
