// Legacy .vtk (ASCII, binary) and XML .vtu files: content written by VTK's own writers and by
// hand (points, tet node order, "gmsh:physical" tags, skipped and re-oriented cells), and bad
// files, which give one InputError naming the file and never print VTK's messages.

#include <gtest/gtest.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkUnstructuredGridWriter.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <filesystem>
#include <limits>
#include <string>
#include <string_view>

#include "scratch_folder.h"
#include "softcut/scenes/mesh_reader.h"

namespace softcut::scenes {
namespace {

using testing::ScratchFolder;
using testing::expect_input_error;

// Five points; a boundary triangle (physical 3), tet (0, 1, 2, 3) (physical 7) and the negatively
// listed tet (1, 2, 4, 3) (physical 8), which the reader turns into (1, 2, 3, 4).
vtkNew<vtkUnstructuredGrid> make_grid(bool with_physical) {
  vtkNew<vtkUnstructuredGrid> grid;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (const auto& p : {fem::Vec3(0, 0, 0), fem::Vec3(1, 0, 0), fem::Vec3(0, 1, 0),
                        fem::Vec3(0, 0, 1), fem::Vec3(1, 1, 1)})
    points->InsertNextPoint(p.x(), p.y(), p.z());
  grid->SetPoints(points);
  const vtkIdType triangle[] = {0, 1, 2}, first[] = {0, 1, 2, 3}, second[] = {1, 2, 4, 3};
  grid->InsertNextCell(VTK_TRIANGLE, 3, triangle);
  grid->InsertNextCell(VTK_TETRA, 4, first);
  grid->InsertNextCell(VTK_TETRA, 4, second);
  if (with_physical) {
    vtkNew<vtkIntArray> physical;
    physical->SetName("gmsh:physical");
    for (int tag : {3, 7, 8}) physical->InsertNextValue(tag);
    grid->GetCellData()->AddArray(physical);
  }
  return grid;
}

std::filesystem::path write_legacy(const std::filesystem::path& file, vtkUnstructuredGrid* grid,
                                   bool binary) {
  vtkNew<vtkUnstructuredGridWriter> writer;
  writer->SetFileName(file.string().c_str());
  writer->SetInputData(grid);
  if (binary) writer->SetFileTypeToBinary();
  EXPECT_EQ(writer->Write(), 1);
  return file;
}

std::filesystem::path write_vtu(const std::filesystem::path& file, vtkUnstructuredGrid* grid,
                                int data_mode) {
  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  writer->SetFileName(file.string().c_str());
  writer->SetInputData(grid);
  writer->SetDataMode(data_mode);
  EXPECT_EQ(writer->Write(), 1);
  return file;
}

void expect_grid_content(const MeshFileData& data, bool with_physical) {
  ASSERT_EQ(data.mesh.num_nodes(), 5u);
  ASSERT_EQ(data.mesh.num_tets(), 2u);
  EXPECT_EQ(data.mesh.rest_position(1), fem::Vec3(1, 0, 0));
  EXPECT_EQ(data.mesh.rest_position(4), fem::Vec3(1, 1, 1));
  EXPECT_EQ(data.mesh.tet(0), (fem::TetNodes{0, 1, 2, 3}));
  EXPECT_EQ(data.mesh.tet(1), (fem::TetNodes{1, 2, 3, 4}));
  EXPECT_EQ(data.skipped_cells, 1u);
  EXPECT_EQ(data.reoriented_tets, 1u);
  const std::vector<int> expected_tags =
      with_physical ? std::vector<int>{7, 8} : std::vector<int>{0, 0};
  EXPECT_EQ(data.tet_physical_tag, expected_tags);
  EXPECT_TRUE(data.mesh.validate().empty());
}

TEST(VtkReader, LegacyAsciiAndBinaryFromVtkWriter) {
  ScratchFolder folder;
  for (bool binary : {false, true})
    for (bool with_physical : {false, true}) {
      SCOPED_TRACE(std::string(binary ? "binary" : "ascii") + (with_physical ? " tagged" : ""));
      const auto file = write_legacy(folder.path() / "grid.vtk", make_grid(with_physical), binary);
      const MeshFileData data = read_mesh(file);
      expect_grid_content(data, with_physical);
      EXPECT_EQ(data.format, "vtk legacy");
    }
}

TEST(VtkReader, VtuInEveryDataModeFromVtkWriter) {
  ScratchFolder folder;
  for (int mode : {vtkXMLWriter::Ascii, vtkXMLWriter::Binary, vtkXMLWriter::Appended})
    for (bool with_physical : {false, true}) {
      SCOPED_TRACE("data mode " + std::to_string(mode) + (with_physical ? " tagged" : ""));
      const auto file = write_vtu(folder.path() / "grid.vtu", make_grid(with_physical), mode);
      const MeshFileData data = read_mesh(file);
      expect_grid_content(data, with_physical);
      EXPECT_EQ(data.format, "vtu");
    }
}

TEST(VtkReader, PhysicalTagsFromAFloatingPointArray) {
  ScratchFolder folder;
  auto grid = make_grid(false);
  vtkNew<vtkDoubleArray> physical;
  physical->SetName("gmsh:physical");
  // An integral value is the tag; a fractional or out-of-range one gives 0.
  for (double tag : {3.0, 7.5, 1e12}) physical->InsertNextValue(tag);
  grid->GetCellData()->AddArray(physical);
  const MeshFileData data = read_mesh(write_vtu(folder.path() / "f.vtu", grid, vtkXMLWriter::Binary));
  EXPECT_EQ(data.tet_physical_tag, (std::vector<int>{0, 0}));
}

// Classic (version 3.0) legacy ASCII, as older tools write it.
constexpr const char* kLegacy30Head =
    "# vtk DataFile Version 3.0\n"
    "two tets\n"
    "ASCII\n"
    "DATASET UNSTRUCTURED_GRID\n"
    "POINTS 5 double\n"
    "0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 1 1\n";

std::string legacy30(const std::string& cells, const std::string& types) {
  return std::string(kLegacy30Head) + cells + types;
}

const std::string kCells = "CELLS 3 12\n1 4\n4 0 1 2 3\n4 1 2 3 4\n";
const std::string kTypes = "CELL_TYPES 3\n1\n10\n10\n";

TEST(VtkReader, HandWrittenLegacyVersion3) {
  ScratchFolder folder;
  const MeshFileData data = read_mesh(folder.write(
      "hand.vtk", legacy30(kCells, kTypes) + "CELL_DATA 3\nSCALARS gmsh:physical int 1\n"
                                             "LOOKUP_TABLE default\n0\n5\n6\n"));
  ASSERT_EQ(data.mesh.num_tets(), 2u);
  EXPECT_EQ(data.mesh.tet(1), (fem::TetNodes{1, 2, 3, 4}));
  EXPECT_EQ(data.skipped_cells, 1u);  // the vertex cell
  EXPECT_EQ(data.reoriented_tets, 0u);
  EXPECT_EQ(data.tet_physical_tag, (std::vector<int>{5, 6}));
  EXPECT_TRUE(data.mesh.validate().empty());
}

// Runs every bad read with stderr captured: VTK must not print anything for a bad file.
class VtkBadFiles : public ::testing::Test {
 protected:
  void SetUp() override { ::testing::internal::CaptureStderr(); }
  void TearDown() override {
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << "VTK printed to the console";
  }
  void bad(const std::string& name, std::string_view bytes,
           std::initializer_list<std::string_view> parts) {
    SCOPED_TRACE(name);
    const auto file = folder_.write(name, bytes);
    expect_input_error([&] { read_mesh(file); }, parts);
  }
  ScratchFolder folder_;
};

TEST_F(VtkBadFiles, LegacyHeaderAndStructure) {
  bad("empty.vtk", "", {"empty.vtk", "not a legacy VTK file"});
  bad("text.vtk", "hello\n", {"text.vtk:line 1", "not a legacy VTK file"});
  bad("version.vtk", "# vtk DataFile Version 9.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\n",
      {"version.vtk:line 1", "unknown legacy VTK file version '9.0'"});
  bad("version2.vtk", "# vtk DataFile Version x\nt\nASCII\nDATASET UNSTRUCTURED_GRID\n",
      {"version2.vtk:line 1", "unknown legacy VTK file version"});
  bad("short.vtk", "# vtk DataFile Version 3.0\ntitle\n", {"short.vtk", "truncated"});
  bad("encoding.vtk", "# vtk DataFile Version 3.0\nt\nUTF8\nDATASET UNSTRUCTURED_GRID\n",
      {"encoding.vtk:line 3", "ASCII or BINARY"});
  bad("poly.vtk", "# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\n",
      {"poly.vtk:line 4", "DATASET UNSTRUCTURED_GRID"});
  bad("huge.vtk", "# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\n"
                  "POINTS 5000000000 double\n0 0 0\n",
      {"huge.vtk:line 5", "declares 5000000000 values, more than the"});
  bad("nocells.vtk", kLegacy30Head, {"nocells.vtk", "no tetrahedra"});
}

TEST_F(VtkBadFiles, LegacyCellLists) {
  bad("count.vtk", legacy30("CELLS 3 12\n1 4\n10 0 1 2 3\n4 1 2 3 4\n", kTypes),
      {"count.vtk:line 13", "cell 1 declares 10 points", "more than the rest"});
  bad("negative.vtk", legacy30("CELLS 3 12\n1 4\n-4 0 1 2 3\n4 1 2 3 4\n", kTypes),
      {"negative.vtk:line 13", "declares -4 points"});
  bad("fewer.vtk", legacy30("CELLS 4 12\n1 4\n4 0 1 2 3\n4 1 2 3 4\n", kTypes),
      {"fewer.vtk", "CELLS declares 4 cells, but its list holds 3"});
  bad("word.vtk", legacy30("CELLS 3 12\n1 4\n4 0 1 two 3\n4 1 2 3 4\n", kTypes),
      {"word.vtk:line 13", "integer in the CELLS list", "'two'"});
  bad("cut.vtk", legacy30("CELLS 3 12\n1 4\n4 0 1 2 3\n4 1 2", ""),
      {"cut.vtk:line 14", "unexpected end of file in the CELLS list"});
  bad("range.vtk", legacy30("CELLS 3 12\n1 4\n4 0 1 2 3\n4 1 2 3 5\n", kTypes),
      {"range.vtk", "cell 2 refers to point 5", "not defined"});
  bad("below.vtk", legacy30("CELLS 3 12\n1 4\n4 0 1 2 -1\n4 1 2 3 4\n", kTypes),
      {"below.vtk", "cell 1 refers to point -1", "not defined"});
  bad("twice.vtk", legacy30("CELLS 3 12\n1 4\n4 0 1 2 2\n4 1 2 3 4\n", kTypes),
      {"twice.vtk", "cell 1", "uses node 2 twice"});
  bad("duplicate.vtk", legacy30("CELLS 3 12\n1 4\n4 0 1 2 3\n4 3 2 1 0\n", kTypes),
      {"duplicate.vtk", "cell 2", "same nodes as cell 1"});
  bad("types.vtk", legacy30(kCells, "CELL_TYPES 2\n1\n10\n"), {"types.vtk:line 15", "CELL_TYPES declares 2 types for the 3 cells"});
  bad("tet3.vtk", legacy30("CELLS 2 9\n4 0 1 2 3\n3 1 2 3\n", "CELL_TYPES 2\n10\n10\n"),
      {"tet3.vtk", "tetrahedron cell 1 has 3 points"});
  bad("quadratic.vtk",
      legacy30("CELLS 1 11\n10 0 1 2 3 4 0 1 2 3 4\n", "CELL_TYPES 1\n24\n"),
      {"quadratic.vtk", "cell 0", "second-order"});
}

TEST_F(VtkBadFiles, LegacyPointsAndVolumes) {
  const std::string head = "# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\n";
  const std::string cells = "CELLS 2 10\n4 0 1 2 3\n4 1 2 3 4\nCELL_TYPES 2\n10\n10\n";
  // VTK's ASCII parser does not take "nan": its own error names the file.
  bad("nan.vtk", head + "POINTS 5 double\n0 0 0\n1 0 0\n0 1 0\nnan 0 1\n1 1 1\n" + cells,
      {"nan.vtk", "VTK"});
  auto grid = make_grid(false);
  grid->GetPoints()->SetPoint(3, 0, std::numeric_limits<double>::infinity(), 1);
  const auto inf = write_legacy(folder_.path() / "inf.vtk", grid, true);
  expect_input_error([&] { read_mesh(inf); }, {"inf.vtk", "node 3", "non-finite"});
  bad("word.vtk", head + "POINTS 5 double\n0 0 0\n1 0 0\n0 one 0\n0 0 1\n1 1 1\n" + cells,
      {"word.vtk", "VTK"});
  bad("few.vtk", head + "POINTS 5 double\n0 0 0\n1 0 0\n0 1 0\n" + cells, {"few.vtk", "VTK"});
  bad("flat.vtk", head + "POINTS 5 double\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 1 0\n" +
                      "CELLS 2 10\n4 0 1 2 3\n4 0 1 2 4\nCELL_TYPES 2\n10\n10\n",
      {"flat.vtk", "cell 1", "zero volume"});
}

TEST_F(VtkBadFiles, LegacyTruncatedAnywhere) {
  ScratchFolder& folder = folder_;
  for (bool binary : {false, true}) {
    const auto whole_file =
        write_legacy(folder.path() / "whole.vtk", make_grid(true), binary);
    const std::string whole = testing::read_text(whole_file);
    // The file ends with the cell types and the physical tags. A cut inside the tags or after the
    // types is a valid file without tags; a cut inside the last ASCII type can leave a valid
    // type ("1" of "10"). Every cut before those loses points, cells or types.
    const std::size_t tags = whole.find("CELL_DATA");
    ASSERT_NE(tags, std::string::npos);
    const std::size_t end = binary ? tags - 1 : whole.rfind("10", tags);
    for (std::size_t length = 0; length < end; ++length) {
      const auto file = folder.write("cut.vtk", std::string_view(whole).substr(0, length));
      EXPECT_THROW(read_mesh(file), InputError)
          << (binary ? "binary" : "ascii") << " prefix of " << length << " bytes";
    }
  }
}

TEST_F(VtkBadFiles, LegacyBinaryGarbage) {
  std::string garbage = "# vtk DataFile Version 3.0\nt\nBINARY\nDATASET UNSTRUCTURED_GRID\n"
                        "POINTS 5 double\n";
  for (int i = 0; i < 120; ++i) garbage += static_cast<char>((i * 37 + 11) % 256);
  garbage += "\nCELLS 2 10\n";
  for (int i = 0; i < 40; ++i) garbage += static_cast<char>(0xff);
  bad("garbage.vtk", garbage, {"garbage.vtk", "CELLS"});
}

// Files the fuzzer found that crashed VTK 9.1 itself or made it ask for gigabytes; each must
// now be one InputError, found before VTK reads the file.
TEST_F(VtkBadFiles, LegacyFilesThatCrashedVtk) {
  // VTK takes any word starting with "cells" for CELLS, and walks a classic list past its end.
  bad("prefix.vtk", legacy30("CELLSxyz 3 12\n1 4\n10 0 1 2 3\n4 1 2 3 4\n", kTypes),
      {"prefix.vtk:line 13", "cell 1 declares 10 points"});
  // Before version 5, VTK reads a classic list whatever follows CELLS.
  bad("offsets.vtk",
      "# vtk DataFile Version 2.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 5 double\n"
      "0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 1 1\nCELLS 3 8\nOFFSETS vtktypeint64\n0 4 8\n"
      "CONNECTIVITY vtktypeint64\n0 1 2 3 1 2 3 4\nCELL_TYPES 2\n10\n10\n",
      {"offsets.vtk:line 12", "integer in the CELLS list", "'OFFSETS'"});
  // Version 5 offsets that do not fit the connectivity.
  bad("modern.vtk",
      "# vtk DataFile Version 5.1\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 5 double\n"
      "0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 1 1\nCELLS 3 8\nOFFSETS vtktypeint64\n0 4 9\n"
      "CONNECTIVITY vtktypeint64\n0 1 2 3 1 2 3 4\nCELL_TYPES 2\n10\n10\n",
      {"modern.vtk:line 13", "cell offset 9 is past the 8 connectivity values"});
  // A dataset FIELD block VTK cannot read (it dereferences the null field data it gets back).
  bad("field.vtk",
      "# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\n"
      "FIELD FieldData 1\nTIME 1 1 quaternion\n0\n" + std::string(kLegacy30Head).substr(68) +
          kCells + kTypes,
      {"field.vtk:byte 61", "FIELD block", "unknown array type 'quaternion'"});
}

TEST_F(VtkBadFiles, VtuCompressedHeaderAskingForGigabytes) {
  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  const auto file = folder_.path() / "zlib.vtu";
  writer->SetFileName(file.string().c_str());
  writer->SetInputData(make_grid(true));
  writer->SetDataModeToBinary();
  writer->SetCompressorTypeToZLib();
  ASSERT_EQ(writer->Write(), 1);
  std::string text = testing::read_text(file);
  // The first base64 characters of the connectivity hold its block count: make it 2^32 - 1.
  const std::size_t connectivity = text.find("Name=\"connectivity\"");
  ASSERT_NE(connectivity, std::string::npos);
  const std::size_t data = text.find_first_not_of(" \n", text.find('>', connectivity) + 1);
  text.replace(data, 8, "/////wAA");
  bad("blocks.vtu", text, {"blocks.vtu:byte", "compressed data declares 4294967295 blocks"});
  text.replace(text.find("NumberOfPoints=\"5\""), 18, "NumberOfPoints=\"99999999999\"");
  bad("points.vtu", text, {"points.vtu:byte", "NumberOfPoints 99999999999 is more than"});
}

TEST_F(VtkBadFiles, Vtu) {
  bad("empty.vtu", "", {"empty.vtu", "not a VTK XML UnstructuredGrid"});
  bad("text.vtu", "hello world\n", {"text.vtu", "not a VTK XML UnstructuredGrid"});
  bad("binary.vtu", std::string("\x89PNG\r\n\x1a\n\0\0\0", 11), {"binary.vtu", "not a VTK XML"});
  bad("poly.vtu", "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\">\n"
                  "<PolyData></PolyData></VTKFile>\n",
      {"poly.vtu", "not a VTK XML UnstructuredGrid"});
  bad("broken.vtu", "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\">\n<UnstructuredGrid>\n"
                    "<Piece NumberOfPoints=\"5\" NumberOfCells=\"1\">\n<Points><<<\n",
      {"broken.vtu", "VTK"});

  // Content errors in a well-formed file.
  auto grid = make_grid(true);
  grid->GetPoints()->SetPoint(2, std::numeric_limits<double>::quiet_NaN(), 0, 0);
  const auto nan = write_vtu(folder_.path() / "nan.vtu", grid, vtkXMLWriter::Binary);
  expect_input_error([&] { read_mesh(nan); }, {"nan.vtu", "node 2", "non-finite"});

  auto flat = make_grid(false);
  flat->GetPoints()->SetPoint(4, 1, 1, 0);
  const vtkIdType degenerate[] = {0, 1, 2, 4};
  flat->InsertNextCell(VTK_TETRA, 4, degenerate);
  const auto flat_file = write_vtu(folder_.path() / "flat.vtu", flat, vtkXMLWriter::Ascii);
  expect_input_error([&] { read_mesh(flat_file); }, {"flat.vtu", "cell 3", "zero volume"});
}

TEST_F(VtkBadFiles, VtuTruncatedAndCorrupted) {
  const auto whole_file = write_vtu(folder_.path() / "whole.vtu", make_grid(true), vtkXMLWriter::Ascii);
  const std::string whole = testing::read_text(whole_file);
  const std::size_t cell_data = whole.find("<CellData");
  ASSERT_NE(cell_data, std::string::npos);
  // Cuts at every 7th byte before the cell data keep the run short; each loses the grid.
  for (std::size_t length = 0; length < whole.size() - 20; length += 7) {
    const auto file = folder_.write("cut.vtu", std::string_view(whole).substr(0, length));
    EXPECT_THROW(read_mesh(file), InputError) << "prefix of " << length << " bytes";
  }
  // A connectivity entry pointing past the points.
  std::string out_of_range = whole;
  const std::size_t connectivity = out_of_range.find("Name=\"connectivity\"");
  ASSERT_NE(connectivity, std::string::npos);
  const std::size_t values = out_of_range.find('>', connectivity) + 1;
  const std::size_t first_digit = out_of_range.find_first_of("0123456789", values);
  out_of_range.replace(first_digit, 1, "9");
  bad("range.vtu", out_of_range, {"range.vtu", "cell 0 refers to point 9", "not defined"});
}

}  // namespace
}  // namespace softcut::scenes
