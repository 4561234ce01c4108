// gmsh .msh versions 1, 2.2 (ASCII, binary) and 4.1 (ASCII, binary): content, physical groups,
// counting of skipped and re-oriented cells, and every kind of bad file.

#include <gtest/gtest.h>

#include <bit>
#include <limits>
#include <string>

#include "scratch_folder.h"
#include "softcut/scenes/mesh_reader.h"

namespace softcut::scenes {
namespace {

using testing::BinaryBytes;
using testing::ScratchFolder;
using testing::expect_input_error;

static_assert(std::endian::native == std::endian::little,
              "the binary test files are built in native byte order");

// Two positively oriented tets sharing face (2, 3, 4), nodes numbered 1..5 in the file.
constexpr const char* kTwoTetNodes22 =
    "$Nodes\n5\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n5 1 1 1\n$EndNodes\n";

// 2.2: two tets in physical volume 7 and a boundary triangle in physical surface 3.
std::string two_tets_22() {
  return std::string("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n"
                     "$PhysicalNames\n2\n2 3 \"skin\"\n3 7 \"liver tissue\"\n$EndPhysicalNames\n") +
         kTwoTetNodes22 +
         "$Elements\n3\n"
         "1 2 2 3 11 1 2 3\n"
         "2 4 2 7 12 1 2 3 4\n"
         "3 4 2 7 12 2 3 4 5\n"
         "$EndElements\n";
}

void expect_two_tets(const MeshFileData& data) {
  ASSERT_EQ(data.mesh.num_nodes(), 5u);
  ASSERT_EQ(data.mesh.num_tets(), 2u);
  EXPECT_EQ(data.mesh.rest_position(4), fem::Vec3(1, 1, 1));
  EXPECT_EQ(data.mesh.tet(0), (fem::TetNodes{0, 1, 2, 3}));
  EXPECT_EQ(data.mesh.tet(1), (fem::TetNodes{1, 2, 3, 4}));
  EXPECT_TRUE(data.mesh.validate().empty());
  EXPECT_EQ(data.reoriented_tets, 0u);
}

TEST(GmshReader, Version22AsciiWithPhysicalGroups) {
  ScratchFolder folder;
  const MeshFileData data = read_mesh(folder.write("two.msh", two_tets_22()));
  expect_two_tets(data);
  EXPECT_EQ(data.format, "gmsh 2.2 ascii");
  EXPECT_EQ(data.skipped_cells, 1u);
  EXPECT_EQ(data.tet_physical_tag, (std::vector<int>{7, 7}));
  ASSERT_EQ(data.physical_groups.size(), 2u);
  EXPECT_EQ(data.physical_groups[0].dimension, 2);
  EXPECT_EQ(data.physical_groups[0].tag, 3);
  EXPECT_EQ(data.physical_groups[0].name, "skin");
  EXPECT_EQ(data.physical_groups[0].nodes, (std::vector<fem::NodeId>{0, 1, 2}));
  EXPECT_EQ(data.physical_groups[1].dimension, 3);
  EXPECT_EQ(data.physical_groups[1].name, "liver tissue");
  EXPECT_EQ(data.physical_groups[1].nodes, (std::vector<fem::NodeId>{0, 1, 2, 3, 4}));
}

TEST(GmshReader, Version1) {
  ScratchFolder folder;
  const std::string text =
      "$NOD\n5\n10 0 0 0\n20 1 0 0\n30 0 1 0\n40 0 0 1\n50 1 1 1\n$ENDNOD\n"
      "$ELM\n3\n"
      "1 1 2 1 2 10 20\n"
      "2 4 5 1 4 10 20 30 40\n"
      "3 4 5 1 4 20 30 40 50\n"
      "$ENDELM\n";
  const MeshFileData data = read_mesh(folder.write("v1.msh", text));
  expect_two_tets(data);
  EXPECT_EQ(data.format, "gmsh 1");
  EXPECT_EQ(data.skipped_cells, 1u);
  EXPECT_EQ(data.tet_physical_tag, (std::vector<int>{5, 5}));
  ASSERT_EQ(data.physical_groups.size(), 2u);
  EXPECT_EQ(data.physical_groups[0].dimension, 1);
  EXPECT_EQ(data.physical_groups[0].nodes, (std::vector<fem::NodeId>{0, 1}));
}

TEST(GmshReader, ReorientsNegativeTetsAndCountsThem) {
  ScratchFolder folder;
  // Tet 2 lists (2, 4, 3, 5): negative; it is stored as (2, 4, 5, 3), i.e. ids (1, 3, 4, 2).
  const std::string text = std::string("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n") + kTwoTetNodes22 +
                           "$Elements\n2\n1 4 0 1 2 3 4\n2 4 0 2 4 3 5\n$EndElements\n";
  const MeshFileData data = read_mesh(folder.write("flip.msh", text));
  EXPECT_EQ(data.reoriented_tets, 1u);
  EXPECT_EQ(data.mesh.tet(1), (fem::TetNodes{1, 3, 4, 2}));
  EXPECT_GT(data.mesh.signed_volume(1), 0.0);
  EXPECT_TRUE(data.mesh.validate().empty());
  EXPECT_EQ(data.tet_physical_tag, (std::vector<int>{0, 0}));
  EXPECT_TRUE(data.physical_groups.empty());
}

// 2.2 binary: header, int 1, nodes as (int32 number, 3 doubles), elements in blocks.
BinaryBytes two_tets_22_binary(std::int32_t endianness_check = 1) {
  BinaryBytes b;
  b.text("$MeshFormat\n2.2 1 8\n").i32(endianness_check).text("\n$EndMeshFormat\n");
  b.text("$Nodes\n5\n");
  const double xyz[5][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  for (int i = 0; i < 5; ++i) b.i32(i + 1).f64(xyz[i][0]).f64(xyz[i][1]).f64(xyz[i][2]);
  b.text("\n$EndNodes\n$Elements\n3\n");
  b.i32(2).i32(1).i32(2).i32(1).i32(3).i32(11).i32(1).i32(2).i32(3);  // one triangle
  b.i32(4).i32(2).i32(2);                                             // two tets
  b.i32(2).i32(7).i32(12).i32(1).i32(2).i32(3).i32(4);
  b.i32(3).i32(7).i32(12).i32(2).i32(3).i32(4).i32(5);
  b.text("\n$EndElements\n");
  return b;
}

TEST(GmshReader, Version22Binary) {
  ScratchFolder folder;
  const MeshFileData data = read_mesh(folder.write("bin.msh", two_tets_22_binary().bytes()));
  expect_two_tets(data);
  EXPECT_EQ(data.format, "gmsh 2.2 binary");
  EXPECT_EQ(data.skipped_cells, 1u);
  EXPECT_EQ(data.tet_physical_tag, (std::vector<int>{7, 7}));
  ASSERT_EQ(data.physical_groups.size(), 2u);
  EXPECT_EQ(data.physical_groups[0].nodes, (std::vector<fem::NodeId>{0, 1, 2}));
}

TEST(GmshReader, BinaryEndiannessCheck) {
  ScratchFolder folder;
  expect_input_error([&] { read_mesh(folder.write("be.msh", two_tets_22_binary(0x01000000).bytes())); },
                     {"be.msh:byte 20:", "big-endian"});
  expect_input_error([&] { read_mesh(folder.write("bad.msh", two_tets_22_binary(7).bytes())); },
                     {"bad.msh:byte 20:", "endianness check failed"});
}

// 4.1 ASCII with entities: volume 1 in physical 9, surface 2 in physical 4 (named "top").
std::string two_tets_41() {
  return "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
         "$PhysicalNames\n1\n2 4 \"top\"\n$EndPhysicalNames\n"
         "$Entities\n0 0 1 1\n"
         "2 0 0 0 1 1 1 1 4 0\n"
         "1 0 0 0 1 1 1 1 9 1 2\n"
         "$EndEntities\n"
         "$Nodes\n2 5 1 5\n"
         "2 2 0 2\n1\n2\n0 0 0\n1 0 0\n"
         "3 1 0 3\n3\n4\n5\n0 1 0\n0 0 1\n1 1 1\n"
         "$EndNodes\n"
         "$Elements\n2 3 1 3\n"
         "2 2 2 1\n1 1 2 3\n"
         "3 1 4 2\n2 1 2 3 4\n3 2 3 4 5\n"
         "$EndElements\n";
}

TEST(GmshReader, Version41AsciiWithEntities) {
  ScratchFolder folder;
  const MeshFileData data = read_mesh(folder.write("v41.msh", two_tets_41()));
  expect_two_tets(data);
  EXPECT_EQ(data.format, "gmsh 4.1 ascii");
  EXPECT_EQ(data.skipped_cells, 1u);
  EXPECT_EQ(data.tet_physical_tag, (std::vector<int>{9, 9}));
  ASSERT_EQ(data.physical_groups.size(), 2u);
  EXPECT_EQ(data.physical_groups[0].name, "top");
  EXPECT_EQ(data.physical_groups[0].nodes, (std::vector<fem::NodeId>{0, 1, 2}));
  EXPECT_EQ(data.physical_groups[1].tag, 9);
  EXPECT_EQ(data.physical_groups[1].nodes.size(), 5u);
}

TEST(GmshReader, Version41AsciiParametricNodesAndUnknownSections) {
  ScratchFolder folder;
  // Nodes on a surface entity with parametric coordinates (u, v), and a $Periodic section to skip.
  const std::string text =
      "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
      "$Periodic\n0\n$EndPeriodic\n"
      "$Nodes\n1 5 1 5\n2 1 1 5\n1\n2\n3\n4\n5\n"
      "0 0 0 0.5 0.5\n1 0 0 0.5 0.5\n0 1 0 0.5 0.5\n0 0 1 0.5 0.5\n1 1 1 0.5 0.5\n$EndNodes\n"
      "$Elements\n1 2 1 2\n3 1 4 2\n1 1 2 3 4\n2 2 3 4 5\n$EndElements\n";
  expect_two_tets(read_mesh(folder.write("param.msh", text)));
}

BinaryBytes two_tets_41_binary() {
  BinaryBytes b;
  b.text("$MeshFormat\n4.1 1 8\n").i32(1).text("\n$EndMeshFormat\n");
  b.text("$Entities\n").u64(0).u64(0).u64(0).u64(1);
  b.i32(1);
  for (double c : {0.0, 0.0, 0.0, 1.0, 1.0, 1.0}) b.f64(c);
  b.u64(1).i32(9).u64(0);
  b.text("\n$EndEntities\n");
  b.text("$Nodes\n").u64(1).u64(5).u64(1).u64(5);
  b.i32(3).i32(1).i32(0).u64(5);
  for (std::uint64_t tag = 1; tag <= 5; ++tag) b.u64(tag);
  const double xyz[5][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  for (const auto& p : xyz) b.f64(p[0]).f64(p[1]).f64(p[2]);
  b.text("\n$EndNodes\n");
  b.text("$Elements\n").u64(1).u64(2).u64(1).u64(2);
  b.i32(3).i32(1).i32(4).u64(2);
  for (std::uint64_t v : {1, 1, 2, 3, 4, 2, 2, 3, 4, 5}) b.u64(v);
  b.text("\n$EndElements\n");
  return b;
}

TEST(GmshReader, Version41Binary) {
  ScratchFolder folder;
  const MeshFileData data = read_mesh(folder.write("bin41.msh", two_tets_41_binary().bytes()));
  expect_two_tets(data);
  EXPECT_EQ(data.format, "gmsh 4.1 binary");
  EXPECT_EQ(data.tet_physical_tag, (std::vector<int>{9, 9}));
  ASSERT_EQ(data.physical_groups.size(), 1u);
  EXPECT_EQ(data.physical_groups[0].dimension, 3);
}

TEST(GmshReader, BinaryTruncatedAnywhereIsOneInputError) {
  ScratchFolder folder;
  for (const std::string& whole : {two_tets_22_binary().bytes(), two_tets_41_binary().bytes()}) {
    // Every strict prefix is a bad file (the last line break of $EndElements is optional).
    for (std::size_t length = 0; length + 1 < whole.size(); ++length) {
      const auto file = folder.write("cut.msh", std::string_view(whole).substr(0, length));
      EXPECT_THROW(read_mesh(file), InputError) << "prefix of " << length << " bytes";
    }
  }
}

TEST(GmshReader, AsciiTruncatedAnywhereIsOneInputError) {
  ScratchFolder folder;
  for (const std::string& whole : {two_tets_22(), two_tets_41()}) {
    const std::size_t end = whole.rfind("$EndElements");
    for (std::size_t length = 0; length < end + 11; ++length) {
      const auto file = folder.write("cut.msh", std::string_view(whole).substr(0, length));
      EXPECT_THROW(read_mesh(file), InputError) << "prefix of " << length << " bytes";
    }
  }
}

// A 2.2 file with `elements` as its element lines (and count), on the two-tet nodes.
std::string file_22(const std::string& nodes, const std::string& elements) {
  return "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n" + nodes + "$Elements\n" + elements +
         "$EndElements\n";
}

TEST(GmshReader, BadAsciiFilesNameTheLine) {
  ScratchFolder folder;
  const auto bad = [&](const std::string& text, std::initializer_list<std::string_view> parts) {
    expect_input_error([&] { read_mesh(folder.write("bad.msh", text)); }, parts);
  };
  const std::string nodes = kTwoTetNodes22;
  // Line numbers: 1-3 format, 4 "$Nodes", 5 count, 6-10 nodes, 11 "$EndNodes", 12 "$Elements",
  // 13 count, 14 first element.
  bad(file_22(nodes, "2\n1 4 0 1 2 3 4\n"), {"bad.msh:line 15:", "expected element number", "$EndElements"});
  bad(file_22(nodes, "1\n1 4 0 1 2 3 4\n2 4 0 2 3 4 5\n"), {"bad.msh:line 15:", "expected $EndElements"});
  bad(file_22(nodes, "1\n1 4 0 1 2 x 4\n"), {"bad.msh:line 14:", "integer", "'x'"});
  bad(file_22(nodes, "1\n1 4 0 1 2 3 99\n"), {"bad.msh:line 14:", "element 1", "node 99"});
  bad(file_22(nodes, "1\n1 4 0 1 2 3 3\n"), {"bad.msh:line 14:", "element 1", "node 3 twice"});
  bad(file_22(nodes, "2\n1 4 0 1 2 3 4\n2 4 0 4 3 2 1\n"),
      {"bad.msh:line 15:", "element 2", "same nodes as element 1 (line 14)"});
  bad(file_22(nodes, "1\n1 77 0 1 2 3 4\n"), {"bad.msh:line 14:", "unknown gmsh element type 77"});
  bad(file_22(nodes, "1\n1 11 0 1 2 3 4 5 1 2 3 4 5\n"), {"line 14", "second-order"});
  bad(file_22(nodes, "1000000000000\n1 4 0 1 2 3 4\n"), {"bad.msh:line 13:", "number of elements 1000000000000"});
  bad(file_22("$Nodes\n5\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 nan\n5 1 1 1\n$EndNodes\n",
              "1\n1 4 0 1 2 3 4\n"),
      {"bad.msh:line 9:", "node 4", "non-finite"});
  bad(file_22("$Nodes\n5\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1e999\n5 1 1 1\n$EndNodes\n",
              "1\n1 4 0 1 2 3 4\n"),
      {"bad.msh:line 9:", "node 4", "non-finite"});
  bad(file_22("$Nodes\n5\n1 0 0 0\n2 1 0 0\n3 0 1 0\n2 0 0 1\n5 1 1 1\n$EndNodes\n",
              "1\n1 4 0 1 2 3 5\n"),
      {"bad.msh:line 9:", "node 2 is defined twice (first at line 7)"});
  // Four coplanar points (all z = 0): exactly zero volume; and a sliver far below 1e-14 Lmax^3.
  bad(file_22("$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 1 1 0\n$EndNodes\n", "1\n1 4 0 1 2 3 4\n"),
      {"bad.msh:line 13:", "element 1 has zero volume"});
  bad(file_22("$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 1 1 1e-16\n$EndNodes\n", "1\n1 4 0 1 2 3 4\n"),
      {"element 1 has zero volume"});
  bad(file_22(nodes, "1\n1 15 0 1\n"), {"bad.msh:", "no tetrahedra"});
  bad("$MeshFormat\n3.0 0 8\n$EndMeshFormat\n", {"bad.msh:line 2:", "unsupported gmsh format version '3.0'"});
  bad("$MeshFormat\n4 0 8\n$EndMeshFormat\n", {"bad.msh:line 2:", "4.0 is not supported"});
  bad("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Elements\n0\n$EndElements\n", {"no $Nodes section"});
  bad("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n0\n$EndNodes\n", {"no $Elements section"});
  bad("\x7f" "ELF\x02\x01\x01\x00\x00\x00", {"bad.msh:line 1:", "expected $MeshFormat"});
  bad("", {"bad.msh:line 1:", "unexpected end of file"});
  bad("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Comments\nnever closed\n", {"bad.msh:line 4:", "$EndComments"});
  bad("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n1\n3 1 unquoted\n$EndPhysicalNames\n",
      {"bad.msh:line 6:", "quoted"});
}

TEST(GmshReader, BadVersion41FilesNameTheLine) {
  ScratchFolder folder;
  const auto bad = [&](const std::string& text, std::initializer_list<std::string_view> parts) {
    expect_input_error([&] { read_mesh(folder.write("bad41.msh", text)); }, parts);
  };
  const std::string header = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
  const std::string nodes = "$Nodes\n1 5 1 5\n3 1 0 5\n1\n2\n3\n4\n5\n"
                            "0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 1 1\n$EndNodes\n";
  bad(header + "$Nodes\n1 6 1 6\n3 1 0 5\n1\n2\n3\n4\n5\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 1 1\n$EndNodes\n",
      {"bad41.msh:line 5:", "declares 6 nodes but its blocks hold 5"});
  bad(header + "$Nodes\n1 5 1 5\n3 1 0 7\n1\n2\n3\n4\n5\n6\n7\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 1 1\n"
               "2 2 2\n3 3 3\n$EndNodes\n",
      {"bad41.msh:line 6:", "node block of 7 nodes, but only 5"});
  bad(header + "$Nodes\n1 5 1 5\n3 1 0 5\n1\n2\n3\n4\n5\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 1 inf\n$EndNodes\n",
      {"bad41.msh:line 16:", "node 5", "non-finite"});
  bad(header + nodes + "$Elements\n1 2 1 2\n3 1 4 3\n1 1 2 3 4\n2 2 3 4 5\n$EndElements\n",
      {"bad41.msh:line 20:", "element block of 3 elements, but only 2"});
  bad(header + nodes + "$Elements\n1 1 1 1\n3 1 4 1\n1 1 2 3 -4\n$EndElements\n",
      {"bad41.msh:line 21:", "element node tag is negative"});
  bad(header + nodes + "$Elements\n1 1 1 1\n3 1 11 1\n1 1 2 3 4 5 1 2 3 4 5\n$EndElements\n",
      {"bad41.msh:line 20:", "second-order"});
  bad(header + "$Nodes\n1 99999999999 1 5\n", {"bad41.msh:line 5:", "number of nodes 99999999999"});
  bad(header + "$Entities\n0 0 0 2\n1 0 0 0 1 1 1 0 0\n1 0 0 0 1 1 1 0 0\n$EndEntities\n",
      {"bad41.msh:line 7:", "defined twice"});
}

TEST(GmshReader, BadVersion41BinaryFilesNameTheByte) {
  ScratchFolder folder;
  std::string bytes = two_tets_41_binary().bytes();
  // The node block's count (5) sits after the 4 node-section counts and 3 int32 fields.
  const std::size_t nodes_at = bytes.find("$Nodes\n") + 7;
  const std::size_t block_count_at = nodes_at + 4 * 8 + 3 * 4;
  std::uint64_t huge = 1'000'000'000'000ULL;
  std::memcpy(bytes.data() + block_count_at, &huge, sizeof huge);
  expect_input_error([&] { read_mesh(folder.write("huge.msh", bytes)); },
                     {"huge.msh:byte " + std::to_string(block_count_at), "1000000000000"});

  bytes = two_tets_41_binary().bytes();
  const std::size_t first_coordinate_at = block_count_at + 8 + 5 * 8;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::memcpy(bytes.data() + first_coordinate_at, &nan, sizeof nan);
  expect_input_error([&] { read_mesh(folder.write("nan.msh", bytes)); },
                     {"nan.msh:byte " + std::to_string(block_count_at + 8), "node 1", "non-finite"});
}

}  // namespace
}  // namespace softcut::scenes
