// softcut render MESH OUT.png [--cut-away PX,PY,PZ,NX,NY,NZ] [--view RX,RZ] [--size W,H] [--no-check]:
// a PNG picture of a mesh at rest, drawn by gnuplot (mesh_picture.h). --no-check draws a mesh whose
// tets do not fit together (a deformed frame of `softcut run` with inverted tets folded over their
// neighbours), which the reader refuses otherwise; the problem is printed as a warning.

#include <charconv>
#include <iostream>
#include <string>
#include <vector>

#include "commands.h"
#include "softcut/scenes/mesh_picture.h"
#include "softcut/scenes/mesh_reader.h"

namespace softcut::cli {
namespace {

std::vector<double> numbers(const std::string& option, const std::string& text, std::size_t count) {
  std::vector<double> values;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    double value = 0.0;
    const auto [end, error] = std::from_chars(item.data(), item.data() + item.size(), value);
    if (item.empty() || error != std::errc() || end != item.data() + item.size())
      throw UsageError{"render: " + option + " expects " + std::to_string(count) + " comma-separated numbers, got '" + text + "'"};
    values.push_back(value);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (values.size() != count)
    throw UsageError{"render: " + option + " expects " + std::to_string(count) + " numbers, got " + std::to_string(values.size())};
  return values;
}

}  // namespace

int run_render(std::span<const std::string> args) {
  std::vector<std::string> positional;
  scenes::PictureOptions options;
  scenes::MeshReadOptions read_options;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    const auto value = [&]() -> const std::string& {
      if (i + 1 == args.size()) throw UsageError{"render: " + arg + " needs a value"};
      return args[++i];
    };
    if (arg == "--no-check") {
      read_options.require_fit = false;
    } else if (arg == "--cut-away") {
      const auto v = numbers(arg, value(), 6);
      options.cut_away = scenes::CutAwayPlane{fem::Vec3(v[0], v[1], v[2]), fem::Vec3(v[3], v[4], v[5])};
      if (options.cut_away->normal.norm() == 0.0) throw UsageError{"render: --cut-away normal is the zero vector"};
    } else if (arg == "--view") {
      const auto v = numbers(arg, value(), 2);
      options.view_rotation_x = v[0];
      options.view_rotation_z = v[1];
    } else if (arg == "--size") {
      const auto v = numbers(arg, value(), 2);
      options.width = static_cast<int>(v[0]);
      options.height = static_cast<int>(v[1]);
      if (options.width < 16 || options.height < 16 || options.width > 8192 || options.height > 8192)
        throw UsageError{"render: --size must be 16 to 8192 pixels a side"};
    } else if (!arg.empty() && arg[0] == '-') {
      throw UsageError{"render: unknown option '" + arg + "'"};
    } else {
      positional.push_back(arg);
    }
  }
  if (positional.size() != 2)
    throw UsageError{"render: usage: softcut render MESH OUT.png [--cut-away PX,PY,PZ,NX,NY,NZ] [--view RX,RZ] "
                     "[--size W,H] [--no-check]"};
  const scenes::MeshFileData data = scenes::read_mesh(positional[0], read_options);
  if (data.misfit) std::cerr << "softcut render: warning (--no-check): " << data.misfit->what() << "\n";
  options.title = std::filesystem::path(positional[0]).filename().string();
  scenes::write_mesh_picture(positional[1], data.mesh, {}, options);
  std::cout << "wrote " << positional[1] << "\n";
  return kExitOk;
}

}  // namespace softcut::cli
