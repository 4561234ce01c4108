#pragma once
// Quality of a whole tet mesh in a given configuration: the two measures of Zhang, Gu, Li and
// Fang 2009 (AvgD, QAR; section "Mesh quality") plus the Verdict measures of tet_quality.h
// summarised over all live tets, and counts of badly shaped tets.
//
// Positions are passed separately from the topology, so the same call measures the rest shape
// (mesh.rest_positions()) or any deformed shape x. Arrays are indexed by node id.

#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "softcut/fem/tet_mesh.h"
#include "softcut/fem/tet_quality.h"

namespace softcut::fem {

// A tet counts as a sliver at threshold t if its smallest dihedral angle is below t degrees.
inline constexpr std::array<double, 3> kSliverDihedralThresholdsDeg{5.0, 10.0, 20.0};
// A tet counts as poorly shaped at threshold t if its mean ratio is below t (inverted tets,
// whose mean ratio is negative, always count).
inline constexpr std::array<double, 2> kPoorMeanRatioThresholds{0.1, 0.2};

// Summary over the live tets. An empty mesh gives every field 0.
struct MeshQualityReport {
  // Number of live tets measured.
  std::size_t tets = 0;
  // Average volume deviation, Zhang et al. eq. 1: (1/n) sum |v_avg - v_i| / v_avg, with
  // v_i = |signed volume| and v_avg their mean, as a fraction (0.736 means 73.6%). Unsigned
  // volumes, so that an inverted tet counts by its size; 0 if every tet has zero volume.
  double avg_d = 0.0;
  // Mean edge-length quotient, Zhang et al. eq. 3: (1/n) sum h_min / h_max, in [0, 1].
  // Equals the mean of 1 / (VTK TetEdgeRatio) when no tet has a zero-length edge.
  double qar = 0.0;
  // Smallest and largest dihedral angle of any tet, in degrees.
  double min_dihedral_deg = 0.0;
  double max_dihedral_deg = 0.0;
  // Worst (largest) edge ratio, radius ratio and aspect ratio of any tet; each is 1 for a mesh of
  // regular tets and kDegenerateRatio if some tet is degenerate (see tet_quality.h).
  double max_edge_ratio = 0.0;
  double max_radius_ratio = 0.0;
  double max_aspect_ratio = 0.0;
  // Worst (smallest) mean ratio of any tet; negative if some tet is inverted.
  double min_mean_ratio = 0.0;
  // Smallest, largest and mean signed volume.
  double volume_min = 0.0;
  double volume_max = 0.0;
  double volume_mean = 0.0;
  // Tets with signed volume <= 0 (inverted or flat).
  std::size_t inverted = 0;
  // [k]: tets whose min dihedral angle is < kSliverDihedralThresholdsDeg[k].
  std::array<std::size_t, kSliverDihedralThresholdsDeg.size()> tets_with_min_dihedral_below{};
  // [k]: tets whose mean ratio is < kPoorMeanRatioThresholds[k].
  std::array<std::size_t, kPoorMeanRatioThresholds.size()> tets_with_mean_ratio_below{};
};

// The summary of every live tet of `mesh` placed at `positions` (indexed by node id).
// Throws std::invalid_argument if positions.size() < mesh.num_nodes().
MeshQualityReport measure_mesh_quality(const TetMesh& mesh, std::span<const Vec3> positions);

// tet_quality() of every tet slot (size mesh.tet_slot_count()), for per-cell output. Dead slots
// hold a value-initialised TetQuality (every field 0). Same exception as measure_mesh_quality.
std::vector<TetQuality> per_tet_quality(const TetMesh& mesh, std::span<const Vec3> positions);

}  // namespace softcut::fem
