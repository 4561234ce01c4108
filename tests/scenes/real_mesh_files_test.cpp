// The real meshes made by others (../shared/data, see its README) and the mesh shipped here:
// each loads with its listed counts, validates clean, and survives .msh -> .vtu/.msh -> read
// back unchanged, bit for bit.

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <ostream>
#include <string>

#include "mesh_comparison.h"
#include "scratch_folder.h"
#include "softcut/fem/mesh_quality.h"
#include "softcut/scenes/mesh_reader.h"
#include "softcut/scenes/mesh_writer.h"
#include "test_data.h"

namespace softcut::scenes {
namespace {

struct RealMesh {
  const char* file;  // under SOFTCUT_EXTERNAL_DATA
  const char* format;
  std::size_t nodes;
  std::size_t tets;
  std::size_t skipped_cells;
};

// Counts from ../shared/data/README.md; liver2.msh also holds 71 lines and 860 triangles.
const RealMesh kRealMeshes[] = {
    {"sofa/liver.msh", "gmsh 1", 181, 596, 0},
    {"sofa/liver2.msh", "gmsh 1", 507, 1493, 71 + 860},
    {"ipc/bunny.msh", "gmsh 4.1 ascii", 4670, 19379, 0},
    {"ipc/bar-2523.msh", "gmsh 4.1 ascii", 886, 2523, 0},
};

void PrintTo(const RealMesh& mesh, std::ostream* out) { *out << mesh.file; }

class RealMeshFile : public ::testing::TestWithParam<RealMesh> {};

TEST_P(RealMeshFile, LoadsWithListedCountsAndValidatesClean) {
  const RealMesh& expected = GetParam();
  SOFTCUT_EXTERNAL_FILE_OR_RETURN(file, expected.file);
  const MeshFileData data = read_mesh(file);
  EXPECT_EQ(data.format, expected.format);
  EXPECT_EQ(data.mesh.num_nodes(), expected.nodes);
  EXPECT_EQ(data.mesh.num_tets(), expected.tets);
  EXPECT_EQ(data.skipped_cells, expected.skipped_cells);
  EXPECT_EQ(data.reoriented_tets, 0u) << "the README says every tet is positively oriented";
  const auto violations = data.mesh.validate();
  EXPECT_TRUE(violations.empty()) << violations.size() << " violations, first: "
                                  << (violations.empty() ? "" : violations.front().message);
  EXPECT_EQ(data.mesh.connected_components().count, 1);
}

TEST_P(RealMeshFile, SurvivesMshToVtuAndMshRoundTripsUnchanged) {
  const RealMesh& expected = GetParam();
  SOFTCUT_EXTERNAL_FILE_OR_RETURN(file, expected.file);
  testing::ScratchFolder folder;
  const MeshFileData original = read_mesh(file);
  for (const char* name : {"copy.vtu", "copy.msh", "copy.vtk"}) {
    SCOPED_TRACE(name);
    write_mesh(folder.path() / name, original.mesh);
    const MeshFileData back = read_mesh(folder.path() / name);
    testing::expect_same_mesh(original.mesh, back.mesh);
    EXPECT_EQ(back.reoriented_tets, 0u);
    // The metrics the CLI prints are functions of the mesh alone, so they agree exactly.
    const fem::MeshQualityReport a = fem::measure_mesh_quality(original.mesh, original.mesh.rest_positions());
    const fem::MeshQualityReport b = fem::measure_mesh_quality(back.mesh, back.mesh.rest_positions());
    EXPECT_EQ(a.qar, b.qar);
    EXPECT_EQ(a.avg_d, b.avg_d);
  }
}

INSTANTIATE_TEST_SUITE_P(SharedData, RealMeshFile, ::testing::ValuesIn(kRealMeshes),
                         [](const ::testing::TestParamInfo<RealMesh>& info) {
                           std::string name = info.param.file;
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

// bar-2523.msh is the box 10 x 0.5 x 1: its tets must fill exactly volume 5. The sum of 2523
// tet volumes of size ~2e-3 carries rounding of order 1e-16 relative each; 1e-12 is ample.
TEST(RealMeshFile, BarFillsItsBox) {
  SOFTCUT_EXTERNAL_FILE_OR_RETURN(file, "ipc/bar-2523.msh");
  EXPECT_NEAR(read_mesh(file).mesh.total_volume(), 5.0, 5.0 * 1e-12);
}

TEST(ShippedMesh, KidneyLoadsValidAndHasAHullAndACore) {
  const MeshFileData data = read_mesh(testing::source_dir() / "scenes/meshes/kidney.msh");
  EXPECT_EQ(data.mesh.num_tets(), 3562u);
  EXPECT_EQ(data.mesh.num_nodes(), 910u);
  EXPECT_TRUE(data.mesh.validate().empty());
  EXPECT_EQ(data.mesh.connected_components().count, 1);
  std::size_t hull = 0;
  for (bool is_hull : data.mesh.hull_tet_flags()) hull += is_hull ? 1 : 0;
  EXPECT_GT(hull, 0u);
  EXPECT_LT(hull, data.mesh.num_tets()) << "the kidney needs a core for the hybrid cutter";
}

}  // namespace
}  // namespace softcut::scenes
