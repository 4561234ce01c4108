#pragma once
// From a Scene to a running Simulation: loads or generates the mesh, resolves node selections
// (boxes, half-spaces, node lists, physical groups) into Dirichlet sets and loads, and maps the
// scene's choices onto the FEM's options. Errors name the scene file and the JSON path.

#include <memory>

#include "softcut/coupling/simulation.h"
#include "softcut/scenes/scene.h"

namespace softcut::scenes {

// The mesh the scene declares, scaled. Throws InputError for a bad mesh file.
fem::TetMesh build_scene_mesh(const Scene& scene);

// Everything the scene declares, built. Throws InputError for a selection that selects no node,
// an unknown physical group, a node id out of range, or an invalid mesh.
std::unique_ptr<coupling::Simulation> build_simulation(const Scene& scene);

}  // namespace softcut::scenes
