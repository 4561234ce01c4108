// softcut convert IN OUT: any readable tet mesh to .vtu, .vtk or gmsh 4.1 .msh.

#include <iostream>

#include "commands.h"
#include "softcut/scenes/mesh_reader.h"
#include "softcut/scenes/mesh_writer.h"

namespace softcut::cli {

int run_convert(std::span<const std::string> args) {
  for (const std::string& arg : args)
    if (!arg.empty() && arg[0] == '-') throw UsageError{"convert: unknown option '" + arg + "'"};
  if (args.size() != 2) throw UsageError{"convert: usage: softcut convert IN OUT"};
  const scenes::MeshFileData data = scenes::read_mesh(args[0]);
  scenes::write_mesh(args[1], data.mesh);
  std::cout << "wrote " << args[1] << ": " << data.mesh.num_nodes() << " nodes, "
            << data.mesh.num_tets() << " tets\n";
  return kExitOk;
}

}  // namespace softcut::cli
