#include "softcut/cutting/element_deletion.h"

#include <chrono>
#include <set>
#include <stdexcept>
#include <string>

#include "softcut/cutting/exact_predicates.h"
#include "softcut/cutting/segment_triangle.h"
#include "step_observation.h"

namespace softcut::cutting {

bool is_acceptable_after_deletion(const fem::MeshViolation& violation) {
  using Kind = fem::MeshViolation::Kind;
  return violation.kind == Kind::non_manifold_boundary_edge ||
         violation.kind == Kind::non_manifold_boundary_vertex;
}

namespace {

// The closed tet holds x: x is on the inner side (or on the plane) of every face, with the
// faces' sides taken from the tet's own orientation sign (a flat tet holds nothing by this
// test; its faces' contacts decide).
bool tet_holds(const std::array<Vec3, 4>& tet, const Vec3& x) {
  const int orientation = orient3d(tet[0], tet[1], tet[2], tet[3]);
  if (orientation == 0) return false;
  for (std::size_t i = 0; i < 4; ++i) {
    std::array<Vec3, 4> with_x = tet;
    with_x[i] = x;
    if (orient3d(with_x[0], with_x[1], with_x[2], with_x[3]) * orientation < 0) return false;
  }
  return true;
}

constexpr std::array<std::array<std::size_t, 3>, 4> kFaces{
    {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}}};
constexpr std::array<std::array<std::size_t, 2>, 6> kEdges{
    {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}}};

}  // namespace

bool triangle_touches_tet(const std::array<Vec3, 3>& triangle, const std::array<Vec3, 4>& tet) {
  for (const auto& [i, j] : kEdges)
    if (segment_triangle_contact(tet[i], tet[j], triangle).kind != ContactKind::miss) return true;
  for (const auto& face : kFaces) {
    const std::array<Vec3, 3> face_triangle{tet[face[0]], tet[face[1]], tet[face[2]]};
    for (std::size_t k = 0; k < 3; ++k)
      if (segment_triangle_contact(triangle[k], triangle[(k + 1) % 3], face_triangle).kind !=
          ContactKind::miss)
        return true;
  }
  return tet_holds(tet, triangle[0]);  // the triangle wholly inside the tet
}

ElementDeletionCutter::ElementDeletionCutter(fem::TetMesh& mesh,
                                             std::span<const fem::Vec3> current_positions)
    : mesh_(mesh),
      grid_(mesh, current_positions.empty() ? mesh.rest_positions() : current_positions),
      grid_at_rest_(current_positions.empty()) {}

CutStepReport ElementDeletionCutter::step(const BladePose& from, const BladePose& to,
                                          std::span<const fem::Vec3> current_positions) {
  const auto start_time = std::chrono::steady_clock::now();
  const SweptSurface surface = sweep(from, to);
  // Rest positions change only through this cutter's own edits, which keep the grid in step:
  // no scan while the caller stays in the rest configuration.
  const std::span<const fem::Vec3> current = detail::follow_current_positions(
      mesh_, grid_, grid_at_rest_, current_positions, "ElementDeletionCutter::step");

  std::set<fem::TetId> touched;
  for (const auto& triangle : surface.triangles) {
    Eigen::AlignedBox3d box;
    box.setEmpty();
    for (const Vec3& corner : triangle) box.extend(corner);
    for (fem::TetId t : grid_.query(box)) {
      if (touched.count(t)) continue;
      std::array<Vec3, 4> corners;
      for (std::size_t k = 0; k < 4; ++k)
        corners[k] = current[static_cast<std::size_t>(mesh_.tet(t)[k])];
      if (triangle_touches_tet(triangle, corners)) touched.insert(t);
    }
  }
  CutStepReport report;
  for (fem::TetId t : touched) {
    grid_.remove(t);
    mesh_.remove_tet(t);
    report.change.removed_tets.push_back(t);
  }
  report.counters.tets_removed = static_cast<int>(touched.size());
  report.counters.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  totals_ += report.counters;
  return report;
}

}  // namespace softcut::cutting
