#include "mesh_file_builder.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace softcut::scenes::detail {
namespace {

// A tet is degenerate when |6V| <= kZeroVolumeTolerance * Lmax^3: 1e-14 is a few hundred ulps of
// the determinant's rounding error for well-scaled coordinates, far below any usable element
// (a regular tet has 6V = Lmax^3 / sqrt(2)).
constexpr double kZeroVolumeTolerance = 1e-14;

struct SortedNodesHash {
  std::size_t operator()(const std::array<fem::NodeId, 4>& nodes) const noexcept {
    std::uint64_t h = 0x9e3779b97f4a7c15ULL;
    for (fem::NodeId id : nodes) {
      h ^= static_cast<std::uint32_t>(id);
      h *= 0xbf58476d1ce4e5b9ULL;
      h ^= h >> 31;
    }
    return static_cast<std::size_t>(h);
  }
};

std::string format_number(double value) {
  std::ostringstream out;
  out.precision(3);
  out << value;
  return out.str();
}

}  // namespace

MeshFileBuilder::MeshFileBuilder(std::string nodes_source, std::string elements_source,
                                 std::string element_word)
    : nodes_source_(std::move(nodes_source)),
      elements_source_(std::move(elements_source)),
      element_word_(std::move(element_word)) {}

void MeshFileBuilder::add_node(std::int64_t file_number, const fem::Vec3& position,
                               const FileLocation& where) {
  if (!position.allFinite())
    throw InputError(nodes_source_, where.to_string(),
                     "node " + std::to_string(file_number) + " has a non-finite coordinate (" +
                         format_number(position.x()) + ", " + format_number(position.y()) + ", " +
                         format_number(position.z()) + ")");
  if (positions_.size() >= static_cast<std::size_t>(std::numeric_limits<fem::NodeId>::max()))
    throw InputError(nodes_source_, where.to_string(), "too many nodes");
  const auto id = static_cast<fem::NodeId>(positions_.size());
  const auto [entry, inserted] = node_of_file_number_.try_emplace(file_number, id);
  if (!inserted)
    throw InputError(nodes_source_, where.to_string(),
                     "node " + std::to_string(file_number) + " is defined twice (first at " +
                         node_locations_[static_cast<std::size_t>(entry->second)].to_string() + ")");
  positions_.push_back(position);
  node_locations_.push_back(where);
}

void MeshFileBuilder::add_tet(std::int64_t element_number,
                              const std::array<std::int64_t, 4>& file_nodes, int physical_tag,
                              const FileLocation& where) {
  tets_.push_back({file_nodes, element_number, physical_tag, where});
}

void MeshFileBuilder::add_group_cell(int dimension, int tag,
                                     std::span<const std::int64_t> file_nodes,
                                     std::int64_t element_number, const FileLocation& where) {
  for (std::int64_t node : file_nodes)
    group_references_.push_back({{dimension, tag}, node, element_number, where});
}

void MeshFileBuilder::name_group(int dimension, int tag, std::string name) {
  group_names_[{dimension, tag}] = std::move(name);
}

InputError MeshFileBuilder::element_error(std::int64_t element_number, const FileLocation& where,
                                          const std::string& problem) const {
  return InputError(elements_source_, where.to_string(),
                    element_word_ + " " + std::to_string(element_number) + " " + problem);
}

void MeshFileBuilder::fail_element(std::int64_t element_number, const FileLocation& where,
                                   const std::string& problem) const {
  throw element_error(element_number, where, problem);
}

fem::NodeId MeshFileBuilder::resolve(std::int64_t file_node, std::int64_t element_number,
                                     const FileLocation& where) const {
  const auto found = node_of_file_number_.find(file_node);
  if (found == node_of_file_number_.end())
    fail_element(element_number, where,
                 "refers to node " + std::to_string(file_node) + ", which is not defined");
  return found->second;
}

namespace {

// Whether a violation found by validate() makes the file unusable. A boundary that is not a
// 2-manifold at an edge or a vertex (two parts touching along an edge or at a point) is a
// legitimate mesh, e.g. one written after cuts, and is read; a face in three tets, two tets
// overlapping across a face, or a boundary with a hole or T-junction (a non-conforming mesh) is
// not.
bool refuses_file(const fem::MeshViolation& violation) {
  using Kind = fem::MeshViolation::Kind;
  return violation.kind != Kind::non_manifold_boundary_edge &&
         violation.kind != Kind::non_manifold_boundary_vertex;
}

}  // namespace

