#include "softcut/scenes/mesh_writer.h"

#include <algorithm>
#include <cctype>
#include <string>

#include "softcut/scenes/input_error.h"

namespace softcut::scenes {

void write_mesh(const std::filesystem::path& file, const fem::TetMesh& mesh) {
  std::string extension = file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".vtu") return write_vtu(file, mesh);
  if (extension == ".msh") return write_msh41(file, mesh);
  if (extension == ".vtk") return write_vtk_legacy(file, mesh);
  throw InputError(file.string(), "",
                   "unknown output mesh extension " +
                       (extension.empty() ? "(none)" : "'" + extension + "'") +
                       "; supported: .vtu, .msh, .vtk");
}

}  // namespace softcut::scenes
