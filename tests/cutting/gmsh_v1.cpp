#include "gmsh_v1.h"

#include <fstream>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace softcut::cutting::testing {

fem::TetMesh read_gmsh_v1_tets(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("read_gmsh_v1_tets: cannot open " + path.string());
  auto fail = [&](const std::string& what) {
    throw std::runtime_error("read_gmsh_v1_tets: " + path.string() + ": " + what);
  };
  std::string token;
  while (in >> token && token != "$NOD") {}
  if (token != "$NOD") fail("no $NOD section");
  std::size_t count = 0;
  if (!(in >> count)) fail("no node count");
  fem::TetMesh mesh;
  std::unordered_map<long, fem::NodeId> node_of_id;
  for (std::size_t i = 0; i < count; ++i) {
    long id = 0;
    double x = 0, y = 0, z = 0;
    if (!(in >> id >> x >> y >> z)) fail("truncated node " + std::to_string(i));
    node_of_id[id] = mesh.add_node(fem::Vec3(x, y, z));
  }
  while (in >> token && token != "$ELM") {}
  if (token != "$ELM") fail("no $ELM section");
  if (!(in >> count)) fail("no element count");
  for (std::size_t i = 0; i < count; ++i) {
    long id = 0, type = 0, physical = 0, elementary = 0, nodes = 0;
    if (!(in >> id >> type >> physical >> elementary >> nodes)) fail("truncated element " + std::to_string(i));
    fem::TetNodes tet{};
    for (long k = 0; k < nodes; ++k) {
      long node = 0;
      if (!(in >> node)) fail("truncated element " + std::to_string(id));
      if (type == 4 && k < 4) {
        const auto found = node_of_id.find(node);
        if (found == node_of_id.end()) fail("element " + std::to_string(id) + " uses unknown node " + std::to_string(node));
        tet[static_cast<std::size_t>(k)] = found->second;
      }
    }
    if (type == 4 && nodes == 4) mesh.add_tet(tet);
  }
  return mesh;
}

}  // namespace softcut::cutting::testing
