// softcut info MESH [--json]: what a researcher checks before simulating a mesh.

#include <nlohmann/json.hpp>

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "commands.h"
#include "softcut/fem/mesh_quality.h"
#include "softcut/scenes/mesh_reader.h"

namespace softcut::cli {
namespace {

struct MeshInfo {
  std::string file;
  scenes::MeshFileData data;
  fem::MeshQualityReport quality;
  std::vector<fem::MeshViolation> violations;
  int components = 0;
  std::size_t boundary_faces = 0;
  std::size_t hull_tets = 0;
  std::size_t surface_nodes = 0;
  double volume = 0.0;
};

MeshInfo gather(const std::string& file) {
  MeshInfo info{file, scenes::read_mesh(file), {}, {}, 0, 0, 0, 0, 0.0};
  const fem::TetMesh& mesh = info.data.mesh;
  info.quality = fem::measure_mesh_quality(mesh, mesh.rest_positions());
  info.violations = mesh.validate();
  info.components = mesh.connected_components().count;
  info.boundary_faces = mesh.num_boundary_faces();
  const std::vector<bool> hull = mesh.hull_tet_flags();
  info.hull_tets = static_cast<std::size_t>(std::count(hull.begin(), hull.end(), true));
  const std::vector<bool> surface = mesh.surface_node_flags();
  info.surface_nodes = static_cast<std::size_t>(std::count(surface.begin(), surface.end(), true));
  info.volume = mesh.total_volume();
  return info;
}

nlohmann::json to_json(const MeshInfo& info) {
  const auto& q = info.quality;
  nlohmann::json violations = nlohmann::json::array();
  for (const auto& v : info.violations)
    violations.push_back({{"kind", fem::to_string(v.kind)},
                          {"tets", v.tets},
                          {"nodes", v.nodes},
                          {"message", v.message}});
  nlohmann::json slivers = nlohmann::json::object();
  for (std::size_t k = 0; k < fem::kSliverDihedralThresholdsDeg.size(); ++k) {
    std::ostringstream key;
    key << "min_dihedral_below_" << fem::kSliverDihedralThresholdsDeg[k] << "_deg";
    slivers[key.str()] = q.tets_with_min_dihedral_below[k];
  }
  return {
      {"file", info.file},
      {"format", info.data.format},
      {"nodes", info.data.mesh.num_nodes()},
      {"tets", info.data.mesh.num_tets()},
      {"boundary_faces", info.boundary_faces},
      {"components", info.components},
      {"volume", info.volume},
      {"AvgD", q.avg_d},
      {"QAR", q.qar},
      {"min_dihedral_deg", q.min_dihedral_deg},
      {"max_dihedral_deg", q.max_dihedral_deg},
      {"min_mean_ratio", q.min_mean_ratio},
      {"max_radius_ratio", q.max_radius_ratio},
      {"max_edge_ratio", q.max_edge_ratio},
      {"volume_min", q.volume_min},
      {"volume_max", q.volume_max},
      {"volume_mean", q.volume_mean},
      {"inverted", q.inverted},
      {"slivers", slivers},
      {"hull_tets", info.hull_tets},
      {"core_tets", info.data.mesh.num_tets() - info.hull_tets},
      {"surface_nodes", info.surface_nodes},
      {"skipped_cells", info.data.skipped_cells},
      {"reoriented_tets", info.data.reoriented_tets},
      {"valid", info.violations.empty()},
      {"violations", violations},
  };
}

void print_text(const MeshInfo& info, std::ostream& out) {
  const auto& q = info.quality;
  const auto& mesh = info.data.mesh;
  auto row = [&](const char* label) -> std::ostream& {
    return out << "  " << std::left << std::setw(18) << label;
  };
  out << info.file << " (" << info.data.format << ")\n";
  row("nodes") << mesh.num_nodes() << "\n";
  row("tets") << mesh.num_tets() << "  (hull " << info.hull_tets << ", core "
              << mesh.num_tets() - info.hull_tets << ")\n";
  row("boundary faces") << info.boundary_faces << "\n";
  row("components") << info.components << "\n";
  row("volume") << std::setprecision(10) << info.volume << "\n";
  row("AvgD") << std::setprecision(6) << 100.0 * q.avg_d << " %\n";
  row("QAR") << q.qar << "\n";
  row("dihedral (deg)") << "min " << q.min_dihedral_deg << ", max " << q.max_dihedral_deg << "\n";
  row("tet volume") << "min " << q.volume_min << ", max " << q.volume_max << ", mean "
                    << q.volume_mean << "\n";
  row("slivers");
  for (std::size_t k = 0; k < fem::kSliverDihedralThresholdsDeg.size(); ++k)
    out << (k ? ", " : "") << q.tets_with_min_dihedral_below[k] << " under "
        << fem::kSliverDihedralThresholdsDeg[k] << " deg";
  out << "\n";
  if (info.data.skipped_cells || info.data.reoriented_tets)
    row("read notes") << info.data.skipped_cells << " non-tet cells skipped, "
                      << info.data.reoriented_tets << " tets re-oriented\n";
  row("valid") << (info.violations.empty() ? "yes" : "no") << "\n";
  constexpr std::size_t kShown = 20;
  for (std::size_t i = 0; i < info.violations.size() && i < kShown; ++i)
    out << "    " << fem::to_string(info.violations[i].kind) << ": "
        << info.violations[i].message << "\n";
  if (info.violations.size() > kShown)
    out << "    ... and " << info.violations.size() - kShown << " more (see --json)\n";
}

}  // namespace

int run_info(std::span<const std::string> args) {
  bool json = false;
  std::string file;
  for (const std::string& arg : args) {
    if (arg == "--json")
      json = true;
    else if (!arg.empty() && arg[0] == '-')
      throw UsageError{"info: unknown option '" + arg + "'"};
    else if (file.empty())
      file = arg;
    else
      throw UsageError{"info: takes one mesh file (got '" + file + "' and '" + arg + "')"};
  }
  if (file.empty()) throw UsageError{"info: missing MESH (usage: softcut info MESH [--json])"};
  const MeshInfo info = gather(file);
  if (json)
    std::cout << to_json(info).dump(2) << "\n";
  else
    print_text(info, std::cout);
  return kExitOk;
}

}  // namespace softcut::cli
