#include "gmsh_format.h"

#include <array>
#include <string>

#include "mesh_format_readers.h"

namespace softcut::scenes::detail {
namespace {

using Kind = GmshElementType::Kind;

struct TableEntry {
  int type;
  GmshElementType element;
};

// gmsh element types 1-31 and the largest ones in use (manual, "MSH file format", element types).
constexpr std::array kGmshElementTypes{
    TableEntry{1, {2, 1, Kind::other}},    TableEntry{2, {3, 2, Kind::other}},
    TableEntry{3, {4, 2, Kind::other}},    TableEntry{4, {4, 3, Kind::linear_tet}},
    TableEntry{5, {8, 3, Kind::other}},    TableEntry{6, {6, 3, Kind::other}},
    TableEntry{7, {5, 3, Kind::other}},    TableEntry{8, {3, 1, Kind::other}},
    TableEntry{9, {6, 2, Kind::other}},    TableEntry{10, {9, 2, Kind::other}},
    TableEntry{11, {10, 3, Kind::higher_order_tet}}, TableEntry{12, {27, 3, Kind::other}},
    TableEntry{13, {18, 3, Kind::other}},  TableEntry{14, {14, 3, Kind::other}},
    TableEntry{15, {1, 0, Kind::other}},   TableEntry{16, {8, 2, Kind::other}},
    TableEntry{17, {20, 3, Kind::other}},  TableEntry{18, {15, 3, Kind::other}},
    TableEntry{19, {13, 3, Kind::other}},  TableEntry{20, {9, 2, Kind::other}},
    TableEntry{21, {10, 2, Kind::other}},  TableEntry{22, {12, 2, Kind::other}},
    TableEntry{23, {15, 2, Kind::other}},  TableEntry{24, {15, 2, Kind::other}},
    TableEntry{25, {21, 2, Kind::other}},  TableEntry{26, {4, 1, Kind::other}},
    TableEntry{27, {5, 1, Kind::other}},   TableEntry{28, {6, 1, Kind::other}},
    TableEntry{29, {20, 3, Kind::higher_order_tet}}, TableEntry{30, {35, 3, Kind::higher_order_tet}},
    TableEntry{31, {56, 3, Kind::higher_order_tet}}, TableEntry{92, {64, 3, Kind::other}},
    TableEntry{93, {125, 3, Kind::other}},
};

}  // namespace

GmshElementType gmsh_element_type(int type, const FileCursor& cursor) {
  for (const TableEntry& entry : kGmshElementTypes)
    if (entry.type == type) return entry.element;
  cursor.fail("unknown gmsh element type " + std::to_string(type));
}

void refuse_higher_order_tet(int type, const FileCursor& cursor, const FileLocation& where) {
  cursor.fail_at(where, "second-order tetrahedra (gmsh element type " + std::to_string(type) +
              ") are not supported; export linear tets (type 4)");
}

void read_gmsh_physical_names(FileCursor& cursor, MeshFileBuilder& builder) {
  // The smallest record is `0 1 ""` and a line break: 7 bytes.
  const std::uint64_t count = cursor.next_count("number of physical names", 7);
  for (std::uint64_t i = 0; i < count; ++i) {
    const int dimension = cursor.next_int("physical group dimension");
    if (dimension < 0 || dimension > 3)
      cursor.fail("physical group dimension " + std::to_string(dimension) + " is not 0..3");
    const int tag = cursor.next_int("physical group tag");
    std::string_view name = cursor.rest_of_line();
    while (!name.empty() && (name.front() == ' ' || name.front() == '\t')) name.remove_prefix(1);
    while (!name.empty() && (name.back() == ' ' || name.back() == '\t')) name.remove_suffix(1);
    if (name.size() < 2 || name.front() != '"' || name.back() != '"')
      cursor.fail("expected a quoted physical group name, found " + quoted(name));
    builder.name_group(dimension, tag, std::string(name.substr(1, name.size() - 2)));
  }
  cursor.expect_token("$EndPhysicalNames");
}

void skip_gmsh_section(FileCursor& cursor, std::string_view section) {
  const FileLocation start = cursor.location();
  const std::string end_marker = "$End" + std::string(section.substr(1));
  if (!cursor.skip_past(end_marker))
    cursor.fail_at(start, "section " + std::string(section) + " is not closed by " + end_marker);
}

MeshFileData read_gmsh(std::string_view bytes, const std::string& source) {
  FileCursor cursor(bytes, source);
  const std::string_view first = cursor.peek_token();
  if (first == "$NOD" || first == "$NOE") return read_gmsh1(cursor);
  cursor.expect_token("$MeshFormat");
  const std::string_view version = cursor.next_token("gmsh format version");
  const int file_type = cursor.next_int("gmsh file type (0 = ASCII, 1 = binary)");
  if (file_type != 0 && file_type != 1)
    cursor.fail("gmsh file type " + std::to_string(file_type) + " is neither 0 (ASCII) nor 1 (binary)");
  const bool binary = file_type == 1;
  const int data_size = cursor.next_int("gmsh data size");
  const bool version_2 = version == "2" || version == "2.0" || version == "2.1" || version == "2.2";
  if (!version_2 && version != "4.1") {
    if (version == "4" || version == "4.0")
      cursor.fail("gmsh format 4.0 is not supported; re-save the mesh as 4.1 or 2.2");
    cursor.fail("unsupported gmsh format version " + quoted(version) + " (supported: 1, 2.x, 4.1)");
  }
  if (binary) {
    // Doubles (version 2) and size_t (version 4.1) must both be 8 bytes.
    if (data_size != 8)
      cursor.fail("gmsh binary data size " + std::to_string(data_size) + " is not 8");
    cursor.skip_line_break();
    cursor.report_byte_offsets();
    const auto one = cursor.read_binary<std::int32_t>("endianness check (int 1)");
    if (one == 0x01000000)
      cursor.fail("big-endian gmsh binary files are not supported");
    if (one != 1)
      cursor.fail("endianness check failed: expected int 1, found " + std::to_string(one));
  }
  cursor.expect_token("$EndMeshFormat");
  return version_2 ? read_gmsh2(cursor, binary) : read_gmsh4(cursor, binary);
}

void read_other_gmsh_section(FileCursor& cursor, std::string_view section, MeshFileBuilder& builder) {
  if (section == "$PhysicalNames") {
    read_gmsh_physical_names(cursor, builder);
  } else if (section == "$MeshFormat") {
    cursor.fail("second $MeshFormat section");
  } else if (section.size() > 1 && section[0] == '$' && section.substr(0, 4) != "$End") {
    skip_gmsh_section(cursor, section);
  } else {
    cursor.fail("expected a section name such as $Nodes, found " + quoted(section));
  }
}

}  // namespace softcut::scenes::detail
