#pragma once
// Test support: the tets of a gmsh v1 ASCII file ($NOD / $ELM sections; element type 4 = linear
// tet; other element types are skipped). Only for the external meshes of ../shared/data; the
// project's own mesh readers belong to softcut::scenes.

#include <filesystem>

#include "softcut/fem/tet_mesh.h"

namespace softcut::cutting::testing {

// Throws std::runtime_error naming the file and the problem (missing section, unknown node id,
// truncated element).
fem::TetMesh read_gmsh_v1_tets(const std::filesystem::path& path);

}  // namespace softcut::cutting::testing
