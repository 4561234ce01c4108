#include "softcut/cutting/nearest_node_cutter.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <map>
#include <numeric>
#include <set>

#include "softcut/cutting/element_deletion.h"
#include "step_observation.h"

namespace softcut::cutting {
namespace {

// Distance from x to the closed triangle (a, b, c) (Ericson, Real-Time Collision Detection, 5.1.5).
double distance_to_triangle(const Vec3& x, const std::array<Vec3, 3>& triangle) {
  const Vec3 &a = triangle[0], &b = triangle[1], &c = triangle[2];
  const Vec3 ab = b - a, ac = c - a, ap = x - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (x - a).norm();
  const Vec3 bp = x - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (x - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (x - (a + d1 / (d1 - d3) * ab)).norm();
  const Vec3 cp = x - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (x - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (x - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
    return (x - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  const double denominator = 1.0 / (va + vb + vc);
  return (x - (a + ab * (vb * denominator) + ac * (vc * denominator))).norm();
}

}  // namespace

NearestNodeCutter::NearestNodeCutter(fem::TetMesh& mesh, std::span<const fem::Vec3> current_positions)
    : mesh_(mesh),
      grid_(mesh, current_positions.empty() ? mesh.rest_positions() : current_positions),
      grid_at_rest_(current_positions.empty()) {}

CutStepReport NearestNodeCutter::step(const BladePose& from, const BladePose& to,
                                      std::span<const fem::Vec3> current_positions) {
  const auto start_time = std::chrono::steady_clock::now();
  const SweptSurface surface = sweep(from, to);
  const std::span<const fem::Vec3> current = detail::follow_current_positions(
      mesh_, grid_, grid_at_rest_, current_positions, "NearestNodeCutter::step");
  const auto corners = [&](fem::TetId t) {
    std::array<Vec3, 4> c;
    for (std::size_t k = 0; k < 4; ++k) c[k] = current[static_cast<std::size_t>(mesh_.tet(t)[k])];
    return c;
  };

  // 1. The tets the strip touches.
  std::set<fem::TetId> touched;
  for (const auto& triangle : surface.triangles) {
    Eigen::AlignedBox3d box;
    box.setEmpty();
    for (const Vec3& corner : triangle) box.extend(corner);
    for (fem::TetId t : grid_.query(box))
      if (!touched.count(t) && triangle_touches_tet(triangle, corners(t))) touched.insert(t);
  }
  // 2. Sides: the centroid against the plane of the nearest strip triangle.
  std::map<fem::TetId, int> side;
  const auto side_of = [&](fem::TetId t) {
    if (const auto found = side.find(t); found != side.end()) return found->second;
    const auto c = corners(t);
    const Vec3 centroid = (c[0] + c[1] + c[2] + c[3]) / 4.0;
    double nearest = std::numeric_limits<double>::infinity();
    int s = 1;
    for (const auto& triangle : surface.triangles) {
      const double d = distance_to_triangle(centroid, triangle);
      if (d >= nearest) continue;
      nearest = d;
      const Vec3 normal = (triangle[1] - triangle[0]).cross(triangle[2] - triangle[0]);
      s = normal.dot(centroid - triangle[0]) >= 0 ? 1 : -1;
    }
    side.emplace(t, s);
    return s;
  };
  // 3. Faces between a touched tet and a tet on the other side.
  std::set<fem::FaceKey> separated;
  for (fem::TetId t : touched)
    for (int f = 0; f < 4; ++f) {
      const fem::TetId neighbour = mesh_.neighbor_across_face(t, f);
      if (neighbour == fem::kInvalidTet || side_of(neighbour) == side_of(t)) continue;
      separated.insert(fem::face_key_of(mesh_.tet(t), f));
    }

  // 4. Split each node of a separated face into one copy per group of its tets joined through
  // faces that are not separated (decided on the mesh before any edit).
  std::set<fem::NodeId> nodes;
  for (const fem::FaceKey& face : separated) nodes.insert(face.nodes.begin(), face.nodes.end());
  std::map<fem::TetId, fem::TetNodes> relabelled;
  CutStepReport report;
  for (const fem::NodeId n : nodes) {
    const std::span<const fem::TetId> star = mesh_.tets_of_node(n);
    std::vector<fem::TetId> tets(star.begin(), star.end());
    std::sort(tets.begin(), tets.end());
    std::vector<std::size_t> parent(tets.size());
    std::iota(parent.begin(), parent.end(), 0);
    const auto find = [&](std::size_t i) {
      while (parent[i] != i) i = parent[i] = parent[parent[i]];
      return i;
    };
    for (std::size_t i = 0; i < tets.size(); ++i)
      for (int f = 0; f < 4; ++f) {
        const fem::TetNodes& nodes_i = mesh_.tet(tets[i]);
        if (nodes_i[static_cast<std::size_t>(f)] == n) continue;  // the face opposite n
        const fem::TetId neighbour = mesh_.neighbor_across_face(tets[i], f);
        if (neighbour == fem::kInvalidTet || separated.count(fem::face_key_of(nodes_i, f))) continue;
        const auto j = std::lower_bound(tets.begin(), tets.end(), neighbour) - tets.begin();
        parent[find(i)] = find(static_cast<std::size_t>(j));
      }
    std::map<std::size_t, fem::NodeId> copy_of_group;
    const std::size_t first = find(0);
    for (std::size_t i = 0; i < tets.size(); ++i) {
      const std::size_t group = find(i);
      if (group == first) continue;
      auto [it, made] = copy_of_group.emplace(group, fem::kInvalidNode);
      if (made) {
        const fem::Vec3 rest = mesh_.rest_position(n);  // by value: add_node may reallocate
        const fem::Vec3 at = current[static_cast<std::size_t>(n)];
        it->second = mesh_.add_node(rest);
        grid_.add_node(at);
        report.change.new_nodes.push_back({it->second, PatternNodeKind::vertex,
                                           {n, fem::kInvalidNode, fem::kInvalidNode}, {1.0, 0.0, 0.0}, n});
      }
      auto [entry, fresh] = relabelled.emplace(tets[i], mesh_.tet(tets[i]));
      (void)fresh;
      std::replace(entry->second.begin(), entry->second.end(), n, it->second);
    }
  }
  // 5. Re-make the relabelled tets.
  for (const auto& [t, ids] : relabelled) {
    grid_.remove(t);
    mesh_.remove_tet(t);
    report.change.removed_tets.push_back(t);
  }
  for (const auto& [t, ids] : relabelled) {
    const fem::TetId added = mesh_.add_tet(ids);
    grid_.insert(added, ids);
    report.change.added_tets.push_back(added);
  }
  report.counters.tets_removed = static_cast<int>(relabelled.size());
  report.counters.tets_added = static_cast<int>(relabelled.size());
  report.counters.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  totals_ += report.counters;
  return report;
}

}  // namespace softcut::cutting
