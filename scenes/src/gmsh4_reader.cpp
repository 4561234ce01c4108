// gmsh version 4.1 ($Entities, node blocks, element blocks; ASCII and binary).
// In binary files the counts and tags are size_t (8 bytes), dimensions, entity tags, types and
// physical tags int32, coordinates double; text files hold the same values in the same order.

#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "gmsh_format.h"

namespace softcut::scenes::detail {
namespace {

// Reads gmsh 4.1 values in either encoding, so that the section readers exist once.
class GmshValues {
 public:
  GmshValues(FileCursor& cursor, bool binary) : cursor_(cursor), binary_(binary) {}

  FileCursor& cursor() { return cursor_; }
  bool binary() const { return binary_; }

  // A size_t field: a count or a node/element tag.
  std::int64_t size_value(std::string_view what) {
    if (!binary_) {
      const std::int64_t value = cursor_.next_int64(what);
      if (value < 0) cursor_.fail(std::string(what) + " is negative (" + std::to_string(value) + ")");
      return value;
    }
    const auto value = cursor_.read_binary<std::uint64_t>(what);
    if (value > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
      cursor_.fail(std::string(what) + " " + std::to_string(value) + " is out of range");
    return static_cast<std::int64_t>(value);
  }
  // A count of records that take at least `text_bytes` (text) or `binary_bytes` (binary) each,
  // checked against the rest of the file before anybody allocates for it.
  std::uint64_t count(std::string_view what, std::uint64_t text_bytes, std::uint64_t binary_bytes) {
    const auto value = static_cast<std::uint64_t>(size_value(what));
    const std::uint64_t bytes = binary_ ? binary_bytes : text_bytes;
    if (bytes > 0 && value > cursor_.remaining() / bytes)
      cursor_.fail(std::string(what) + " " + std::to_string(value) +
                   " is more than the remaining " + std::to_string(cursor_.remaining()) +
                   " bytes of the file can hold");
    return value;
  }
  int int_value(std::string_view what) {
    return binary_ ? cursor_.read_binary<std::int32_t>(what) : cursor_.next_int(what);
  }
  double double_value(std::string_view what) {
    return binary_ ? cursor_.read_binary<double>(what) : cursor_.next_double(what);
  }
  // Binary sections start on the line after their header.
  void start_section() {
    if (binary_) cursor_.skip_line_break();
  }

 private:
  FileCursor& cursor_;
  bool binary_;
};

using EntityKey = std::pair<int, int>;  // (dimension, tag)
using EntityPhysicalTags = std::map<EntityKey, std::vector<int>>;

void read_entities(GmshValues& values, EntityPhysicalTags& physical_tags) {
  values.start_section();
  std::array<std::uint64_t, 4> counts{};
  // A point record is at least "1 0 0 0 0" (10 bytes) or 4 + 24 + 8 bytes; a curve, surface or
  // volume record at least 16 text bytes or 4 + 48 + 16 binary bytes.
  for (int dimension = 0; dimension < 4; ++dimension)
    counts[static_cast<std::size_t>(dimension)] = values.count(
        "number of entities", dimension == 0 ? 10 : 16, dimension == 0 ? 36 : 68);
  for (int dimension = 0; dimension < 4; ++dimension) {
    for (std::uint64_t i = 0; i < counts[static_cast<std::size_t>(dimension)]; ++i) {
      const int tag = values.int_value("entity tag");
      const FileLocation where = values.cursor().location();
      const int coordinates = dimension == 0 ? 3 : 6;  // a point, or a bounding box
      for (int c = 0; c < coordinates; ++c) values.double_value("entity coordinate");
      const std::uint64_t physical_count = values.count("number of physical tags", 2, 4);
      std::vector<int> physicals;
      physicals.reserve(physical_count);
      for (std::uint64_t p = 0; p < physical_count; ++p)
        physicals.push_back(values.int_value("physical tag"));
      if (dimension > 0) {
        const std::uint64_t bounding_count = values.count("number of bounding entities", 2, 4);
        for (std::uint64_t b = 0; b < bounding_count; ++b) values.int_value("bounding entity tag");
      }
      if (!physical_tags.try_emplace({dimension, tag}, std::move(physicals)).second)
        values.cursor().fail_at(where, "entity (dimension " + std::to_string(dimension) + ", tag " +
                                           std::to_string(tag) + ") is defined twice");
    }
  }
  values.cursor().expect_token("$EndEntities");
}

int checked_entity_dimension(GmshValues& values) {
  const int dimension = values.int_value("entity dimension");
  if (dimension < 0 || dimension > 3)
    values.cursor().fail("entity dimension " + std::to_string(dimension) + " is not 0..3");
  return dimension;
}

void read_nodes(GmshValues& values, MeshFileBuilder& builder) {
  values.start_section();
  // Block header: "0 1 0 0" (8 text bytes) or 3 * 4 + 8 binary bytes.
  const std::uint64_t block_count = values.count("number of node blocks", 8, 20);
  // Per node at least a tag and three coordinates: "1\n0 0 0\n" or 8 + 24 bytes.
  const std::uint64_t node_count = values.count("number of nodes", 8, 32);
  const FileLocation node_count_where = values.cursor().location();
  values.size_value("minimum node tag");
  values.size_value("maximum node tag");
  builder.reserve_nodes(node_count);
  std::uint64_t nodes_read = 0;
  std::vector<std::pair<std::int64_t, FileLocation>> block_tags;
  for (std::uint64_t block = 0; block < block_count; ++block) {
    const int dimension = checked_entity_dimension(values);
    values.int_value("entity tag");
    const int parametric = values.int_value("parametric flag");
    if (parametric != 0 && parametric != 1)
      values.cursor().fail("parametric flag " + std::to_string(parametric) + " is not 0 or 1");
    const std::uint64_t in_block = values.count("number of nodes in block", 8, 32);
    if (in_block > node_count - nodes_read)
      values.cursor().fail("node block of " + std::to_string(in_block) + " nodes, but only " +
                           std::to_string(node_count - nodes_read) +
                           " of the declared nodes remain");
    block_tags.clear();
    block_tags.reserve(in_block);
    for (std::uint64_t i = 0; i < in_block; ++i) {
      const std::int64_t tag = values.size_value("node tag");
      block_tags.emplace_back(tag, values.cursor().location());
    }
    const int extra_parameters = parametric == 1 ? dimension : 0;
    for (const auto& [tag, tag_where] : block_tags) {
      fem::Vec3 position;
      position.x() = values.double_value("node x coordinate");
      // Text files keep the coordinates on a line of their own: name that line.
      const FileLocation where = values.binary() ? tag_where : values.cursor().location();
      position.y() = values.double_value("node y coordinate");
      position.z() = values.double_value("node z coordinate");
      for (int u = 0; u < extra_parameters; ++u) values.double_value("node parametric coordinate");
      builder.add_node(tag, position, where);
    }
    nodes_read += in_block;
  }
  if (nodes_read != node_count)
    values.cursor().fail_at(node_count_where, "$Nodes declares " + std::to_string(node_count) +
                         " nodes but its blocks hold " + std::to_string(nodes_read));
  values.cursor().expect_token("$EndNodes");
}

void read_elements(GmshValues& values, const EntityPhysicalTags& physical_tags,
                   MeshFileBuilder& builder) {
  values.start_section();
  const std::uint64_t block_count = values.count("number of element blocks", 8, 20);
  // Per element at least a tag and one node: "1 1\n" or 16 bytes.
  const std::uint64_t element_count = values.count("number of elements", 4, 16);
  const FileLocation element_count_where = values.cursor().location();
  values.size_value("minimum element tag");
  values.size_value("maximum element tag");
  builder.reserve_tets(element_count);
  std::uint64_t elements_read = 0;
  const std::vector<int> no_physical_tags;
  std::vector<std::int64_t> nodes;
  for (std::uint64_t block = 0; block < block_count; ++block) {
    const int dimension = checked_entity_dimension(values);
    const int entity = values.int_value("entity tag");
    const int type_number = values.int_value("element type");
    const FileLocation block_where = values.cursor().location();
    const GmshElementType type = gmsh_element_type(type_number, values.cursor());
    const auto record_values = static_cast<std::uint64_t>(1 + type.node_count);
    const std::uint64_t in_block =
        values.count("number of elements in block", 2 * record_values, 8 * record_values);
    if (in_block > element_count - elements_read)
      values.cursor().fail("element block of " + std::to_string(in_block) +
                           " elements, but only " + std::to_string(element_count - elements_read) +
                           " of the declared elements remain");
    if (type.kind == GmshElementType::Kind::higher_order_tet && in_block > 0)
      refuse_higher_order_tet(type_number, values.cursor(), block_where);
    const auto physicals_found = physical_tags.find({dimension, entity});
    const std::vector<int>& physicals =
        physicals_found == physical_tags.end() ? no_physical_tags : physicals_found->second;
    const int tet_physical_tag = physicals.empty() ? 0 : physicals.front();
    nodes.resize(static_cast<std::size_t>(type.node_count));
    for (std::uint64_t e = 0; e < in_block; ++e) {
      const std::int64_t number = values.size_value("element tag");
      const FileLocation where = values.cursor().location();
      for (auto& node : nodes) node = values.size_value("element node tag");
      for (int physical : physicals)
        builder.add_group_cell(type.dimension, physical, nodes, number, where);
      if (type.kind == GmshElementType::Kind::linear_tet)
        builder.add_tet(number, {nodes[0], nodes[1], nodes[2], nodes[3]}, tet_physical_tag, where);
      else
        builder.count_skipped_cells();
    }
    elements_read += in_block;
  }
  if (elements_read != element_count)
    values.cursor().fail_at(element_count_where, "$Elements declares " + std::to_string(element_count) +
                         " elements but its blocks hold " + std::to_string(elements_read));
  values.cursor().expect_token("$EndElements");
}

}  // namespace

MeshFileData read_gmsh4(FileCursor& cursor, bool binary) {
  MeshFileBuilder builder(cursor.source(), cursor.source(), "element");
  GmshValues values(cursor, binary);
  EntityPhysicalTags physical_tags;
  bool have_entities = false, have_nodes = false, have_elements = false;
  while (!cursor.at_end()) {
    const std::string_view section = cursor.next_token("a section name such as $Nodes");
    if (section == "$Entities") {
      if (have_entities) cursor.fail("second $Entities section");
      if (have_elements) cursor.fail("$Entities must come before $Elements");
      have_entities = true;
      read_entities(values, physical_tags);
    } else if (section == "$Nodes") {
      if (have_nodes) cursor.fail("second $Nodes section");
      have_nodes = true;
      read_nodes(values, builder);
    } else if (section == "$Elements") {
      if (have_elements) cursor.fail("second $Elements section");
      have_elements = true;
      read_elements(values, physical_tags, builder);
    } else {
      read_other_gmsh_section(cursor, section, builder);
    }
  }
  if (!have_nodes) cursor.fail("no $Nodes section");
  if (!have_elements) cursor.fail("no $Elements section");
  return builder.finish(binary ? "gmsh 4.1 binary" : "gmsh 4.1 ascii");
}

}  // namespace softcut::scenes::detail
