#pragma once
// One reader per mesh file format, behind read_mesh(). Internal to softcut::scenes.

#include <filesystem>
#include <string>
#include <string_view>

#include "softcut/scenes/mesh_reader.h"

namespace softcut::scenes::detail {

// The whole file in memory; InputError if it cannot be opened or read.
std::string read_file_bytes(const std::filesystem::path& file);

// gmsh .msh of any supported version (sniffed from the header); `source` names the file.
MeshFileData read_gmsh(std::string_view bytes, const std::string& source);
// TetGen .node + .ele; `file` is either of the two.
MeshFileData read_tetgen(const std::filesystem::path& file);
// Medit ASCII .mesh.
MeshFileData read_medit(std::string_view bytes, const std::string& source);
// Legacy VTK .vtk and XML .vtu through VTK's readers.
MeshFileData read_vtk_legacy(const std::filesystem::path& file);
MeshFileData read_vtu(const std::filesystem::path& file);

}  // namespace softcut::scenes::detail
