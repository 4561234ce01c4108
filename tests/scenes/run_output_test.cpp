// The run output folder: frames, the ParaView collection that lists them, metrics.csv and
// summary.json, each readable at any moment of a run.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "scratch_folder.h"
#include "softcut/fem/mesh_generators.h"
#include "softcut/scenes/mesh_reader.h"
#include "softcut/scenes/run_output.h"

namespace softcut::scenes {
namespace {

using testing::read_text;

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t count = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++count;
  return count;
}

TEST(MetricsTable, WritesHeaderRowsAndEmptyFieldsForUnmeasuredValues) {
  MetricsTable table({"step", "time", "AvgD", "solver, iterations"});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  table.add_row(std::vector<double>{0, 0.0, 0.25, 3});
  table.add_row(std::vector<double>{1, 0.1, nan, 12});
  std::ostringstream csv;
  table.write_csv(csv);
  EXPECT_EQ(csv.str(), "step,time,AvgD,\"solver, iterations\"\n0,0,0.25,3\n1,0.1,,12\n");
  EXPECT_EQ(table.num_rows(), 2u);
  EXPECT_EQ(table.value(1, table.column("solver, iterations")), 12.0);
  EXPECT_THROW(table.add_row(std::vector<double>{1, 2}), std::invalid_argument);
  EXPECT_THROW(table.column("QAR"), std::invalid_argument);
  EXPECT_THROW(table.value(2, 0), std::out_of_range);
  EXPECT_THROW(MetricsTable({}), std::invalid_argument);
}

TEST(RunOutput, FramesAreListedInThePvdAsTheyAreWritten) {
  testing::ScratchFolder scratch;
  const fem::TetMesh mesh = fem::make_box_mesh(
      fem::BoxMeshSpec{.min_corner = fem::Vec3(0, 0, 0), .max_corner = fem::Vec3(1, 1, 1), .cells = {1, 1, 1}});
  RunOutput output(scratch.path() / "out");
  std::vector<fem::Vec3> positions(mesh.rest_positions().begin(), mesh.rest_positions().end());
  for (int frame = 0; frame < 3; ++frame) {
    for (auto& p : positions) p.z() -= 0.01;
    const auto file = output.write_frame(0.1 * frame, mesh, positions, {});
    EXPECT_EQ(file.filename().string(), "00000" + std::to_string(frame) + ".vtu");
    // After each frame the collection is complete and lists exactly the frames so far.
    const std::string pvd = read_text(output.pvd_file());
    EXPECT_EQ(count_of(pvd, "<DataSet "), static_cast<std::size_t>(frame + 1));
    EXPECT_NE(pvd.find("file=\"frames/00000" + std::to_string(frame) + ".vtu\""), std::string::npos) << pvd;
    const MeshFileData back = read_mesh(file);
    EXPECT_EQ(back.mesh.num_tets(), mesh.num_tets());
    EXPECT_EQ(back.mesh.rest_position(0).z(), positions[0].z());
  }
  EXPECT_EQ(output.num_frames(), 3u);

  MetricsTable table({"step", "time"});
  table.add_row(std::vector<double>{0, 0.0});
  output.write_metrics(table);
  output.write_summary(nlohmann::json{{"status", "completed"}, {"steps", 1}});
  EXPECT_EQ(read_text(output.metrics_file()), "step,time\n0,0\n");
  EXPECT_EQ(nlohmann::json::parse(read_text(output.summary_file()))["status"], "completed");

  // No temporary file is left anywhere in the folder.
  for (const auto& entry : std::filesystem::recursive_directory_iterator(output.folder()))
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << entry.path();
}

TEST(RunOutput, AFolderThatCannotBeMadeIsAnErrorNamingIt) {
  testing::ScratchFolder scratch;
  const auto blocker = scratch.write("not-a-folder", "a file where the output folder should go");
  try {
    RunOutput output(blocker / "out");
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("not-a-folder"), std::string::npos) << error.what();
  }
}

TEST(RunOutput, NonFiniteFrameTimeIsRefused) {
  testing::ScratchFolder scratch;
  const fem::TetMesh mesh = fem::make_box_mesh(
      fem::BoxMeshSpec{.min_corner = fem::Vec3(0, 0, 0), .max_corner = fem::Vec3(1, 1, 1), .cells = {1, 1, 1}});
  RunOutput output(scratch.path());
  EXPECT_THROW(output.write_frame(std::nan(""), mesh, {}, {}), std::invalid_argument);
  EXPECT_EQ(output.num_frames(), 0u);
  EXPECT_FALSE(std::filesystem::exists(output.pvd_file()));
}

}  // namespace
}  // namespace softcut::scenes
