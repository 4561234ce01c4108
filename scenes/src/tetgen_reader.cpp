// TetGen .node and .ele files (TetGen manual, section "File formats").
//   .node: "<points> <dimension = 3> <attributes> <boundary marker 0|1>", then per point
//          "<number> <x> <y> <z> [attributes] [boundary marker]"
//   .ele:  "<tets> <nodes per tet = 4> <attributes>", then per tet
//          "<number> <n1> <n2> <n3> <n4> [attributes]"
// '#' starts a comment. Point numbers start at 0 or 1 and run consecutively.

#include <cmath>
#include <limits>
#include <string>
#include <system_error>

#include "file_cursor.h"
#include "mesh_file_builder.h"
#include "mesh_format_readers.h"

namespace softcut::scenes::detail {
namespace {

void read_tetgen_nodes(FileCursor& cursor, MeshFileBuilder& builder) {
  // Smallest record: "0 0 0 0" and a line break.
  const std::uint64_t count = cursor.next_count("number of points", 8);
  if (count == 0) cursor.fail("the .node file has no points");
  const int dimension = cursor.next_int("dimension");
  if (dimension != 3) cursor.fail("dimension " + std::to_string(dimension) + " is not 3");
  const std::uint64_t attribute_count = cursor.next_count("number of point attributes", 2);
  const int marker_count = cursor.next_int("number of boundary markers");
  if (marker_count != 0 && marker_count != 1)
    cursor.fail("number of boundary markers " + std::to_string(marker_count) + " is not 0 or 1");
  builder.reserve_nodes(count);
  std::int64_t first_number = 0;
  for (std::uint64_t i = 0; i < count; ++i) {
    const std::int64_t number = cursor.next_int64("point number");
    const FileLocation where = cursor.location();
    if (i == 0) {
      if (number != 0 && number != 1)
        cursor.fail("the first point number must be 0 or 1, found " + std::to_string(number));
      first_number = number;
    } else if (number != first_number + static_cast<std::int64_t>(i)) {
      cursor.fail("point numbers must be consecutive: expected " +
                  std::to_string(first_number + static_cast<std::int64_t>(i)) + ", found " +
                  std::to_string(number));
    }
    fem::Vec3 position;
    position.x() = cursor.next_double("point x coordinate");
    position.y() = cursor.next_double("point y coordinate");
    position.z() = cursor.next_double("point z coordinate");
    for (std::uint64_t a = 0; a < attribute_count; ++a) cursor.next_double("point attribute");
    if (marker_count == 1) cursor.next_int64("boundary marker");
    builder.add_node(number, position, where);
  }
  if (!cursor.at_end())
    cursor.fail("more points than the declared " + std::to_string(count) + ", found " +
                quoted(cursor.next_token("")));
}

// The region attribute, when it is an integer, is the tet's physical tag (as gmsh's physical
// volume would be); any other attribute value gives 0.
int region_tag(double attribute) {
  if (attribute == std::trunc(attribute) && std::abs(attribute) <= std::numeric_limits<int>::max())
    return static_cast<int>(attribute);
  return 0;
}

void read_tetgen_tets(FileCursor& cursor, MeshFileBuilder& builder) {
  // Smallest record: "1 1 2 3 4" and a line break.
  const std::uint64_t count = cursor.next_count("number of tetrahedra", 10);
  const int nodes_per_tet = cursor.next_int("nodes per tetrahedron");
  if (nodes_per_tet == 10)
    cursor.fail("second-order tetrahedra (10 nodes) are not supported; mesh with linear tets");
  if (nodes_per_tet != 4)
    cursor.fail("nodes per tetrahedron " + std::to_string(nodes_per_tet) + " is not 4");
  const std::uint64_t attribute_count = cursor.next_count("number of tetrahedron attributes", 2);
  builder.reserve_tets(count);
  for (std::uint64_t i = 0; i < count; ++i) {
    const std::int64_t number = cursor.next_int64("tetrahedron number");
    const FileLocation where = cursor.location();
    std::array<std::int64_t, 4> nodes{};
    for (auto& node : nodes) node = cursor.next_int64("tetrahedron node number");
    int physical_tag = 0;
    for (std::uint64_t a = 0; a < attribute_count; ++a) {
      const double attribute = cursor.next_double("tetrahedron attribute");
      if (a == 0) physical_tag = region_tag(attribute);
    }
    builder.add_tet(number, nodes, physical_tag, where);
  }
  if (!cursor.at_end())
    cursor.fail("more tetrahedra than the declared " + std::to_string(count) + ", found " +
                quoted(cursor.next_token("")));
}

}  // namespace

MeshFileData read_tetgen(const std::filesystem::path& file) {
  std::filesystem::path node_file = file, ele_file = file;
  node_file.replace_extension(".node");
  ele_file.replace_extension(".ele");
  const std::filesystem::path& sibling = file.extension() == ".node" ? ele_file : node_file;
  std::error_code error;
  if (!std::filesystem::exists(sibling, error))
    throw InputError(file.string(), "",
                     "a TetGen mesh needs both files, but " + sibling.string() + " does not exist");

  const std::string node_bytes = read_file_bytes(node_file);
  const std::string ele_bytes = read_file_bytes(ele_file);
  MeshFileBuilder builder(node_file.string(), ele_file.string(), "tetrahedron");
  FileCursor node_cursor(node_bytes, node_file.string());
  node_cursor.set_comment_character('#');
  read_tetgen_nodes(node_cursor, builder);
  FileCursor ele_cursor(ele_bytes, ele_file.string());
  ele_cursor.set_comment_character('#');
  read_tetgen_tets(ele_cursor, builder);
  return builder.finish("tetgen");
}

}  // namespace softcut::scenes::detail
