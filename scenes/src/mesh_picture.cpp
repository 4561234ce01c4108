#include "softcut/scenes/mesh_picture.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "softcut/scenes/atomic_file.h"

extern char** environ;

namespace softcut::scenes {
namespace {

std::atomic<unsigned long> work_folder_counter{0};

// A folder for gnuplot's input, removed on scope exit.
class WorkFolder {
 public:
  WorkFolder() {
    path_ = std::filesystem::temp_directory_path() /
            ("softcut-picture-" + std::to_string(::getpid()) + "-" + std::to_string(work_folder_counter.fetch_add(1)));
    std::filesystem::create_directories(path_);
  }
  ~WorkFolder() {
    if (std::getenv("SOFTCUT_KEEP_PICTURE_DATA") != nullptr) return;  // for debugging a picture
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  WorkFolder(const WorkFolder&) = delete;
  WorkFolder& operator=(const WorkFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// A gnuplot single-quoted string: a quote inside is written twice.
std::string gnuplot_string(const std::string& text) {
  std::string quoted(1, '\'');
  for (char c : text) {
    if (c == '\'') quoted.push_back('\'');
    quoted.push_back(c);
  }
  quoted.push_back('\'');
  return quoted;
}

void check_color(const std::string& color, const char* what) {
  static const std::regex hex_color("#[0-9a-fA-F]{6}");
  if (!std::regex_match(color, hex_color))
    throw std::invalid_argument(std::string("write_mesh_picture: ") + what + " '" + color + "' is not #RRGGBB");
}

// Runs `gnuplot script`, its output to `log`. Returns the exit status, or throws if it cannot start.
int run_gnuplot(const std::filesystem::path& script, const std::filesystem::path& log, const std::filesystem::path& target) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::string program = "gnuplot";
  std::string argument = script.string();
  char* argv[] = {program.data(), argument.data(), nullptr};
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0)
    throw std::runtime_error("cannot write " + target.string() + ": cannot run gnuplot (" + std::strerror(spawned) +
                             "); install Debian's gnuplot-nox (scripts/install-deps.sh does)");
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error("cannot write " + target.string() + ": waitpid failed");
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

}  // namespace

void write_mesh_picture(const std::filesystem::path& file, const fem::TetMesh& mesh,
                        std::span<const fem::Vec3> positions, const PictureOptions& options) {
  if (positions.empty()) positions = mesh.rest_positions();
  if (positions.size() != mesh.num_nodes())
    throw std::invalid_argument("write_mesh_picture: " + std::to_string(positions.size()) + " positions for " +
                                std::to_string(mesh.num_nodes()) + " nodes");
  if (options.width < 16 || options.height < 16 || options.width > 8192 || options.height > 8192)
    throw std::invalid_argument("write_mesh_picture: picture size must be 16 to 8192 pixels a side");
  check_color(options.surface_color, "surface_color");
  check_color(options.inside_color, "inside_color");
  for (const fem::Vec3& p : positions)
    if (!p.allFinite()) throw std::invalid_argument("write_mesh_picture: a position is not finite");

  // The tets drawn, and their boundary: a face drawn by exactly one kept tet.
  const auto kept = [&](fem::TetId tet) {
    if (!options.cut_away) return true;
    const fem::TetNodes& n = mesh.tet(tet);
    const fem::Vec3 centroid = 0.25 * (positions[n[0]] + positions[n[1]] + positions[n[2]] + positions[n[3]]);
    return (centroid - options.cut_away->point).dot(options.cut_away->normal) <= 0.0;
  };
  WorkFolder work;
  const auto surface_file = work.path() / "surface.dat";
  const auto inside_file = work.path() / "inside.dat";
  std::ofstream surface(surface_file), inside(inside_file);
  surface.precision(9);
  inside.precision(9);
  std::size_t surface_faces = 0, inside_faces = 0;
  Eigen::AlignedBox3d drawn;  // of the drawn corners, for equal axis ranges
  mesh.for_each_tet([&](fem::TetId tet, const fem::TetNodes& nodes) {
    if (!kept(tet)) return;
    for (int f = 0; f < 4; ++f) {
      const fem::TetId neighbor = mesh.neighbor_across_face(tet, f);
      const bool on_body_boundary = neighbor == fem::kInvalidTet;
      if (!on_body_boundary && kept(neighbor)) continue;
      std::ofstream& out = on_body_boundary ? surface : inside;
      (on_body_boundary ? surface_faces : inside_faces) += 1;
      for (int corner : fem::kLocalFaceVertices[static_cast<std::size_t>(f)]) {
        const fem::Vec3& p = positions[nodes[static_cast<std::size_t>(corner)]];
        drawn.extend(p);
        out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
      }
      out << '\n';
    }
  });
  // gnuplot refuses an empty data file: give an empty group one degenerate, invisible polygon.
  const fem::Vec3 anchor = positions.empty() ? fem::Vec3::Zero() : positions[0];
  for (auto* out : {&surface, &inside})
    if ((out == &surface ? surface_faces : inside_faces) == 0)
      for (int i = 0; i < 3; ++i) *out << anchor.x() << ' ' << anchor.y() << ' ' << anchor.z() << (i == 2 ? "\n\n" : "\n");
  surface.close();
  inside.close();
  if (!surface || !inside) throw std::runtime_error("cannot write " + file.string() + ": cannot write gnuplot data");

  AtomicFile atomic(file);
  const auto script_file = work.path() / "picture.gp";
  {
    std::ofstream script(script_file);
    script << "set terminal pngcairo size " << options.width << ',' << options.height << " enhanced\n"
           << "set output " << gnuplot_string(atomic.temporary().string()) << "\n"
           << "set view " << options.view_rotation_x << ',' << options.view_rotation_z << ',' << options.zoom << "\n";
    // Equal ranges on the three axes (a cube around what is drawn) keep the proportions; gnuplot's
    // own "set view equal xyz" draws nothing when the extents differ a lot (a piece cut off and
    // fallen far below the body).
    const fem::Vec3 centre = drawn.isEmpty() ? anchor : drawn.center();
    const double half = drawn.isEmpty() ? 1.0 : std::max(0.5 * drawn.sizes().maxCoeff(), 1e-12);
    const char* axes[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k)
      script << "set " << axes[k] << "range [" << centre[k] - half << ':' << centre[k] + half << "]\n";
    script << "set xyplane 0\n"
           << "unset border\nunset tics\nunset key\nunset colorbox\n"
           << "set pm3d depthorder border lc rgb '#402020' lw 0.2\n"
           << "set pm3d lighting primary 0.5 specular 0.15 spec2 0.3\n"
           << "set style fill solid 1.0 noborder\n";
    if (!options.title.empty()) script << "set title " << gnuplot_string(options.title) << "\n";
    script << "splot " << gnuplot_string(surface_file.string()) << " with polygons fc rgb '" << options.surface_color
           << "', " << gnuplot_string(inside_file.string()) << " with polygons fc rgb '" << options.inside_color << "'\n";
    if (!script) throw std::runtime_error("cannot write " + file.string() + ": cannot write the gnuplot script");
  }
  const auto log_file = work.path() / "gnuplot.log";
  if (const int status = run_gnuplot(script_file, log_file, file); status != 0) {
    std::ifstream log(log_file);
    std::stringstream text;
    text << log.rdbuf();
    throw std::runtime_error("cannot write " + file.string() + ": gnuplot failed with status " +
                             std::to_string(status) + ": " + text.str());
  }
  atomic.commit();
}

}  // namespace softcut::scenes
