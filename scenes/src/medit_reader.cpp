// Medit ASCII .mesh files (the "INRIA mesh" format of Medit and libMeshb): keywords followed by
// a count and records, e.g.
//   MeshVersionFormatted 2  Dimension 3
//   Vertices <n>    then n lines "x y z ref"
//   Tetrahedra <n>  then n lines "v1 v2 v3 v4 ref" (1-based vertex numbers)
//   End
// Cell keywords other than Tetrahedra are skipped and counted; the other keywords of the format
// that carry no cells (Corners, Ridges, Normals, ...) are skipped with the numbers that follow
// them. A word that is no Medit keyword is an error: skipping it would also skip the records of a
// misspelt or truncated "Tetrahedra". '#' starts a comment.

#include <algorithm>
#include <array>
#include <cctype>
#include <string>
#include <iterator>
#include <string_view>

#include "file_cursor.h"
#include "mesh_file_builder.h"
#include "mesh_format_readers.h"

namespace softcut::scenes::detail {
namespace {

bool same_keyword(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

bool looks_numeric(std::string_view token) {
  if (token.empty()) return false;
  const char c = token.front();
  return std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '+' || c == '.';
}

struct SkippedCellKeyword {
  std::string_view name;
  int integers_per_record;  // vertex numbers and the reference
};

// Cells that are not linear tets, with their record sizes so their counts can be checked.
constexpr std::array kSkippedCellKeywords{
    SkippedCellKeyword{"Edges", 3},
    SkippedCellKeyword{"Triangles", 4},      SkippedCellKeyword{"Quadrilaterals", 5},
    SkippedCellKeyword{"Prisms", 7},         SkippedCellKeyword{"Pyramids", 6},
    SkippedCellKeyword{"Hexahedra", 9},
    SkippedCellKeyword{"EdgesP2", 4},        SkippedCellKeyword{"TrianglesP2", 7},
    SkippedCellKeyword{"QuadrilateralsQ2", 10},
};

// Keywords of the format (libMeshb's list) that carry no cells: each is followed by numbers only
// (a count and its records), which are skipped.
constexpr std::string_view kSkippedDataKeywords[] = {
    "Corners", "Ridges", "RequiredVertices", "RequiredEdges", "RequiredTriangles",
    "RequiredQuadrilaterals", "RequiredTetrahedra", "RequiredHexahedra", "Normals", "Tangents",
    "NormalAtVertices", "NormalAtTriangleVertices", "NormalAtQuadrilateralVertices",
    "TangentAtVertices", "TangentAtEdges", "TangentAtEdgeVertices", "AngleOfCornerBound",
    "BoundingBox", "VerticesOnGeometricVertices", "VerticesOnGeometricEdges",
    "VerticesOnGeometricTriangles", "EdgesOnGeometricEdges", "TrianglesOnGeometricTriangles",
    "SubDomainFromMesh", "SubDomainFromGeom", "Iterations", "Time", "Crack", "Fault_NearTri",
    "Fault_Inter",
};

void read_vertices(FileCursor& cursor, MeshFileBuilder& builder, std::int64_t& vertices_read) {
  // Smallest record: "0 0 0 0" and a line break.
  const std::uint64_t count = cursor.next_count("number of vertices", 8);
  builder.reserve_nodes(count);
  for (std::uint64_t i = 0; i < count; ++i) {
    fem::Vec3 position;
    position.x() = cursor.next_double("vertex x coordinate");
    const FileLocation where = cursor.location();
    position.y() = cursor.next_double("vertex y coordinate");
    position.z() = cursor.next_double("vertex z coordinate");
    cursor.next_int64("vertex reference");
    builder.add_node(++vertices_read, position, where);
  }
}

void read_tetrahedra(FileCursor& cursor, MeshFileBuilder& builder, std::int64_t& tets_read) {
  // Smallest record: "1 2 3 4 0" and a line break.
  const std::uint64_t count = cursor.next_count("number of tetrahedra", 10);
  builder.reserve_tets(count);
  for (std::uint64_t i = 0; i < count; ++i) {
    std::array<std::int64_t, 4> nodes{};
    nodes[0] = cursor.next_int64("tetrahedron vertex number");
    const FileLocation where = cursor.location();
    for (std::size_t k = 1; k < 4; ++k) nodes[k] = cursor.next_int64("tetrahedron vertex number");
    const int reference = cursor.next_int("tetrahedron reference");
    builder.add_tet(++tets_read, nodes, reference, where);
  }
}

}  // namespace

MeshFileData read_medit(std::string_view bytes, const std::string& source) {
  FileCursor cursor(bytes, source);
  cursor.set_comment_character('#');
  MeshFileBuilder builder(source, source, "tetrahedron");
  std::int64_t vertices_read = 0, tets_read = 0;
  bool have_version = false;
  while (!cursor.at_end()) {
    const std::string_view keyword = cursor.next_token("a keyword");
    if (looks_numeric(keyword))
      cursor.fail("expected a keyword such as Vertices, found the number " + quoted(keyword) +
                  " (a count smaller than its records?)");
    if (!have_version && !same_keyword(keyword, "MeshVersionFormatted"))
      cursor.fail("a Medit mesh must start with MeshVersionFormatted, found " + quoted(keyword));
    if (same_keyword(keyword, "MeshVersionFormatted")) {
      const int version = cursor.next_int("mesh version");
      if (version < 1 || version > 4)
        cursor.fail("unknown Medit mesh version " + std::to_string(version));
      have_version = true;
    } else if (same_keyword(keyword, "Dimension")) {
      const int dimension = cursor.next_int("dimension");
      if (dimension != 3) cursor.fail("dimension " + std::to_string(dimension) + " is not 3");
    } else if (same_keyword(keyword, "Vertices")) {
      read_vertices(cursor, builder, vertices_read);
    } else if (same_keyword(keyword, "Tetrahedra")) {
      read_tetrahedra(cursor, builder, tets_read);
    } else if (same_keyword(keyword, "TetrahedraP2")) {
      cursor.fail("second-order tetrahedra (TetrahedraP2) are not supported");
    } else if (same_keyword(keyword, "End")) {
      break;
    } else {
      const auto cell = std::find_if(
          kSkippedCellKeywords.begin(), kSkippedCellKeywords.end(),
          [&](const SkippedCellKeyword& known) { return same_keyword(keyword, known.name); });
      if (cell != kSkippedCellKeywords.end()) {
        const auto per_record = static_cast<std::uint64_t>(cell->integers_per_record);
        const std::uint64_t count = cursor.next_count("number of cells", 2 * per_record);
        for (std::uint64_t i = 0; i < count * per_record; ++i) cursor.next_int64("cell vertex number");
        builder.count_skipped_cells(count);
      } else if (std::any_of(std::begin(kSkippedDataKeywords), std::end(kSkippedDataKeywords),
                             [&](std::string_view known) { return same_keyword(keyword, known); })) {
        while (looks_numeric(cursor.peek_token())) cursor.next_token("a number");
      } else {
        cursor.fail("unknown Medit keyword " + quoted(keyword));
      }
    }
  }
  return builder.finish("medit");
}

}  // namespace softcut::scenes::detail
