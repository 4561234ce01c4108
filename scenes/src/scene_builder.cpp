#include "softcut/scenes/scene_builder.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "softcut/cutting/cutter_variant.h"
#include "softcut/fem/dirichlet_constraints.h"
#include "softcut/fem/mesh_generators.h"
#include "softcut/scenes/input_error.h"
#include "softcut/scenes/mesh_reader.h"

namespace softcut::scenes {
namespace {

struct LoadedMesh {
  fem::TetMesh mesh;
  std::vector<PhysicalGroup> groups;
};

std::string source_of(const Scene& scene) { return scene.file.empty() ? std::string("scene") : scene.file.string(); }

LoadedMesh load_mesh(const Scene& scene) {
  LoadedMesh loaded;
  struct Build {
    LoadedMesh& out;
    void operator()(const MeshFromFile& m) const {
      MeshFileData data = read_mesh(m.file);
      out.mesh = std::move(data.mesh);
      out.groups = std::move(data.physical_groups);
    }
    void operator()(const BoxMeshGenerator& m) const {
      out.mesh = fem::make_box_mesh(fem::BoxMeshSpec{m.min_corner, m.max_corner, m.cells});
    }
    void operator()(const BeamMeshGenerator& m) const { out.mesh = fem::make_beam_mesh(m.resolution); }
  };
  std::visit(Build{loaded}, scene.mesh.source);
  if (scene.mesh.scale != 1.0)
    for (std::size_t node = 0; node < loaded.mesh.num_nodes(); ++node) {
      const auto id = static_cast<fem::NodeId>(node);
      loaded.mesh.set_rest_position(id, scene.mesh.scale * loaded.mesh.rest_position(id));
    }
  const auto violations = loaded.mesh.validate();
  if (!violations.empty())
    throw InputError(source_of(scene), "mesh",
                     "the mesh is not valid for simulation (" + std::to_string(violations.size()) +
                         " violations; first: " + violations.front().message + "); see softcut info");
  return loaded;
}

std::vector<fem::NodeId> select_nodes(const Scene& scene, const LoadedMesh& loaded, const NodeSelection& selection,
                                      const std::string& path) {
  const fem::TetMesh& mesh = loaded.mesh;
  struct Select {
    const Scene& scene;
    const LoadedMesh& loaded;
    const std::string& path;
    std::vector<fem::NodeId> operator()(const BoxSelection& s) const {
      return fem::nodes_in_box(loaded.mesh, s.min_corner, s.max_corner);
    }
    std::vector<fem::NodeId> operator()(const HalfSpaceSelection& s) const {
      return fem::nodes_in_half_space(loaded.mesh, s.point, s.normal);
    }
    std::vector<fem::NodeId> operator()(const NodeListSelection& s) const {
      for (fem::NodeId node : s.nodes)
        if (static_cast<std::size_t>(node) >= loaded.mesh.num_nodes())
          throw InputError(source_of(scene), path + ".select.nodes",
                           "node " + std::to_string(node) + " does not exist (the mesh has " +
                               std::to_string(loaded.mesh.num_nodes()) + " nodes)");
      std::vector<fem::NodeId> nodes = s.nodes;
      std::sort(nodes.begin(), nodes.end());
      nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
      return nodes;
    }
    std::vector<fem::NodeId> operator()(const PhysicalGroupSelection& s) const {
      std::string known;
      for (const PhysicalGroup& group : loaded.groups) {
        if (group.name == s.name) return group.nodes;
        if (!group.name.empty()) known += (known.empty() ? "'" : ", '") + group.name + "'";
      }
      throw InputError(source_of(scene), path + ".select.physical_group",
                       "the mesh has no physical group '" + s.name + "'" +
                           (known.empty() ? std::string(" (it names none)") : "; it has " + known));
    }
  };
  std::vector<fem::NodeId> nodes = std::visit(Select{scene, loaded, path}, selection);
  // Only nodes that some tet uses carry mass; orphan nodes are never simulated.
  std::erase_if(nodes, [&](fem::NodeId node) { return mesh.tets_of_node(node).empty(); });
  if (nodes.empty()) throw InputError(source_of(scene), path + ".select", "selects no node of the mesh");
  return nodes;
}

}  // namespace

fem::TetMesh build_scene_mesh(const Scene& scene) { return load_mesh(scene).mesh; }

std::unique_ptr<coupling::Simulation> build_simulation(const Scene& scene) {
  LoadedMesh loaded = load_mesh(scene);
  coupling::SimulationSetup setup;
  setup.system.material = scene.material;
  setup.system.mass_model = scene.mass;
  setup.system.stiffness_mode = scene.stiffness;
  setup.system.element_model = scene.element_model;
  if (scene.damping) setup.system.damping = fem::RayleighDamping{(*scene.damping)[0], (*scene.damping)[1]};
  setup.system.loads.gravity = scene.gravity;
  switch (scene.fem_update) {
    case FemUpdate::local: setup.fem_update = coupling::FemUpdate::local; break;
    case FemUpdate::rebuild: setup.fem_update = coupling::FemUpdate::rebuild; break;
    case FemUpdate::verify: setup.fem_update = coupling::FemUpdate::verify; break;
  }
  for (const LoadSpec& load : scene.loads)
    for (fem::NodeId node : select_nodes(scene, loaded, load.select, load.path))
      setup.system.loads.nodal_forces.emplace_back(node, load.force);
  for (const ConstraintSpec& constraint : scene.constraints)
    setup.constraints.push_back(
        coupling::ConstraintSet{select_nodes(scene, loaded, constraint.select, constraint.path), constraint.velocity});

  setup.integrator = scene.integrator.type;
  setup.integrator_options.linear_solver = scene.solver.type;
  if (scene.integrator.newton_tolerance) setup.integrator_options.newton_tolerance = *scene.integrator.newton_tolerance;
  if (scene.integrator.max_newton_iterations)
    setup.integrator_options.max_newton_iterations = *scene.integrator.max_newton_iterations;
  if (scene.solver.tolerance) setup.integrator_options.linear_solver_options.relative_tolerance = *scene.solver.tolerance;
  if (scene.solver.max_iterations) setup.integrator_options.linear_solver_options.max_iterations = *scene.solver.max_iterations;
  if (scene.solver.preconditioner_refresh_growth)
    setup.integrator_options.linear_solver_options.preconditioner_refresh_growth =
        *scene.solver.preconditioner_refresh_growth;
  if (scene.solver.threads) setup.integrator_options.linear_solver_options.num_threads = *scene.solver.threads;
  if (scene.solver.parallel_min_rows)
    setup.integrator_options.linear_solver_options.parallel_min_rows = *scene.solver.parallel_min_rows;
  setup.dt = scene.time.dt;
  if (scene.probes) {
    setup.probe_energy = scene.probes->energy;
    setup.probe_quality = scene.probes->quality;
    setup.probe_inverted = scene.probes->inverted;
    setup.probe_condition = scene.probes->condition;
    setup.probe_lambda_max = scene.probes->lambda_max;
    setup.probe_every = scene.probes->every;
  }
  if (scene.cutter) {
    const CutterSpec& spec = *scene.cutter;
    const std::string variant(to_string(spec.variant));
    const auto& available = coupling::cutter_variants();
    if (std::find(available.begin(), available.end(), variant) == available.end()) {
      std::string names;
      for (const std::string& name : available) names += (names.empty() ? "'" : ", '") + name + "'";
      throw InputError(source_of(scene), "cutter.variant",
                       "the '" + variant + "' cutter is not built yet; the variants that run today are " + names +
                           " (e.g. --set cutter.variant=progressive-ss-shortcut)");
    }
    if (spec.snap_threshold != 0.0 && !cutting::Cutter::snaps(cutting::parse_cutter_variant(variant)))
      throw InputError(source_of(scene), "cutter.snap_threshold",
                       "snapping is not built yet for the '" + variant + "' cutter (it is for: " +
                           coupling::snapping_variant_names() + "); use 0 (e.g. --set cutter.snap_threshold=0)");
    std::optional<cutting::FaceRule> face_rule;
    if (spec.face_rule)
      face_rule = *spec.face_rule == CutterFaceRule::chord_midpoint ? cutting::FaceRule::chord_midpoint
                                                                    : cutting::FaceRule::quad_diagonal;
    if (face_rule == cutting::FaceRule::chord_midpoint &&
        cutting::Cutter::default_face_rule(cutting::parse_cutter_variant(variant)) !=
            cutting::FaceRule::chord_midpoint)
      throw InputError(source_of(scene), "cutter.face_rule",
                       "the symmetric patterns (chord-midpoint) are built only for progressive-ss, "
                       "progressive-ss-shortcut and hybrid, not for '" + variant +
                           "'; use quad-diagonal (e.g. --set cutter.face_rule=quad-diagonal)");
    coupling::CutterSetup cutter;
    cutter.variant = variant;
    cutter.snap_threshold = spec.snap_threshold;
    cutter.face_rule = face_rule;
    cutter.cut_current_shape = spec.cut_current_shape;
    cutter.blade_edge = spec.blade_points;
    for (const BladeKeyframe& k : spec.trajectory)
      cutter.keyframes.push_back(cutting::BladeKeyframe{
          k.time, k.position,
          Eigen::Quaterniond(Eigen::AngleAxisd(k.rotation_degrees * M_PI / 180.0, k.rotation_axis))});
    setup.cutter = std::move(cutter);
  }
  return std::make_unique<coupling::Simulation>(std::move(loaded.mesh), setup);
}

}  // namespace softcut::scenes
