#include "cut_geometry.h"

#include <algorithm>
#include <stdexcept>

#include "softcut/cutting/segment_triangle.h"

namespace softcut::cutting::detail {

std::string edge_text(const fem::EdgeKey& edge) {
  return "edge (" + std::to_string(edge.nodes[0]) + ", " + std::to_string(edge.nodes[1]) + ")";
}

// The parameter of the swept surface's single crossing of `edge`, or nullopt if it misses
// (strip_crossing: contacts decided by the symbolic perturbation, with the mesh nodes named by
// their ids; two crossings of triangles sharing an edge cancel).
std::optional<double> crossing_of(std::span<const fem::Vec3> positions, const fem::EdgeKey& edge,
                                  const SweptSurface& surface) {
  const StripCrossing crossing = strip_crossing(
      SymbolicPoint::mesh_node(positions[static_cast<std::size_t>(edge.nodes[0])], edge.nodes[0]),
      SymbolicPoint::mesh_node(positions[static_cast<std::size_t>(edge.nodes[1])], edge.nodes[1]), surface);
  if (crossing.crossings == 0) return std::nullopt;
  if (crossing.crossings == 1) return crossing.parameter;
  throw std::runtime_error("cutting: the swept surface crosses " + edge_text(edge) + " " +
                           std::to_string(crossing.crossings) + " times");
}

std::string face_text(const fem::FaceKey& face) {
  return "face (" + std::to_string(face.nodes[0]) + ", " + std::to_string(face.nodes[1]) + ", " +
         std::to_string(face.nodes[2]) + ")";
}

FaceFront front_crossings(std::span<const fem::Vec3> positions, const fem::FaceKey& face,
                          std::span<const std::array<Vec3, 2>> segments) {
  const std::array<Vec3, 3> triangle{positions[static_cast<std::size_t>(face.nodes[0])],
                                     positions[static_cast<std::size_t>(face.nodes[1])],
                                     positions[static_cast<std::size_t>(face.nodes[2])]};
  const std::array<SymbolicPoint, 3> symbolic_face{
      SymbolicPoint::mesh_node(triangle[0], face.nodes[0]),
      SymbolicPoint::mesh_node(triangle[1], face.nodes[1]),
      SymbolicPoint::mesh_node(triangle[2], face.nodes[2])};
  Eigen::AlignedBox3d face_box;
  face_box.setEmpty();
  for (const Vec3& corner : triangle) face_box.extend(corner);
  FaceFront front;
  for (const auto& [p, q] : segments) {
    if (!Eigen::AlignedBox3d(p.cwiseMin(q), p.cwiseMax(q)).intersects(face_box)) continue;
    const std::optional<double> t =
        symbolic_crossing(SymbolicPoint::blade_point(p), SymbolicPoint::blade_point(q), symbolic_face);
    if (!t || ++front.crossings > 1) continue;
    // The weights of the rounded point, kept kLeastCutParameter inside the face (a piercing the
    // perturbation resolved on the face's edge or corner has a zero weight there).
    const fem::Vec3 x = p + *t * (q - p);
    std::array<double, 3> weights = barycentric(x, triangle[0], triangle[1], triangle[2]);
    double sum = 0.0;
    for (double& w : weights) sum += (w = std::max(w, kLeastCutParameter));
    for (double& w : weights) w /= sum;
    front.point = FrontPoint{interpolate(positions, face.nodes, weights), weights};
  }
  return front;
}

std::vector<std::array<Vec3, 2>> side_front(const SweptSurface& surface, bool first_pose) {
  std::vector<std::array<Vec3, 2>> sides(surface.end_paths.begin(), surface.end_paths.end());
  if (first_pose && surface.moved) sides.insert(sides.end(), surface.start.begin(), surface.start.end());
  // A resting end draws nothing.
  std::erase_if(sides, [](const std::array<Vec3, 2>& segment) { return segment[0] == segment[1]; });
  return sides;
}

void drop_notches_beside_other_cuts(CutState& cut) {
  if (cut.front_point_count() <= 2 && cut.cut_edges == 0) return;
  for (std::uint8_t& points : cut.front_points)
    if (points == 2) points = 0;
}

fem::Vec3 interpolate(std::span<const fem::Vec3> positions, std::span<const fem::NodeId> nodes,
                      std::span<const double> weights) {
  fem::Vec3 x = fem::Vec3::Zero();
  for (std::size_t k = 0; k < weights.size(); ++k)
    if (weights[k] != 0.0) x += weights[k] * positions[static_cast<std::size_t>(nodes[k])];
  return x;
}

std::vector<fem::Vec3> current_positions_or_rest(const fem::TetMesh& mesh,
                                                 std::span<const fem::Vec3> positions,
                                                 const char* where) {
  if (positions.empty()) return {mesh.rest_positions().begin(), mesh.rest_positions().end()};
  if (positions.size() != mesh.num_nodes())
    throw std::invalid_argument(std::string(where) + ": " + std::to_string(positions.size()) +
                                " current positions for " + std::to_string(mesh.num_nodes()) +
                                " nodes");
  for (std::size_t n = 0; n < positions.size(); ++n)
    if (!positions[n].allFinite())
      throw std::invalid_argument(std::string(where) + ": current position of node " +
                                  std::to_string(n) + " is not finite");
  return {positions.begin(), positions.end()};
}

// Barycentric weights of x (in the triangle's plane up to rounding) in the triangle abc.
std::array<double, 3> barycentric(const fem::Vec3& x, const fem::Vec3& a, const fem::Vec3& b,
                                  const fem::Vec3& c) {
  const fem::Vec3 n = (b - a).cross(c - a);
  const double area2 = n.squaredNorm();
  const double wa = n.dot((c - b).cross(x - b)) / area2;
  const double wb = n.dot((a - c).cross(x - c)) / area2;
  return {wa, wb, 1.0 - wa - wb};
}

}  // namespace softcut::cutting::detail
