// gmsh 4.1 ASCII writer (gmsh reference manual, "MSH file format version 4.1").

#include <algorithm>
#include <array>
#include <charconv>
#include <limits>
#include <ostream>
#include <stdexcept>
#include <string>

#include "softcut/scenes/atomic_file.h"
#include "softcut/scenes/mesh_writer.h"

namespace softcut::scenes {
namespace {

// Shortest decimal that reads back as the same double.
void write_double(std::ostream& out, double value) {
  std::array<char, 32> buffer;
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  out.write(buffer.data(), result.ptr - buffer.data());
}

}  // namespace

void write_msh41(const std::filesystem::path& file, const fem::TetMesh& mesh) {
  const std::span<const fem::Vec3> positions = mesh.rest_positions();
  for (std::size_t node = 0; node < positions.size(); ++node)
    if (!positions[node].allFinite())
      throw std::invalid_argument("write_msh41: node " + std::to_string(node) +
                                  " has a non-finite position");
  write_file_atomically(file, [&](std::ostream& out) {
    constexpr int kVolumeTag = 1;
    fem::Vec3 low = fem::Vec3::Constant(0.0), high = fem::Vec3::Constant(0.0);
    if (!positions.empty()) {
      low = high = positions.front();
      for (const fem::Vec3& p : positions) {
        low = low.cwiseMin(p);
        high = high.cwiseMax(p);
      }
    }
    out << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
    // One volume entity holding everything: "volumeTag minX minY minZ maxX maxY maxZ
    // numPhysicalTags numBoundingSurfaces".
    out << "$Entities\n0 0 0 1\n" << kVolumeTag;
    for (int axis = 0; axis < 3; ++axis) { out << ' '; write_double(out, low[axis]); }
    for (int axis = 0; axis < 3; ++axis) { out << ' '; write_double(out, high[axis]); }
    out << " 0 0\n$EndEntities\n";

    const std::size_t node_count = positions.size();
    out << "$Nodes\n1 " << node_count << " 1 " << node_count << "\n";
    out << "3 " << kVolumeTag << " 0 " << node_count << "\n";
    for (std::size_t node = 0; node < node_count; ++node) out << node + 1 << '\n';
    for (const fem::Vec3& p : positions) {
      write_double(out, p.x());
      out << ' ';
      write_double(out, p.y());
      out << ' ';
      write_double(out, p.z());
      out << '\n';
    }
    out << "$EndNodes\n";

    const std::size_t tet_count = mesh.num_tets();
    constexpr int kGmshLinearTet = 4;
    out << "$Elements\n1 " << tet_count << " 1 " << tet_count << "\n";
    out << "3 " << kVolumeTag << ' ' << kGmshLinearTet << ' ' << tet_count << "\n";
    std::size_t element = 0;
    mesh.for_each_tet([&](fem::TetId, const fem::TetNodes& nodes) {
      out << ++element;
      for (fem::NodeId node : nodes) out << ' ' << node + 1;
      out << '\n';
    });
    out << "$EndElements\n";
  });
}

}  // namespace softcut::scenes