// The per-tet checks in finish() cannot see how tets fit together; TetMesh::validate() can. Its
// first finding that refuses the file becomes the error, named by the file's element number and
// place where a tet is involved.
std::optional<InputError> MeshFileBuilder::misfit(const fem::TetMesh& mesh) const {
  std::vector<fem::MeshViolation> violations = mesh.validate();
  std::erase_if(violations, [](const fem::MeshViolation& v) { return !refuses_file(v); });
  if (violations.empty()) return std::nullopt;
  const fem::MeshViolation& first = violations.front();
  std::string problem = "the mesh is not valid (" + fem::to_string(first.kind) + "): " +
                        first.message + " [tet and node ids count from 0 in file order]";
  if (violations.size() > 1)
    problem += "; " + std::to_string(violations.size() - 1) + " more problem(s)";
  if (!first.tets.empty() && first.tets.front() >= 0 &&
      static_cast<std::size_t>(first.tets.front()) < tets_.size()) {
    const RawTet& raw = tets_[static_cast<std::size_t>(first.tets.front())];
    return element_error(raw.element_number, raw.where, "is part of an invalid mesh: " + problem);
  }
  return InputError(elements_source_, "", problem);
}

MeshFileData MeshFileBuilder::finish(std::string format) {
  if (tets_.empty())
    throw InputError(elements_source_, "",
                     "no tetrahedra in the file (" + std::to_string(skipped_cells_) +
                         " other cells skipped)");
  MeshFileData data;
  data.format = std::move(format);
  data.skipped_cells = skipped_cells_;

  std::vector<fem::TetNodes> tets;
  tets.reserve(tets_.size());
  std::unordered_map<std::array<fem::NodeId, 4>, std::size_t, SortedNodesHash> tet_of_node_set;
  tet_of_node_set.reserve(tets_.size());
  for (std::size_t index = 0; index < tets_.size(); ++index) {
    const RawTet& raw = tets_[index];
    fem::TetNodes nodes;
    for (std::size_t k = 0; k < 4; ++k)
      nodes[k] = resolve(raw.file_nodes[k], raw.element_number, raw.where);
    for (std::size_t a = 0; a < 4; ++a)
      for (std::size_t b = a + 1; b < 4; ++b)
        if (nodes[a] == nodes[b])
          fail_element(raw.element_number, raw.where,
                       "uses node " + std::to_string(raw.file_nodes[a]) + " twice");

    const auto p = [&](std::size_t k) -> const fem::Vec3& {
      return positions_[static_cast<std::size_t>(nodes[k])];
    };
    const fem::Vec3 e1 = p(1) - p(0), e2 = p(2) - p(0), e3 = p(3) - p(0);
    const double six_volume = e1.dot(e2.cross(e3));
    double longest_squared = 0.0;
    for (const auto& edge : fem::kLocalEdgeVertices)
      longest_squared = std::max(longest_squared,
                                 (p(static_cast<std::size_t>(edge[1])) -
                                  p(static_cast<std::size_t>(edge[0]))).squaredNorm());
    const double longest = std::sqrt(longest_squared);
    if (!std::isfinite(six_volume) || !std::isfinite(longest))
      fail_element(raw.element_number, raw.where,
                   "has a volume that overflows (coordinates too large)");
    if (six_volume == 0.0 ||
        std::abs(six_volume) <= kZeroVolumeTolerance * longest * longest * longest)
      fail_element(raw.element_number, raw.where,
                   "has zero volume (6V = " + format_number(six_volume) + ", longest edge " +
                       format_number(longest) + ")");
    if (six_volume < 0.0) {
      std::swap(nodes[2], nodes[3]);
      ++data.reoriented_tets;
    }

    std::array<fem::NodeId, 4> sorted = nodes;
    std::sort(sorted.begin(), sorted.end());
    const auto [entry, inserted] = tet_of_node_set.try_emplace(sorted, index);
    if (!inserted) {
      const RawTet& first = tets_[entry->second];
      fail_element(raw.element_number, raw.where,
                   "has the same nodes as " + element_word_ + " " +
                       std::to_string(first.element_number) +
                       (first.where.unit == FileLocation::Unit::none
                            ? std::string()
                            : " (" + first.where.to_string() + ")"));
    }
    tets.push_back(nodes);
  }

  std::map<std::pair<int, int>, std::vector<fem::NodeId>> group_nodes;
  for (const auto& [key, name] : group_names_) group_nodes[key];
  for (const GroupReference& reference : group_references_)
    group_nodes[reference.group].push_back(
        resolve(reference.file_node, reference.element_number, reference.where));

  for (const fem::Vec3& position : positions_) data.mesh.add_node(position);
  data.tet_physical_tag.reserve(tets.size());
  for (std::size_t index = 0; index < tets.size(); ++index) {
    data.mesh.add_tet(tets[index]);
    data.tet_physical_tag.push_back(tets_[index].physical_tag);
  }
  data.misfit = misfit(data.mesh);
  for (auto& [key, nodes] : group_nodes) {
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
    PhysicalGroup group;
    group.dimension = key.first;
    group.tag = key.second;
    if (const auto name = group_names_.find(key); name != group_names_.end())
      group.name = name->second;
    group.nodes = std::move(nodes);
    data.physical_groups.push_back(std::move(group));
  }
  return data;
}

}  // namespace softcut::scenes::detail
