// softcut: the command-line front end. Exit codes: 0 ok, 2 bad input (message on stderr),
// 1 anything else.

#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "commands.h"
#include "softcut/scenes/input_error.h"

namespace {

constexpr const char* kHelp = R"(softcut - corotational FEM soft-tissue simulation with hybrid cutting

Usage:
  softcut info MESH [--json]   nodes, tets, boundary faces, components, volume, quality
                               (AvgD, QAR, min dihedral) and validity of a tet mesh
  softcut convert IN OUT       convert a tet mesh; OUT's extension picks the format
                               (.vtu, .vtk, .msh = gmsh 4.1)
  softcut run SCENE [--out DIR] [--set key.path=value]... [--quiet]
                               simulate a JSON scene; writes DIR/scene.pvd, DIR/frames/*.vtu,
                               DIR/metrics.csv and DIR/summary.json (DIR: out/<scene name>)
  softcut render MESH OUT.png [--cut-away PX,PY,PZ,NX,NY,NZ] [--view RX,RZ] [--size W,H] [--no-check]
                               a PNG picture of a mesh (by gnuplot); --cut-away keeps the tets
                               behind the plane and shows the inside; --no-check draws a frame
                               whose tets do not fit together (inverted ones), with a warning
  softcut validate SCENE [--set key.path=value]...
                               check a JSON scene and say what it would build
                               (e.g. --set cutter.variant=mes --set time.dt=0.005)
  softcut --help               this text
  softcut --version            the version

Mesh formats read: gmsh .msh (v1, 2.2 and 4.1, ASCII and binary), TetGen .node/.ele,
legacy VTK .vtk, VTK XML .vtu, Medit .mesh.

Exit codes: 0 ok, 2 bad input (the message names the file and place), 3 numerical failure in
softcut run (the last good state is the final frame), 130 run stopped by Ctrl-C, 1 any other
failure.
)";

}  // namespace

int main(int argc, char** argv) {
  using namespace softcut::cli;
  const std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (args.empty()) {
      std::cerr << kHelp;
      return kExitBadInput;
    }
    const std::string& command = args.front();
    const std::span<const std::string> rest(args.data() + 1, args.size() - 1);
    if (command == "--help" || command == "-h" || command == "help") {
      std::cout << kHelp;
      return kExitOk;
    }
    if (command == "--version") {
      std::cout << "softcut " << SOFTCUT_VERSION << "\n";
      return kExitOk;
    }
    if (command == "info") return run_info(rest);
    if (command == "convert") return run_convert(rest);
    if (command == "validate") return run_validate(rest);
    if (command == "run") return run_run(rest);
    if (command == "render") return run_render(rest);
    throw UsageError{"unknown command '" + command + "' (see softcut --help)"};
  } catch (const UsageError& error) {
    std::cerr << "softcut: " << error.message << "\n";
    return kExitBadInput;
  } catch (const softcut::scenes::InputError& error) {
    std::cerr << "softcut: " << error.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& error) {
    std::cerr << "softcut: error: " << error.what() << "\n";
    return kExitFailure;
  }
}
