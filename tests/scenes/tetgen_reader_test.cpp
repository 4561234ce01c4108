// TetGen .node/.ele: content (0- and 1-based numbering, either file named, attributes, boundary
// markers, region attributes as physical tags, re-orientation) and every kind of bad file pair.

#include <gtest/gtest.h>

#include <string>
#include <string_view>

#include "scratch_folder.h"
#include "softcut/scenes/mesh_reader.h"

namespace softcut::scenes {
namespace {

using testing::ScratchFolder;
using testing::expect_input_error;

// Two positively oriented tets sharing face (1, 2, 3), points numbered from `first`.
std::string two_tet_nodes(int first) {
  std::string text = "# five points\n5 3 0 0\n";
  const char* coordinates[] = {"0 0 0", "1 0 0", "0 1 0", "0 0 1", "1 1 1"};
  for (int i = 0; i < 5; ++i) text += std::to_string(first + i) + " " + coordinates[i] + "\n";
  return text;
}

std::string two_tet_elements(int first) {
  const auto n = [&](int local) { return std::to_string(first + local); };
  return "2 4 0\n"
         "1 " + n(0) + " " + n(1) + " " + n(2) + " " + n(3) + "\n"
         "2 " + n(1) + " " + n(2) + " " + n(3) + " " + n(4) + "  # second tet\n";
}

void expect_two_tets(const MeshFileData& data) {
  ASSERT_EQ(data.mesh.num_nodes(), 5u);
  ASSERT_EQ(data.mesh.num_tets(), 2u);
  EXPECT_EQ(data.mesh.rest_position(0), fem::Vec3(0, 0, 0));
  EXPECT_EQ(data.mesh.rest_position(4), fem::Vec3(1, 1, 1));
  EXPECT_EQ(data.mesh.tet(0), (fem::TetNodes{0, 1, 2, 3}));
  EXPECT_EQ(data.mesh.tet(1), (fem::TetNodes{1, 2, 3, 4}));
  EXPECT_TRUE(data.mesh.validate().empty());
  EXPECT_EQ(data.format, "tetgen");
  EXPECT_EQ(data.skipped_cells, 0u);
  EXPECT_EQ(data.reoriented_tets, 0u);
}

TEST(TetgenReader, OneBasedReadFromEitherFile) {
  ScratchFolder folder;
  const auto node = folder.write("box.node", two_tet_nodes(1));
  const auto ele = folder.write("box.ele", two_tet_elements(1));
  expect_two_tets(read_mesh(node));
  const MeshFileData data = read_mesh(ele);
  expect_two_tets(data);
  EXPECT_EQ(data.tet_physical_tag, (std::vector<int>{0, 0}));
  EXPECT_TRUE(data.physical_groups.empty());
}

TEST(TetgenReader, ZeroBased) {
  ScratchFolder folder;
  folder.write("box.node", two_tet_nodes(0));
  expect_two_tets(read_mesh(folder.write("box.ele", two_tet_elements(0))));
}

TEST(TetgenReader, AttributesBoundaryMarkersAndRegionTags) {
  ScratchFolder folder;
  folder.write("m.node",
               "5 3 2 1\n"
               "0 0 0 0  0.5 7 1\n"
               "1 1 0 0  0.5 7 1\n"
               "2 0 1 0  0.5 7 0\n"
               "3 0 0 1  0.5 7 1\n"
               "4 1 1 1  0.5 7 -1\n");
  // Region attribute first: an integral one is the physical tag, a fractional one gives 0.
  const MeshFileData data = read_mesh(folder.write("m.ele",
                                                   "2 4 2\n"
                                                   "0 0 1 2 3 4 9.5\n"
                                                   "1 1 2 3 4 2.5 9\n"));
  ASSERT_EQ(data.mesh.num_tets(), 2u);
  EXPECT_EQ(data.mesh.tet(1), (fem::TetNodes{1, 2, 3, 4}));
  EXPECT_EQ(data.tet_physical_tag, (std::vector<int>{4, 0}));
  EXPECT_TRUE(data.mesh.validate().empty());
}

TEST(TetgenReader, NegativeTetsAreReorientedAndCounted) {
  ScratchFolder folder;
  folder.write("neg.node", two_tet_nodes(1));
  // The first tet lists (p0, p1, p3, p2): negative; the reader swaps its last two nodes.
  const MeshFileData data = read_mesh(folder.write("neg.ele", "2 4 0\n1 1 2 4 3\n2 2 3 4 5\n"));
  EXPECT_EQ(data.reoriented_tets, 1u);
  EXPECT_EQ(data.mesh.tet(0), (fem::TetNodes{0, 1, 2, 3}));
  EXPECT_TRUE(data.mesh.validate().empty());
}

TEST(TetgenReader, MissingSiblingFile) {
  ScratchFolder folder;
  const auto ele = folder.write("alone.ele", two_tet_elements(1));
  expect_input_error([&] { read_mesh(ele); }, {"alone.ele", "alone.node", "does not exist"});
  const auto node = folder.write("other.node", two_tet_nodes(1));
  expect_input_error([&] { read_mesh(node); }, {"other.node", "other.ele", "does not exist"});
}

TEST(TetgenReader, TruncatedAnywhereIsOneInputError) {
  ScratchFolder folder;
  const std::string nodes = two_tet_nodes(1), elements = two_tet_elements(1);
  // Text has no end marker: a prefix ending inside the last number is still a valid file, so
  // every prefix that ends before the last number of the file starts is checked.
  for (std::size_t length = 0; length < nodes.rfind(' ') + 1; ++length) {
    folder.write("cut.node", std::string_view(nodes).substr(0, length));
    folder.write("cut.ele", elements);
    EXPECT_THROW(read_mesh(folder.path() / "cut.ele"), InputError) << ".node of " << length;
  }
  const std::size_t last_number = elements.rfind(" 5") + 1;
  for (std::size_t length = 0; length < last_number; ++length) {
    folder.write("cut.node", nodes);
    folder.write("cut.ele", std::string_view(elements).substr(0, length));
    EXPECT_THROW(read_mesh(folder.path() / "cut.node"), InputError) << ".ele of " << length;
  }
}

// Five point records, for headers under test.
constexpr const char* kBody = "1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n5 1 1 1\n";

TEST(TetgenReader, BadNodeFilesNameTheFileAndLine) {
  ScratchFolder folder;
  const auto bad = [&](const std::string& node_text, std::initializer_list<std::string_view> parts) {
    folder.write("bad.ele", two_tet_elements(1));
    const auto node = folder.write("bad.node", node_text);
    expect_input_error([&] { read_mesh(node); }, parts);
  };
  bad("", {"bad.node", "unexpected end of file", "number of points"});
  bad("   \n# only a comment\n", {"bad.node", "unexpected end of file"});
  bad("0 3 0 0\n", {"bad.node:line 1", "no points"});
  bad(std::string("5 2 0 0\n") + kBody, {"bad.node:line 1", "dimension 2 is not 3"});
  bad(std::string("5 3 0 2\n") + kBody, {"bad.node:line 1", "boundary markers 2 is not 0 or 1"});
  bad("-5 3 0 0\n", {"bad.node:line 1", "negative"});
  bad("five 3 0 0\n", {"bad.node:line 1", "number of points", "'five'"});
  bad("1000000000000 3 0 0\n1 0 0 0\n", {"bad.node:line 1", "more than the remaining"});
  // (Coordinates written long enough that the count check lets the file through.)
  bad("5 3 0 0\n1 0.0 0.0 0.0\n2 1.0 0.0 0.0\n3 0.0 1.0 0.0\n4 0.0 0.0 1.0\n",
      {"bad.node", "unexpected end of file", "point number"});
  bad("4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n5 1 1 1\n",
      {"bad.node:line 6", "more points than the declared 4"});
  bad("5 3 0 0\n2 0 0 0\n3 1 0 0\n4 0 1 0\n5 0 0 1\n6 1 1 1\n",
      {"bad.node:line 2", "first point number must be 0 or 1"});
  bad("5 3 0 0\n1 0 0 0\n2 1 0 0\n4 0 1 0\n5 0 0 1\n6 1 1 1\n",
      {"bad.node:line 4", "consecutive", "expected 3, found 4"});
  bad("5 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 x 0\n4 0 0 1\n5 1 1 1\n",
      {"bad.node:line 4", "y coordinate", "'x'"});
  bad("5 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 nan 0 1\n5 1 1 1\n",
      {"bad.node:line 5", "node 4", "non-finite"});
  bad("5 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n5 1 inf 1\n",
      {"bad.node:line 6", "node 5", "non-finite"});
  bad("5 3 0 0\n1 0 0 0\n2 1e999 0 0\n3 0 1 0\n4 0 0 1\n5 1 1 1\n",
      {"bad.node:line 3", "non-finite"});
  bad("5 3 1 0\n1 0 0 0 a\n2 1 0 0 0\n3 0 1 0 0\n4 0 0 1 0\n5 1 1 1 0\n",
      {"bad.node:line 2", "point attribute", "'a'"});
  bad("5 3 0 1\n1 0 0 0 0.5\n2 1 0 0 1\n3 0 1 0 1\n4 0 0 1 1\n5 1 1 1 1\n",
      {"bad.node:line 2", "boundary marker", "'0.5'"});
  bad(std::string("5 3 0 0\n1 0 0 0\n2 \x01\xff\x7f\x80 0 0\n3 0 1 0\n4 0 0 1\n5 1 1 1\n"), {"bad.node:line 3", "'\?\?\?\?'"});
}

TEST(TetgenReader, BadElementFilesNameTheFileAndLine) {
  ScratchFolder folder;
  const auto bad = [&](const std::string& ele_text, std::initializer_list<std::string_view> parts) {
    folder.write("bad.node", two_tet_nodes(1));
    const auto ele = folder.write("bad.ele", ele_text);
    expect_input_error([&] { read_mesh(ele); }, parts);
  };
  bad("", {"bad.ele", "unexpected end of file", "number of tetrahedra"});
  bad("0 4 0\n", {"bad.ele", "no tetrahedra"});
  bad("2 10 0\n1 1 2 3 4\n2 2 3 4 5\n", {"bad.ele:line 1", "second-order"});
  bad("2 3 0\n1 1 2 3 4\n2 2 3 4 5\n", {"bad.ele:line 1", "nodes per tetrahedron 3 is not 4"});
  bad("999999999 4 0\n1 1 2 3 4\n", {"bad.ele:line 1", "more than the remaining"});
  bad("2 4 0\n1 1 2 3 4  # the second is missing\n",
      {"bad.ele", "unexpected end of file", "tetrahedron number"});
  bad("1 4 0\n1 1 2 3 4\n2 2 3 4 5\n", {"bad.ele:line 3", "more tetrahedra than the declared 1"});
  bad("2 4 0\n1 1 2 3 4\n2 2 3 four 5\n", {"bad.ele:line 3", "node number", "'four'"});
  bad("2 4 0\n1 1 2 3 4\n2 2 3 4 2.5\n", {"bad.ele:line 3", "node number", "'2.5'"});
  bad("2 4 0\n1 1 2 3 4\n2 2 3 4 6\n", {"bad.ele:line 3", "tetrahedron 2", "node 6", "not defined"});
  bad("2 4 0\n1 0 1 2 3\n2 2 3 4 5\n", {"bad.ele:line 2", "tetrahedron 1", "node 0", "not defined"});
  bad("2 4 0\n1 1 2 3 4\n2 2 3 3 5\n", {"bad.ele:line 3", "tetrahedron 2", "uses node 3 twice"});
  bad("2 4 0\n1 1 2 3 4\n2 2 3 4 99999999999999999999\n", {"bad.ele:line 3", "out of range"});
  bad("2 4 1\n1 1 2 3 4 1\n2 2 3 4 5\n", {"bad.ele", "unexpected end of file", "attribute"});
  bad("2 4 0\n1 1 2 3 4\n2 4 3 2 1\n", {"bad.ele:line 3", "tetrahedron 2", "same nodes as",
                                        "tetrahedron 1 (line 2)"});
  bad(std::string("\x7f" "ELF\x02\x01\x01\0\0\0", 10), {"bad.ele:line 1", "number of tetrahedra"});
}

TEST(TetgenReader, ZeroVolumeTetIsAnError) {
  ScratchFolder folder;
  // Point 5 lies in the plane of points 1, 2, 3.
  folder.write("flat.node", "5 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n5 1 1 0\n");
  expect_input_error(
      [&] { read_mesh(folder.write("flat.ele", "2 4 0\n1 1 2 3 4\n2 1 2 3 5\n")); },
      {"flat.ele:line 3", "tetrahedron 2", "zero volume"});
}

TEST(TetgenReader, TetsThatDoNotFitTogetherAreAnError) {
  ScratchFolder folder;
  // Three tets on face (2, 3, 4): points 1 and 6 lie on the same side of it, so two of the tets
  // overlap. Each tet alone is fine; TetMesh::validate() sees the face in three tets.
  folder.write("three.node",
               "6 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n5 1 1 1\n6 -1 -1 -1\n");
  expect_input_error(
      [&] {
        read_mesh(folder.write("three.ele", "3 4 0\n1 1 2 3 4\n2 2 3 4 5\n3 2 3 4 6\n"));
      },
      {"three.ele:line 2", "tetrahedron 1", "invalid mesh", "overfull"});
}

}  // namespace
}  // namespace softcut::scenes
