#include "planar_cut.h"

#include <stdexcept>

namespace softcut::cutting::testing {
namespace {

Vec3 random_unit(std::mt19937& random) {
  std::normal_distribution<double> gaussian;
  return Vec3(gaussian(random), gaussian(random), gaussian(random)).normalized();
}

// Signed distance of x from the cut plane.
double plane_side(const HalfPlaneCut& cut, const Vec3& x) { return cut.normal.dot(x - cut.point); }

}  // namespace

HalfPlaneCut random_half_plane(std::mt19937& random, const fem::TetMesh& mesh, fem::TetId tet,
                               double spread) {
  std::uniform_real_distribution<double> uniform(0.05, 1.0);
  const fem::TetNodes& nodes = mesh.tet(tet);
  std::array<double, 4> weight{};
  double total = 0;
  for (double& w : weight) total += (w = uniform(random));
  Vec3 centre = Vec3::Zero();
  for (std::size_t v = 0; v < 4; ++v) centre += weight[v] / total * mesh.rest_position(nodes[v]);

  HalfPlaneCut cut;
  cut.point = centre;
  cut.normal = random_unit(random);
  Vec3 in_plane = random_unit(random);
  in_plane -= in_plane.dot(cut.normal) * cut.normal;
  cut.front_normal = in_plane.normalized();
  Vec3 offset = spread * random_unit(random);
  offset -= offset.dot(cut.normal) * cut.normal;
  cut.front_point = centre + offset;
  return cut;
}

PlanarCutData planar_cut_data(const fem::TetMesh& mesh, const std::vector<fem::TetId>& tets,
                              const HalfPlaneCut& cut, double margin) {
  PlanarCutData data;
  // The plane's section point on each crossed edge, whether or not it is behind the front.
  std::map<fem::EdgeKey, double> section;
  for (fem::TetId t : tets)
    for (int e = 0; e < 6; ++e) {
      const fem::EdgeKey key = fem::edge_key_of(mesh.tet(t), e);
      const Vec3& from = mesh.rest_position(key.nodes[0]);
      const Vec3& to = mesh.rest_position(key.nodes[1]);
      const double a = plane_side(cut, from), b = plane_side(cut, to);
      if (a * b >= 0) continue;
      const double parameter = a / (a - b);
      if (parameter < margin || parameter > 1 - margin) data.well_separated = false;
      section[key] = parameter;
      if (cut.behind_front(from + parameter * (to - from))) data.edge_parameter[key] = parameter;
    }
  auto section_point = [&](const fem::EdgeKey& key) {
    const Vec3& from = mesh.rest_position(key.nodes[0]);
    return Vec3(from + section.at(key) * (mesh.rest_position(key.nodes[1]) - from));
  };
  // A face's section is one segment between its two crossed edges; the front crosses it when
  // exactly one end is behind.
  for (fem::TetId t : tets)
    for (int f = 0; f < 4; ++f) {
      const fem::FaceKey face = fem::face_key_of(mesh.tet(t), f);
      std::vector<fem::EdgeKey> crossed;
      for (const auto& [i, j] : {std::pair{0, 1}, std::pair{0, 2}, std::pair{1, 2}}) {
        const fem::EdgeKey key = fem::make_edge_key(face.nodes[static_cast<std::size_t>(i)],
                                                    face.nodes[static_cast<std::size_t>(j)]);
        if (section.count(key)) crossed.push_back(key);
      }
      if (crossed.size() != 2) continue;
      const Vec3 x = section_point(crossed[0]), y = section_point(crossed[1]);
      const bool x_behind = data.edge_parameter.count(crossed[0]) > 0;
      const bool y_behind = data.edge_parameter.count(crossed[1]) > 0;
      if (x_behind == y_behind) continue;
      const double fx = cut.front_normal.dot(x - cut.front_point);
      const double fy = cut.front_normal.dot(y - cut.front_point);
      const double s = fx / (fx - fy);
      if (s < margin || s > 1 - margin) data.well_separated = false;
      data.face_point[face] = x + s * (y - x);
    }
  return data;
}

CutState labelled_state(const fem::TetNodes& tet, const PlanarCutData& data, bool tool_inside) {
  CutState state;
  for (int e = 0; e < 6; ++e)
    if (data.edge_parameter.count(fem::edge_key_of(tet, e)))
      state.cut_edges = static_cast<std::uint8_t>(state.cut_edges | 1u << e);
  for (int f = 0; f < 4; ++f)
    if (data.face_point.count(fem::face_key_of(tet, f)))
      state.front_points[static_cast<std::size_t>(f)] = 1;
  state.tool_inside = tool_inside && state.front_point_count() > 0;
  return state;
}

bool plane_crosses(const fem::TetMesh& mesh, fem::TetId tet, const HalfPlaneCut& cut) {
  bool below = false, above = false;
  for (fem::NodeId n : mesh.tet(tet)) {
    const double side = plane_side(cut, mesh.rest_position(n));
    below = below || side < 0;
    above = above || side > 0;
  }
  return below && above;
}

SubdividedMesh subdivide(const fem::TetMesh& mesh, const std::vector<fem::TetId>& tets,
                         const PlanarCutData& data, PatternFamily family, bool tool_inside,
                         FaceRule faces) {
  return subdivide(mesh, tets, data,
                   std::vector<TetTreatment>(tets.size(), {family, tool_inside, faces, kAllFaces}));
}

SubdividedMesh subdivide(const fem::TetMesh& mesh, const std::vector<fem::TetId>& tets,
                         const PlanarCutData& data, const std::vector<TetTreatment>& treatments) {
  if (treatments.size() != tets.size())
    throw std::invalid_argument("subdivide: one treatment per tet is needed");
  SubdividedMesh result;
  for (const Vec3& x : mesh.rest_positions()) result.mesh.add_node(x);
  std::map<std::pair<fem::EdgeKey, fem::NodeId>, fem::NodeId> edge_copies;
  std::map<fem::FaceKey, fem::NodeId> face_nodes;
  std::map<MeshPatternNode, fem::NodeId> derived_nodes;  // made before the sub-tets that use them
  auto resolve = [&](const MeshPatternNode& node) -> fem::NodeId {
    switch (node.kind) {
      case PatternNodeKind::face_midpoint:
      case PatternNodeKind::centre:
        return derived_nodes.at(node);
      case PatternNodeKind::vertex:
        return node.vertex;
      case PatternNodeKind::edge_point: {
        const auto key = std::pair{node.edge, node.vertex};
        if (const auto found = edge_copies.find(key); found != edge_copies.end())
          return found->second;
        const Vec3& from = mesh.rest_position(node.edge.nodes[0]);
        const Vec3& to = mesh.rest_position(node.edge.nodes[1]);
        const fem::NodeId id =
            result.mesh.add_node(from + data.edge_parameter.at(node.edge) * (to - from));
        edge_copies.emplace(key, id);
        return id;
      }
      case PatternNodeKind::face_point: {
        if (const auto found = face_nodes.find(node.face); found != face_nodes.end())
          return found->second;
        const fem::NodeId id = result.mesh.add_node(data.face_point.at(node.face));
        face_nodes.emplace(node.face, id);
        return id;
      }
    }
    throw std::logic_error("subdivide: unknown pattern node kind");
  };

  std::vector<bool> replaced(mesh.tet_slot_count(), false);
  for (fem::TetId t : tets) replaced[static_cast<std::size_t>(t)] = true;
  mesh.for_each_tet([&](fem::TetId t, const fem::TetNodes& nodes) {
    if (!replaced[static_cast<std::size_t>(t)]) result.mesh.add_tet(nodes);
  });
  for (std::size_t i = 0; i < tets.size(); ++i) {
    const fem::TetNodes& nodes = mesh.tet(tets[i]);
    const auto [family, tool_inside, faces, bisected_faces] = treatments[i];
    const CutState state = labelled_state(nodes, data, tool_inside);
    result.states.push_back(state);
    if (phase_of(state) ==
        CutPhase::start) {  // the plane missed it or crossed it ahead of the front
      result.mesh.add_tet(nodes);
      result.sub_tet_counts.push_back(1);
      continue;
    }
    const SubdivisionPattern& sub = cutting::pattern(family, state, nodes, faces, bisected_faces);
    for (const DerivedNode& derived : sub.derived) {
      const MeshPatternNode key = mesh_node(derived.node, nodes);
      if (derived_nodes.count(key)) continue;  // a midpoint the face's other tet made
      Vec3 mean = Vec3::Zero();
      for (const PatternNode& parent : derived.parents)
        mean += result.mesh.rest_position(resolve(mesh_node(parent, nodes)));
      derived_nodes.emplace(key, result.mesh.add_node(mean / static_cast<double>(derived.parents.size())));
    }
    for (const auto& sub_tet : sub.tets) {
      fem::TetNodes ids{};
      for (std::size_t k = 0; k < 4; ++k) ids[k] = resolve(mesh_node(sub_tet[k], nodes));
      result.mesh.add_tet(ids);
    }
    result.sub_tet_counts.push_back(static_cast<int>(sub.tets.size()));
  }
  return result;
}

}  // namespace softcut::cutting::testing
