// softcut validate SCENE [--set key.path=value]...: reads and checks a scene without running it,
// and says what it would build.

#include <iostream>
#include <string>
#include <vector>

#include "commands.h"
#include "softcut/scenes/scene.h"

namespace softcut::cli {
namespace {

std::string describe_mesh(const scenes::MeshSpec& mesh) {
  struct Describe {
    std::string operator()(const scenes::MeshFromFile& m) const { return m.file.string(); }
    std::string operator()(const scenes::BoxMeshGenerator& m) const {
      return "box generator, " + std::to_string(m.cells[0]) + " x " + std::to_string(m.cells[1]) + " x " +
             std::to_string(m.cells[2]) + " cells";
    }
    std::string operator()(const scenes::BeamMeshGenerator& m) const {
      return "beam generator, resolution " + std::to_string(m.resolution);
    }
  };
  return std::visit(Describe{}, mesh.source);
}

}  // namespace

std::vector<std::string> take_overrides(std::span<const std::string> args, std::vector<std::string>& positional) {
  std::vector<std::string> overrides;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--set") {
      if (i + 1 == args.size()) throw UsageError{"--set needs key.path=value"};
      overrides.push_back(args[++i]);
    } else if (arg.rfind("--set=", 0) == 0) {
      overrides.push_back(arg.substr(6));
    } else if (!arg.empty() && arg[0] == '-') {
      throw UsageError{"unknown option '" + arg + "'"};
    } else {
      positional.push_back(arg);
    }
  }
  return overrides;
}

int run_validate(std::span<const std::string> args) {
  std::vector<std::string> positional;
  const std::vector<std::string> overrides = take_overrides(args, positional);
  if (positional.size() != 1) throw UsageError{"validate: usage: softcut validate SCENE [--set key.path=value]..."};
  const scenes::Scene scene = scenes::load_scene(positional[0], overrides);
  std::cout << positional[0] << ": valid scene" << (scene.name.empty() ? "" : " '" + scene.name + "'") << "\n"
            << "  mesh        " << describe_mesh(scene.mesh) << "\n"
            << "  material    E " << scene.material.youngs_modulus << " Pa, nu " << scene.material.poisson_ratio
            << ", rho " << scene.material.density << " kg/m^3\n"
            << "  time        " << scene.num_steps() << " steps of " << scene.time.dt << " s\n"
            << "  integrator  " << scene.integrator.type << ", solver " << scene.solver.type << "\n"
            << "  constraints " << scene.constraints.size() << ", loads " << scene.loads.size() << "\n";
  if (scene.cutter)
    std::cout << "  cutter      " << scenes::to_string(scene.cutter->variant) << ", snap threshold "
              << scene.cutter->snap_threshold << ", " << scene.cutter->blade_points.size() << "-point blade, "
              << scene.cutter->trajectory.size() << " keyframes\n";
  else
    std::cout << "  cutter      none\n";
  return kExitOk;
}

}  // namespace softcut::cli
