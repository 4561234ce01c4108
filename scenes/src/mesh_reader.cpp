#include "softcut/scenes/mesh_reader.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <system_error>

#include "mesh_format_readers.h"

namespace softcut::scenes {
namespace detail {

std::string read_file_bytes(const std::filesystem::path& file) {
  std::error_code error;
  if (std::filesystem::is_directory(file, error))
    throw InputError(file.string(), "", "is a directory, not a mesh file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "", std::string("cannot open: ") + std::strerror(errno));
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(file.string(), "", "read error");
  return bytes;
}

}  // namespace detail

namespace {

MeshFileData read_by_extension(const std::filesystem::path& file) {
  std::string extension = file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".msh") return detail::read_gmsh(detail::read_file_bytes(file), file.string());
  if (extension == ".node" || extension == ".ele") return detail::read_tetgen(file);
  if (extension == ".mesh") return detail::read_medit(detail::read_file_bytes(file), file.string());
  if (extension == ".vtk") return detail::read_vtk_legacy(file);
  if (extension == ".vtu") return detail::read_vtu(file);
  throw InputError(file.string(), "",
                   "unknown mesh file extension " + (extension.empty() ? "(none)" : "'" + extension + "'") +
                       "; supported: .msh, .node/.ele, .vtk, .vtu, .mesh");
}

}  // namespace

MeshFileData read_mesh(const std::filesystem::path& file, const MeshReadOptions& options) {
  MeshFileData data = read_by_extension(file);
  if (data.misfit && options.require_fit) throw *data.misfit;
  return data;
}

}  // namespace softcut::scenes
