// Medit ASCII .mesh: content (vertices, tetrahedra and their references, skipped keywords and
// cells, re-orientation) and every kind of bad file.

#include <gtest/gtest.h>

#include <string>
#include <string_view>

#include "scratch_folder.h"
#include "softcut/scenes/mesh_reader.h"

namespace softcut::scenes {
namespace {

using testing::ScratchFolder;
using testing::expect_input_error;

constexpr const char* kHeader = "MeshVersionFormatted 2\nDimension 3\n";
constexpr const char* kVertices =
    "Vertices\n5\n0 0 0 1\n1 0 0 1\n0 1 0 1\n0 0 1 1\n1 1 1 2\n";
constexpr const char* kTetrahedra = "Tetrahedra\n2\n1 2 3 4 7\n2 3 4 5 8\n";

// Two positively oriented tets with references 7 and 8, a boundary triangle, and keywords that
// carry no cells.
std::string two_tets() {
  return std::string("# written by hand\n") + kHeader + kVertices +
         "Corners\n2\n1 5\n"
         "RequiredVertices 1 3\n"
         "Triangles\n1\n1 2 3 10\n"
         "Ridges\n0\n" +
         kTetrahedra + "End\n";
}

TEST(MeditReader, VerticesTetrahedraAndReferences) {
  ScratchFolder folder;
  const MeshFileData data = read_mesh(folder.write("two.mesh", two_tets()));
  ASSERT_EQ(data.mesh.num_nodes(), 5u);
  ASSERT_EQ(data.mesh.num_tets(), 2u);
  EXPECT_EQ(data.mesh.rest_position(1), fem::Vec3(1, 0, 0));
  EXPECT_EQ(data.mesh.rest_position(4), fem::Vec3(1, 1, 1));
  EXPECT_EQ(data.mesh.tet(0), (fem::TetNodes{0, 1, 2, 3}));
  EXPECT_EQ(data.mesh.tet(1), (fem::TetNodes{1, 2, 3, 4}));
  EXPECT_EQ(data.tet_physical_tag, (std::vector<int>{7, 8}));
  EXPECT_EQ(data.skipped_cells, 1u);  // the triangle
  EXPECT_EQ(data.reoriented_tets, 0u);
  EXPECT_EQ(data.format, "medit");
  EXPECT_TRUE(data.mesh.validate().empty());
}

TEST(MeditReader, KeywordsAreCaseInsensitiveAndOtherCellsAreCounted) {
  ScratchFolder folder;
  const std::string text = std::string("meshversionformatted 1 dimension 3\n") + kVertices +
                           "EDGES 2 1 2 0 2 3 0\n"
                           "Quadrilaterals 1 1 2 5 3 0\n"
                           "Hexahedra 1 1 2 3 4 5 1 2 3 0\n"
                           "tetrahedra 2 1 2 3 4 0 2 3 4 5 0\n"
                           "Normals 1 0 0 1\n"
                           "NormalAtVertices 1 1 1\n";  // no End: the end of the file will do
  const MeshFileData data = read_mesh(folder.write("mixed.mesh", text));
  EXPECT_EQ(data.mesh.num_tets(), 2u);
  EXPECT_EQ(data.skipped_cells, 4u);
  EXPECT_EQ(data.tet_physical_tag, (std::vector<int>{0, 0}));
}

TEST(MeditReader, NegativeTetsAreReorientedAndCounted) {
  ScratchFolder folder;
  const std::string text = std::string(kHeader) + kVertices + "Tetrahedra 2\n1 2 4 3 0\n2 3 4 5 0\nEnd\n";
  const MeshFileData data = read_mesh(folder.write("neg.mesh", text));
  EXPECT_EQ(data.reoriented_tets, 1u);
  EXPECT_EQ(data.mesh.tet(0), (fem::TetNodes{0, 1, 2, 3}));
  EXPECT_TRUE(data.mesh.validate().empty());
}

TEST(MeditReader, TruncatedAnywhereIsOneInputError) {
  ScratchFolder folder;
  const std::string whole = two_tets();
  // Without "End" a file may stop after its last record, so every prefix that ends before the
  // last tetrahedron's reference starts is checked.
  const std::size_t last_number = whole.rfind(" 8") + 1;
  for (std::size_t length = 0; length < last_number; ++length) {
    const auto file = folder.write("cut.mesh", std::string_view(whole).substr(0, length));
    EXPECT_THROW(read_mesh(file), InputError) << "prefix of " << length << " bytes";
  }
}

TEST(MeditReader, BadFilesNameTheLine) {
  ScratchFolder folder;
  const auto bad = [&](const std::string& text, std::initializer_list<std::string_view> parts) {
    expect_input_error([&] { read_mesh(folder.write("bad.mesh", text)); }, parts);
  };
  const std::string head = kHeader;
  const std::string vertices = kVertices;
  bad("", {"bad.mesh", "no tetrahedra"});
  bad("Dimension 3\n", {"bad.mesh:line 1", "must start with MeshVersionFormatted"});
  bad("MeshVersionFormatted 7\n", {"bad.mesh:line 1", "unknown Medit mesh version 7"});
  bad("MeshVersionFormatted two\n", {"bad.mesh:line 1", "mesh version", "'two'"});
  bad("MeshVersionFormatted 2\nDimension 2\n", {"bad.mesh:line 2", "dimension 2 is not 3"});
  bad(head + "Vertixes 5\n", {"bad.mesh:line 3", "unknown Medit keyword", "'Vertixes'"});
  bad(head + "Vertices -5\n", {"bad.mesh:line 3", "negative"});
  bad(head + "Vertices 100000000000\n0 0 0 0\n", {"bad.mesh:line 3", "more than the remaining"});
  bad(head + "Vertices\n2\n0.25 0.25 0.25 1\n", {"bad.mesh", "unexpected end of file", "vertex x"});
  bad(head + "Vertices\n6\n0 0 0 1\n1 0 0 1\n0 1 0 1\n0 0 1 1\n1 1 1 2\n" + kTetrahedra,
      {"bad.mesh:line 10", "vertex x coordinate", "'Tetrahedra'"});
  bad(head + "Vertices\n4\n0 0 0 1\n1 0 0 1\n0 1 0 1\n0 0 1 1\n1 1 1 2\n" + kTetrahedra,
      {"bad.mesh:line 9", "expected a keyword", "'1'", "smaller than its records"});
  bad(head + "Vertices\n5\n0 0 0 1\n1 0 0 1\n0 one 0 1\n0 0 1 1\n1 1 1 2\n" + kTetrahedra,
      {"bad.mesh:line 7", "vertex y coordinate", "'one'"});
  bad(head + "Vertices\n5\n0 0 0 1\n1 0 0 1\n0 1 0 1\nnan 0 1 1\n1 1 1 2\n" + kTetrahedra,
      {"bad.mesh:line 8", "node 4", "non-finite"});
  bad(head + "Vertices\n5\n0 0 0 1\n1 0 0 1\n0 1 0 1\n0 0 1 1\n1 -inf 1 2\n" + kTetrahedra,
      {"bad.mesh:line 9", "node 5", "non-finite"});
  bad(head + "Vertices\n5\n0 0 0 1\n1 0 0 1\n0 1 0 1\n0 0 1 1\n1 1 1 x\n",
      {"bad.mesh:line 9", "vertex reference", "'x'"});
  bad(head + vertices + "Tetrahedra\n2\n1 2 3 4 7\n2 3 4 6 8\n",
      {"bad.mesh:line 13", "tetrahedron 2", "node 6", "not defined"});
  bad(head + vertices + "Tetrahedra\n2\n0 1 2 3 7\n2 3 4 5 8\n",
      {"bad.mesh:line 12", "tetrahedron 1", "node 0", "not defined"});
  bad(head + vertices + "Tetrahedra\n2\n1 2 3 4 7\n2 3 4 4 8\n",
      {"bad.mesh:line 13", "tetrahedron 2", "uses node 4 twice"});
  bad(head + vertices + "Tetrahedra\n2\n1 2 3 4 7\n4 3 2 1 8\n",
      {"bad.mesh:line 13", "tetrahedron 2", "same nodes as tetrahedron 1 (line 12)"});
  bad(head + vertices + "Tetrahedra\n2\n1 2 3 4 7\n2 3 4 5 x\n",
      {"bad.mesh:line 13", "tetrahedron reference", "'x'"});
  bad(head + vertices + "Tetrahedra\n2\n1 2 3 4 7\n2 3 4 5 1.5\n",
      {"bad.mesh:line 13", "tetrahedron reference", "'1.5'"});
  bad(head + vertices + "Tetrahedra\n2\n1 2 3 4 7\n2 3 4 5 99999999999\n",
      {"bad.mesh:line 13", "out of range"});
  bad(head + vertices + "Triangles\n2\n1 2 3 0\n", {"bad.mesh:line 11", "number of cells"});
  bad(head + vertices + "Triangles\n1\n1 2 3 0\n", {"bad.mesh", "no tetrahedra", "1 other cells"});
  bad(head + vertices + "TetrahedraP2\n1\n1 2 3 4 5 1 2 3 4 5 0\n", {"bad.mesh:line 10", "second-order"});
  bad(head + "Vertices\n5\n0 0 0 1\n1 0 0 1\n0 1 0 1\n0 0 1 1\n1 1 0 2\n" +
          "Tetrahedra\n2\n1 2 3 4 7\n1 2 3 5 8\n",
      {"bad.mesh:line 13", "tetrahedron 2", "zero volume"});
  bad(std::string("MeshVersionFormatted 2\n\x01\x02\xfe\xff\x00garbage", 30),
      {"bad.mesh:line 2", "unknown Medit keyword"});
}

}  // namespace
}  // namespace softcut::scenes
