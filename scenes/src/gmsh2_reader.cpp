// gmsh versions 1 ($NOD/$ELM) and 2.x ($Nodes/$Elements, ASCII and binary).

#include <array>
#include <string>
#include <vector>

#include "gmsh_format.h"

namespace softcut::scenes::detail {
namespace {

// One element once parsed: where it came from, its type, physical tag and nodes.
struct GmshElement {
  std::int64_t number = 0;
  int type = 0;
  int physical_tag = 0;
  std::vector<std::int64_t> nodes;
  FileLocation where;
};

void add_element(const GmshElement& element, const FileCursor& cursor, MeshFileBuilder& builder) {
  const GmshElementType type = gmsh_element_type(element.type, cursor);
  if (element.physical_tag != 0)
    builder.add_group_cell(type.dimension, element.physical_tag, element.nodes, element.number,
                           element.where);
  switch (type.kind) {
    case GmshElementType::Kind::linear_tet:
      builder.add_tet(element.number,
                      {element.nodes[0], element.nodes[1], element.nodes[2], element.nodes[3]},
                      element.physical_tag, element.where);
      break;
    case GmshElementType::Kind::higher_order_tet:
      refuse_higher_order_tet(element.type, cursor, element.where);
    case GmshElementType::Kind::other:
      builder.count_skipped_cells();
      break;
  }
}

// Text node records "number x y z", shared by versions 1 and 2.
void read_text_nodes(FileCursor& cursor, MeshFileBuilder& builder, std::string_view end_marker) {
  // Smallest record: "1 0 0 0" and a line break.
  const std::uint64_t count = cursor.next_count("number of nodes", 8);
  builder.reserve_nodes(count);
  for (std::uint64_t i = 0; i < count; ++i) {
    const std::int64_t number = cursor.next_int64("node number");
    const FileLocation where = cursor.location();
    fem::Vec3 position;
    position.x() = cursor.next_double("node x coordinate");
    position.y() = cursor.next_double("node y coordinate");
    position.z() = cursor.next_double("node z coordinate");
    builder.add_node(number, position, where);
  }
  cursor.expect_token(end_marker);
}

void read_binary_nodes(FileCursor& cursor, MeshFileBuilder& builder) {
  constexpr std::uint64_t kRecordBytes = sizeof(std::int32_t) + 3 * sizeof(double);
  const std::uint64_t count = cursor.next_count("number of nodes", 0);
  cursor.skip_line_break();
  cursor.require_records(count, kRecordBytes, "binary node records");
  builder.reserve_nodes(count);
  for (std::uint64_t i = 0; i < count; ++i) {
    const auto number = cursor.read_binary<std::int32_t>("node number");
    const FileLocation where = cursor.location();
    fem::Vec3 position;
    for (int axis = 0; axis < 3; ++axis) position[axis] = cursor.read_binary<double>("node coordinate");
    builder.add_node(number, position, where);
  }
  cursor.expect_token("$EndNodes");
}

int checked_node_count(int type, const FileCursor& cursor) {
  return gmsh_element_type(type, cursor).node_count;
}

// Version 1 element: "number type physical elementary node-count nodes...".
void read_gmsh1_elements(FileCursor& cursor, MeshFileBuilder& builder) {
  // Smallest record: "1 15 0 0 1 1" and a line break.
  const std::uint64_t count = cursor.next_count("number of elements", 12);
  builder.reserve_tets(count);
  GmshElement element;
  for (std::uint64_t i = 0; i < count; ++i) {
    element.number = cursor.next_int64("element number");
    element.where = cursor.location();
    element.type = cursor.next_int("element type");
    const int node_count = checked_node_count(element.type, cursor);
    element.physical_tag = cursor.next_int("physical tag");
    cursor.next_int("elementary tag");
    const int declared = cursor.next_int("number of element nodes");
    if (declared != node_count)
      cursor.fail("element " + std::to_string(element.number) + " of type " +
                  std::to_string(element.type) + " declares " + std::to_string(declared) +
                  " nodes instead of " + std::to_string(node_count));
    element.nodes.resize(static_cast<std::size_t>(node_count));
    for (auto& node : element.nodes) node = cursor.next_int64("element node number");
    add_element(element, cursor, builder);
  }
  cursor.expect_token("$ENDELM");
}

// Version 2 text element: "number type tag-count tags... nodes...". The first tag is the
// physical group, the second the elementary entity, further ones are partitions.
void read_gmsh2_text_elements(FileCursor& cursor, MeshFileBuilder& builder) {
  // Smallest record: "1 15 0 1" and a line break.
  const std::uint64_t count = cursor.next_count("number of elements", 9);
  builder.reserve_tets(count);
  GmshElement element;
  for (std::uint64_t i = 0; i < count; ++i) {
    element.number = cursor.next_int64("element number");
    element.where = cursor.location();
    element.type = cursor.next_int("element type");
    const int node_count = checked_node_count(element.type, cursor);
    const std::uint64_t tag_count = cursor.next_count("number of element tags", 2);
    element.physical_tag = 0;
    for (std::uint64_t t = 0; t < tag_count; ++t) {
      const int tag = cursor.next_int("element tag");
      if (t == 0) element.physical_tag = tag;
    }
    element.nodes.resize(static_cast<std::size_t>(node_count));
    for (auto& node : element.nodes) node = cursor.next_int64("element node number");
    add_element(element, cursor, builder);
  }
  cursor.expect_token("$EndElements");
}

// Version 2 binary elements: blocks of a header (type, element count, tag count) followed by
// that many records of int32 (number, tags..., nodes...).
void read_gmsh2_binary_elements(FileCursor& cursor, MeshFileBuilder& builder) {
  const std::uint64_t count = cursor.next_count("number of elements", 0);
  cursor.skip_line_break();
  cursor.require_records(count, 2 * sizeof(std::int32_t), "binary element records");
  builder.reserve_tets(count);
  GmshElement element;
  std::uint64_t read = 0;
  while (read < count) {
    element.type = cursor.read_binary<std::int32_t>("element block type");
    const int node_count = checked_node_count(element.type, cursor);
    const auto in_block = cursor.read_binary<std::int32_t>("element block size");
    if (in_block <= 0 || static_cast<std::uint64_t>(in_block) > count - read)
      cursor.fail("element block of " + std::to_string(in_block) + " elements, but " +
                  std::to_string(count - read) + " of the declared elements remain");
    const auto tag_count = cursor.read_binary<std::int32_t>("element block tag count");
    if (tag_count < 0) cursor.fail("negative element tag count " + std::to_string(tag_count));
    const std::uint64_t record_bytes =
        sizeof(std::int32_t) * (1 + static_cast<std::uint64_t>(tag_count) + static_cast<std::uint64_t>(node_count));
    cursor.require_records(static_cast<std::uint64_t>(in_block), record_bytes, "binary element records");
    element.nodes.resize(static_cast<std::size_t>(node_count));
    for (std::int32_t e = 0; e < in_block; ++e) {
      element.number = cursor.read_binary<std::int32_t>("element number");
      element.where = cursor.location();
      element.physical_tag = 0;
      for (std::int32_t t = 0; t < tag_count; ++t) {
        const auto tag = cursor.read_binary<std::int32_t>("element tag");
        if (t == 0) element.physical_tag = tag;
      }
      for (auto& node : element.nodes) node = cursor.read_binary<std::int32_t>("element node number");
      add_element(element, cursor, builder);
    }
    read += static_cast<std::uint64_t>(in_block);
  }
  cursor.expect_token("$EndElements");
}

}  // namespace

MeshFileData read_gmsh1(FileCursor& cursor) {
  MeshFileBuilder builder(cursor.source(), cursor.source(), "element");
  bool have_nodes = false, have_elements = false;
  while (!cursor.at_end()) {
    const std::string_view section = cursor.next_token("a section ($NOD or $ELM)");
    if (section == "$NOD" || section == "$NOE") {
      if (have_nodes) cursor.fail("second node section");
      have_nodes = true;
      read_text_nodes(cursor, builder, section == "$NOD" ? "$ENDNOD" : "$ENDNOE");
    } else if (section == "$ELM") {
      if (have_elements) cursor.fail("second $ELM section");
      have_elements = true;
      read_gmsh1_elements(cursor, builder);
    } else {
      cursor.fail("expected $NOD or $ELM, found " + quoted(section));
    }
  }
  if (!have_nodes) cursor.fail("no $NOD section");
  if (!have_elements) cursor.fail("no $ELM section");
  return builder.finish("gmsh 1");
}

MeshFileData read_gmsh2(FileCursor& cursor, bool binary) {
  MeshFileBuilder builder(cursor.source(), cursor.source(), "element");
  bool have_nodes = false, have_elements = false;
  while (!cursor.at_end()) {
    const std::string_view section = cursor.next_token("a section name such as $Nodes");
    if (section == "$Nodes") {
      if (have_nodes) cursor.fail("second $Nodes section");
      have_nodes = true;
      if (binary)
        read_binary_nodes(cursor, builder);
      else
        read_text_nodes(cursor, builder, "$EndNodes");
    } else if (section == "$Elements") {
      if (have_elements) cursor.fail("second $Elements section");
      have_elements = true;
      if (binary)
        read_gmsh2_binary_elements(cursor, builder);
      else
        read_gmsh2_text_elements(cursor, builder);
    } else {
      read_other_gmsh_section(cursor, section, builder);
    }
  }
  if (!have_nodes) cursor.fail("no $Nodes section");
  if (!have_elements) cursor.fail("no $Elements section");
  return builder.finish(binary ? "gmsh 2.2 binary" : "gmsh 2.2 ascii");
}

}  // namespace softcut::scenes::detail
