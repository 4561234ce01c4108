// Mesh writers: .vtu frames with point and cell data (bit-exact through VTK's reader), the .pvd
// collection, gmsh 4.1 and legacy VTK round trips, and atomic replacement of existing files.

#include <gtest/gtest.h>

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "mesh_comparison.h"
#include "scratch_folder.h"
#include "softcut/fem/mesh_generators.h"
#include "softcut/scenes/atomic_file.h"
#include "softcut/scenes/mesh_reader.h"
#include "softcut/scenes/mesh_writer.h"

namespace softcut::scenes {
namespace {

using testing::ScratchFolder;
using testing::expect_input_error;
using testing::expect_same_mesh;
using testing::read_text;

// A small box with irrational coordinates, so that a lossy text round trip would show.
fem::TetMesh small_box() {
  return fem::make_box_mesh(fem::BoxMeshSpec{.min_corner = fem::Vec3(0.1, -0.2, 0.3),
                                             .max_corner = fem::Vec3(1.0 / 3.0, std::sqrt(2.0), 0.7),
                                             .cells = {2, 2, 1}});
}

vtkSmartPointer<vtkUnstructuredGrid> read_vtu_grid(const std::filesystem::path& file) {
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName(file.string().c_str());
  reader->Update();
  return reader->GetOutput();
}

TEST(VtuWriter, PointAndCellFieldsReadBackBitExact) {
  ScratchFolder folder;
  const fem::TetMesh mesh = small_box();
  std::vector<fem::Vec3> positions(mesh.rest_positions().begin(), mesh.rest_positions().end());
  VtuFields fields;
  PointField displacement{.name = "displacement", .components = 3, .values = {}};
  PointField velocity{.name = "velocity", .components = 3, .values = {}};
  for (std::size_t node = 0; node < positions.size(); ++node) {
    const fem::Vec3 u(std::sin(1.0 + node), 1e-300 * node, -std::exp(0.1 * node));
    positions[node] += u;
    for (int c = 0; c < 3; ++c) {
      displacement.values.push_back(u[c]);
      velocity.values.push_back(u[c] / 3.0);
    }
  }
  CellField quality{.name = "QAR", .components = 1, .values = {}};
  CellField hull{.name = "hull", .components = 1, .values = {}};
  const std::vector<bool> hull_flags = mesh.hull_tet_flags();
  mesh.for_each_tet([&](fem::TetId tet, const fem::TetNodes&) {
    quality.values.push_back(1.0 / (3.0 + tet));
    hull.values.push_back(hull_flags[static_cast<std::size_t>(tet)] ? 1.0 : 0.0);
  });
  fields.point_data = {displacement, velocity};
  fields.cell_data = {quality, hull};

  const auto file = folder.path() / "frame.vtu";
  write_vtu(file, mesh, positions, fields);

  const auto grid = read_vtu_grid(file);
  ASSERT_EQ(grid->GetNumberOfPoints(), static_cast<vtkIdType>(mesh.num_nodes()));
  ASSERT_EQ(grid->GetNumberOfCells(), static_cast<vtkIdType>(mesh.num_tets()));
  for (vtkIdType p = 0; p < grid->GetNumberOfPoints(); ++p) {
    double xyz[3];
    grid->GetPoints()->GetPoint(p, xyz);
    for (int c = 0; c < 3; ++c) ASSERT_EQ(xyz[c], positions[static_cast<std::size_t>(p)][c]);
  }
  for (const PointField& field : fields.point_data) {
    vtkDataArray* array = grid->GetPointData()->GetArray(field.name.c_str());
    ASSERT_NE(array, nullptr) << field.name;
    ASSERT_EQ(array->GetNumberOfComponents(), field.components);
    for (vtkIdType i = 0; i < array->GetNumberOfValues(); ++i)
      ASSERT_EQ(array->GetComponent(i / 3, static_cast<int>(i % 3)), field.values[static_cast<std::size_t>(i)]);
  }
  for (const CellField& field : fields.cell_data) {
    vtkDataArray* array = grid->GetCellData()->GetArray(field.name.c_str());
    ASSERT_NE(array, nullptr) << field.name;
    for (vtkIdType i = 0; i < array->GetNumberOfTuples(); ++i)
      ASSERT_EQ(array->GetTuple1(i), field.values[static_cast<std::size_t>(i)]);
  }
  vtkDataArray* tet_ids = grid->GetCellData()->GetArray("tet_id");
  ASSERT_NE(tet_ids, nullptr);
  EXPECT_EQ(tet_ids->GetTuple1(0), 0.0);
  EXPECT_EQ(folder.entries(), std::vector<std::string>{"frame.vtu"}) << "a temporary was left behind";
}

TEST(VtuWriter, SkipsDeadSlotsAndKeepsSlotIds) {
  ScratchFolder folder;
  fem::TetMesh mesh = small_box();
  mesh.remove_tet(3);
  mesh.remove_tet(0);
  const auto file = folder.path() / "holes.vtu";
  write_vtu(file, mesh);
  const auto grid = read_vtu_grid(file);
  ASSERT_EQ(grid->GetNumberOfCells(), static_cast<vtkIdType>(mesh.num_tets()));
  vtkDataArray* tet_ids = grid->GetCellData()->GetArray("tet_id");
  ASSERT_NE(tet_ids, nullptr);
  const std::vector<fem::TetId> live = mesh.live_tets();
  for (vtkIdType cell = 0; cell < grid->GetNumberOfCells(); ++cell)
    EXPECT_EQ(tet_ids->GetTuple1(cell), live[static_cast<std::size_t>(cell)]);
  // The file reads back as the live tets, renumbered in id order, over all the nodes.
  expect_same_mesh(mesh, read_mesh(file).mesh);
}

TEST(VtuWriter, InconsistentFieldsThrowAndLeaveTheOldFileUntouched) {
  ScratchFolder folder;
  const fem::TetMesh mesh = small_box();
  const auto file = folder.write("frame.vtu", "previous good frame");
  VtuFields short_field;
  short_field.point_data.push_back(PointField{.name = "displacement", .components = 3, .values = {1.0, 2.0}});
  EXPECT_THROW(write_vtu(file, mesh, {}, short_field), std::invalid_argument);
  VtuFields reserved;
  reserved.cell_data.push_back(CellField{.name = "tet_id", .components = 1,
                                         .values = std::vector<double>(mesh.num_tets(), 0.0)});
  EXPECT_THROW(write_vtu(file, mesh, {}, reserved), std::invalid_argument);
  const std::vector<fem::Vec3> too_few(3, fem::Vec3::Zero());
  EXPECT_THROW(write_vtu(file, mesh, too_few), std::invalid_argument);
  EXPECT_EQ(read_text(file), "previous good frame");
  EXPECT_EQ(folder.entries(), std::vector<std::string>{"frame.vtu"});
}

TEST(VtuWriter, UnwritableFolderIsAnErrorNamingTheFile) {
  const fem::TetMesh mesh = small_box();
  const std::filesystem::path file = "/nonexistent-softcut-folder/frame.vtu";
  try {
    write_vtu(file, mesh);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(file.string()), std::string::npos) << error.what();
  }
}

TEST(PvdWriter, ListsFramesWithTimesAndEscapedNames) {
  ScratchFolder folder;
  const std::vector<PvdEntry> entries = {{0.0, "frames/step_0000.vtu"},
                                         {0.1, "frames/step_0001.vtu"},
                                         {0.30000000000000004, "frames/a&b\"<c>.vtu"}};
  const auto file = folder.path() / "run.pvd";
  write_pvd(file, entries);
  const std::string text = read_text(file);
  EXPECT_NE(text.find("type=\"Collection\""), std::string::npos);
  EXPECT_NE(text.find("timestep=\"0\" group=\"\" part=\"0\" file=\"frames/step_0000.vtu\""), std::string::npos) << text;
  EXPECT_NE(text.find("timestep=\"0.1\""), std::string::npos) << text;
  // Shortest round-trip form: the time reads back as the same double.
  EXPECT_NE(text.find("timestep=\"0.30000000000000004\""), std::string::npos) << text;
  EXPECT_NE(text.find("file=\"frames/a&amp;b&quot;&lt;c&gt;.vtu\""), std::string::npos) << text;
  const std::vector<PvdEntry> bad = {{std::nan(""), "x.vtu"}};
  EXPECT_THROW(write_pvd(file, bad), std::invalid_argument);
  EXPECT_EQ(read_text(file), text) << "a refused write changed the file";
}

TEST(MshWriter, Version41RoundTripIsBitExact) {
  ScratchFolder folder;
  fem::TetMesh mesh = small_box();
  mesh.remove_tet(5);  // a dead slot: the file holds the live tets renumbered
  const auto file = folder.path() / "box.msh";
  write_msh41(file, mesh);
  const MeshFileData back = read_mesh(file);
  EXPECT_EQ(back.format, "gmsh 4.1 ascii");
  EXPECT_EQ(back.reoriented_tets, 0u);
  EXPECT_EQ(back.skipped_cells, 0u);
  expect_same_mesh(mesh, back.mesh);
  // The hole left by the dead slot makes the boundary non-manifold; the copy must say the same.
  EXPECT_EQ(back.mesh.validate().size(), mesh.validate().size());
}

TEST(LegacyVtkWriter, RoundTripIsBitExact) {
  ScratchFolder folder;
  const fem::TetMesh mesh = small_box();
  const auto file = folder.path() / "box.vtk";
  write_vtk_legacy(file, mesh);
  const MeshFileData back = read_mesh(file);
  EXPECT_EQ(back.format, "vtk legacy");
  expect_same_mesh(mesh, back.mesh);
}

TEST(MeshWriter, ChoosesTheFormatByExtensionAndRefusesOthers) {
  ScratchFolder folder;
  const fem::TetMesh mesh = small_box();
  for (const char* name : {"a.vtu", "a.msh", "a.vtk", "UPPER.VTU"}) {
    write_mesh(folder.path() / name, mesh);
    expect_same_mesh(mesh, read_mesh(folder.path() / name).mesh);
  }
  expect_input_error([&] { write_mesh(folder.path() / "a.stl", mesh); },
                     {"a.stl", "unknown output mesh extension '.stl'"});
  expect_input_error([&] { write_mesh(folder.path() / "noextension", mesh); }, {"(none)"});
}

TEST(AtomicFile, AFailingWriterLeavesTheTargetAndNoTemporary) {
  ScratchFolder folder;
  const auto file = folder.write("metrics.csv", "step,AvgD\n0,0.1\n");
  EXPECT_THROW(write_file_atomically(file,
                                     [](std::ostream& out) {
                                       out << "half a file";
                                       throw std::runtime_error("simulated crash mid-write");
                                     }),
               std::runtime_error);
  EXPECT_EQ(read_text(file), "step,AvgD\n0,0.1\n");
  EXPECT_EQ(folder.entries(), std::vector<std::string>{"metrics.csv"});

  write_file_atomically(file, [](std::ostream& out) { out << "step,AvgD\n0,0.1\n1,0.2\n"; });
  EXPECT_EQ(read_text(file), "step,AvgD\n0,0.1\n1,0.2\n");
  EXPECT_EQ(folder.entries(), std::vector<std::string>{"metrics.csv"});
}

TEST(AtomicFile, CommitWithoutAWrittenTemporaryThrows) {
  ScratchFolder folder;
  AtomicFile atomic(folder.path() / "never.vtu");
  EXPECT_NE(atomic.temporary().filename().string().find(".never.vtu.tmp-"), std::string::npos);
  EXPECT_THROW(atomic.commit(), std::runtime_error);
  EXPECT_TRUE(folder.entries().empty());
}

}  // namespace
}  // namespace softcut::scenes
