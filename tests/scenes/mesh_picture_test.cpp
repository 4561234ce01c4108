// PNG pictures through gnuplot: the surface view and the cut-away view of the shipped kidney are
// real PNG files, differ from each other, and bad arguments or a missing gnuplot are clear errors.

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "scratch_folder.h"
#include "softcut/scenes/mesh_picture.h"
#include "softcut/scenes/mesh_reader.h"
#include "test_data.h"

namespace softcut::scenes {
namespace {

using testing::read_text;

const fem::TetMesh& kidney() {
  static const fem::TetMesh mesh = read_mesh(testing::source_dir() / "scenes/meshes/kidney.msh").mesh;
  return mesh;
}

bool is_png(const std::string& bytes) { return bytes.rfind("\x89PNG\r\n\x1a\n", 0) == 0; }

TEST(MeshPicture, SurfaceAndCutAwayViewsArePngsThatDiffer) {
  testing::ScratchFolder folder;
  const auto surface = folder.path() / "surface.png";
  write_mesh_picture(surface, kidney(), {}, PictureOptions{});
  PictureOptions cut;
  cut.cut_away = CutAwayPlane{fem::Vec3(0, 0, 0), fem::Vec3(0, 0, 1)};
  cut.title = "kidney, cut away above z = 0";
  const auto cut_away = folder.path() / "cut-away.png";
  write_mesh_picture(cut_away, kidney(), {}, cut);
  const std::string a = read_text(surface), b = read_text(cut_away);
  EXPECT_TRUE(is_png(a));
  EXPECT_TRUE(is_png(b));
  // A lit 800 x 500 picture of 1206 triangles is tens of kilobytes; an empty frame is ~2 kB.
  EXPECT_GT(a.size(), 10000u);
  EXPECT_GT(b.size(), 10000u);
  EXPECT_NE(a, b);
  EXPECT_EQ(folder.entries(), (std::vector<std::string>{"cut-away.png", "surface.png"})) << "temporaries left";
}

TEST(MeshPicture, BadArgumentsAreRefusedBeforeDrawing) {
  testing::ScratchFolder folder;
  PictureOptions bad_color;
  bad_color.surface_color = "red'; system('rm -rf /";
  EXPECT_THROW(write_mesh_picture(folder.path() / "a.png", kidney(), {}, bad_color), std::invalid_argument);
  PictureOptions bad_size;
  bad_size.width = 0;
  EXPECT_THROW(write_mesh_picture(folder.path() / "a.png", kidney(), {}, bad_size), std::invalid_argument);
  const std::vector<fem::Vec3> too_few(3, fem::Vec3::Zero());
  EXPECT_THROW(write_mesh_picture(folder.path() / "a.png", kidney(), too_few), std::invalid_argument);
  std::vector<fem::Vec3> nan_positions(kidney().rest_positions().begin(), kidney().rest_positions().end());
  nan_positions[7].x() = std::nan("");
  EXPECT_THROW(write_mesh_picture(folder.path() / "a.png", kidney(), nan_positions), std::invalid_argument);
  EXPECT_TRUE(folder.entries().empty());
}

TEST(MeshPicture, MissingGnuplotIsAClearError) {
  testing::ScratchFolder folder;
  const std::string saved_path = std::getenv("PATH") ? std::getenv("PATH") : "";
  ::setenv("PATH", folder.path().c_str(), 1);
  try {
    write_mesh_picture(folder.path() / "a.png", kidney(), {});
    ADD_FAILURE() << "no error without gnuplot on the PATH";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("gnuplot-nox"), std::string::npos) << error.what();
  }
  ::setenv("PATH", saved_path.c_str(), 1);
  EXPECT_TRUE(folder.entries().empty());
}

}  // namespace
}  // namespace softcut::scenes
