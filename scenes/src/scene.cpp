#include "softcut/scenes/scene.h"

#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "softcut/fem/integrator.h"
#include "softcut/fem/linear_solver.h"
#include "softcut/scenes/json_reader.h"

namespace softcut::scenes {
namespace {

constexpr std::array<std::pair<std::string_view, fem::StiffnessMode>, 2> kStiffnessModes = {
    {{"warped", fem::StiffnessMode::warped}, {"exact-tangent", fem::StiffnessMode::exact_tangent}}};
constexpr std::array<std::pair<std::string_view, fem::ElementModel>, 2> kElementModels = {
    {{"corotational", fem::ElementModel::corotational}, {"linear", fem::ElementModel::linear}}};
constexpr std::array<std::pair<std::string_view, fem::MassModel>, 2> kMassModels = {
    {{"lumped", fem::MassModel::lumped}, {"consistent", fem::MassModel::consistent}}};
constexpr std::array<std::pair<std::string_view, CutterVariant>, 6> kCutterVariants = {
    {{"progressive-ss", CutterVariant::progressive_ss},
     {"progressive-ss-shortcut", CutterVariant::progressive_ss_shortcut},
     {"mes", CutterVariant::mes},
     {"hybrid", CutterVariant::hybrid},
     {"element-deletion", CutterVariant::element_deletion},
     {"nearest-node", CutterVariant::nearest_node}}};

constexpr std::array<std::pair<std::string_view, Pictures>, 3> kPictures = {
    {{"none", Pictures::none}, {"final", Pictures::final}, {"frames", Pictures::frames}}};

constexpr std::array<std::pair<std::string_view, CutterFaceRule>, 2> kFaceRules = {
    {{"chord-midpoint", CutterFaceRule::chord_midpoint}, {"quad-diagonal", CutterFaceRule::quad_diagonal}}};

constexpr std::array<std::pair<std::string_view, bool>, 2> kCutShapes = {{{"rest", false}, {"current", true}}};

constexpr std::array<std::pair<std::string_view, FemUpdate>, 3> kFemUpdates = {
    {{"local", FemUpdate::local}, {"rebuild", FemUpdate::rebuild}, {"verify", FemUpdate::verify}}};

constexpr long long kMaxSteps = 100'000'000;

Vec3 vec3(JsonObject& object, std::string_view key) {
  const auto v = object.numbers<3>(key);
  return Vec3(v[0], v[1], v[2]);
}

// A name from a registry (integrators, linear solvers), with the registry's names in the error.
std::string registered_name(JsonObject& object, std::string_view key, std::string fallback,
                            const std::vector<std::string>& names, std::string_view what) {
  std::string name = object.string_or(key, std::move(fallback));
  for (const std::string& known : names)
    if (known == name) return name;
  const std::vector<std::string_view> allowed(names.begin(), names.end());
  object.fail(key, unknown_name_problem(name, allowed, what));
}

MeshSpec read_mesh_spec(JsonObject mesh, const std::filesystem::path& base_folder) {
  MeshSpec spec;
  spec.scale = mesh.number_or("scale", 1.0, NumberRange::positive());
  if (mesh.has("file") && mesh.has("generator"))
    mesh.fail("", "give either \"file\" or \"generator\", not both");
  if (mesh.has("file")) {
    std::filesystem::path file = mesh.string("file");
    if (file.is_relative()) file = base_folder / file;
    std::error_code ignored;
    if (!std::filesystem::is_regular_file(file, ignored))
      mesh.fail("file", "no such mesh file: " + file.string());
    spec.source = MeshFromFile{file};
  } else if (mesh.has("generator")) {
    const std::string generator = mesh.string("generator");
    if (generator == "box") {
      BoxMeshGenerator box;
      box.min_corner = vec3(mesh, "min");
      box.max_corner = vec3(mesh, "max");
      if ((box.max_corner - box.min_corner).minCoeff() <= 0.0)
        mesh.fail("max", "must exceed \"min\" in every coordinate");
      const auto cells = mesh.numbers<3>("cells", NumberRange::closed(1, 1000));
      for (int k = 0; k < 3; ++k) {
        if (cells[k] != std::floor(cells[k])) mesh.fail("cells", "must hold integers in [1, 1000]");
        box.cells[k] = static_cast<int>(cells[k]);
      }
      spec.source = box;
    } else if (generator == "beam") {
      spec.source = BeamMeshGenerator{static_cast<int>(mesh.integer("resolution", 1, 64))};
    } else {
      mesh.fail("generator", "unknown generator '" + generator + "'; allowed: 'box' or 'beam'");
    }
  } else {
    mesh.fail("", "needs \"file\" (a mesh file) or \"generator\" ('box' or 'beam')");
  }
  mesh.finish();
  return spec;
}

NodeSelection read_selection(JsonObject select) {
  const int given = select.has("box") + select.has("half_space") + select.has("nodes") +
                    select.has("physical_group");
  if (given != 1)
    select.fail("", "must hold exactly one of \"box\", \"half_space\", \"nodes\", \"physical_group\"");
  NodeSelection selection;
  if (select.has("box")) {
    JsonObject box = select.object("box");
    BoxSelection s{vec3(box, "min"), vec3(box, "max")};
    if ((s.max_corner - s.min_corner).minCoeff() < 0.0) box.fail("max", "must be >= \"min\" in every coordinate");
    box.finish();
    selection = s;
  } else if (select.has("half_space")) {
    JsonObject half_space = select.object("half_space");
    HalfSpaceSelection s{vec3(half_space, "point"), vec3(half_space, "normal")};
    if (s.normal.norm() == 0.0) half_space.fail("normal", "must not be the zero vector");
    half_space.finish();
    selection = s;
  } else if (select.has("nodes")) {
    const std::vector<double> ids = select.number_list(
        "nodes", 1, std::numeric_limits<int>::max(), NumberRange::closed(0, std::numeric_limits<fem::NodeId>::max()));
    NodeListSelection s;
    for (double id : ids) {
      if (id != std::floor(id)) select.fail("nodes", "node ids must be integers");
      s.nodes.push_back(static_cast<fem::NodeId>(id));
    }
    selection = s;
  } else {
    selection = PhysicalGroupSelection{select.string("physical_group")};
  }
  select.finish();
  return selection;
}

CutterSpec read_cutter(JsonObject cutter) {
  CutterSpec spec;
  spec.variant = cutter.enumeration<CutterVariant>("variant", kCutterVariants);
  spec.snap_threshold = cutter.number_or("snap_threshold", 0.0, NumberRange::half_open(0.0, 0.5));
  if (cutter.has("face_rule")) spec.face_rule = cutter.enumeration<CutterFaceRule>("face_rule", kFaceRules);
  spec.cut_current_shape = cutter.enumeration_or<bool>("shape", false, kCutShapes);

  JsonObject blade = cutter.object("blade");
  const nlohmann::json& points = blade.value("points");
  if (!points.is_array() || points.size() < 2)
    blade.fail("points", "must be an array of at least two points [x, y, z]");
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::string where = "points[" + std::to_string(i) + "]";
    const nlohmann::json& p = points[i];
    if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() || !p[2].is_number())
      blade.fail(where, "must be a point [x, y, z] of three numbers");
    const Vec3 point(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
    if (!point.allFinite()) blade.fail(where, "must be finite");
    if (!spec.blade_points.empty() && (point - spec.blade_points.back()).norm() == 0.0)
      blade.fail(where, "repeats the previous point: a blade segment may not have zero length");
    spec.blade_points.push_back(point);
  }
  blade.finish();

  std::vector<JsonObject> keyframes = cutter.objects("trajectory", 2);
  for (JsonObject& keyframe : keyframes) {
    BladeKeyframe k;
    k.time = keyframe.number("time", NumberRange::non_negative());
    if (!spec.trajectory.empty() && k.time <= spec.trajectory.back().time)
      keyframe.fail("time", "keyframe times must increase strictly; the previous one is at " +
                                std::to_string(spec.trajectory.back().time));
    k.position = vec3(keyframe, "position");
    if (auto rotation = keyframe.optional_object("rotation")) {
      const Vec3 axis = vec3(*rotation, "axis");
      if (axis.norm() == 0.0) rotation->fail("axis", "must not be the zero vector");
      k.rotation_axis = axis.normalized();
      k.rotation_degrees = rotation->number("degrees");
      rotation->finish();
    }
    keyframe.finish();
    spec.trajectory.push_back(k);
  }
  cutter.finish();
  return spec;
}

Scene read_scene(const nlohmann::json& document, const std::string& source,
                 const std::filesystem::path& base_folder) {
  Scene scene;
  JsonObject root(document, source);
  scene.name = root.string_or("name", "");
  scene.description = root.string_or("description", "");
  scene.mesh = read_mesh_spec(root.object("mesh"), base_folder);

  JsonObject material = root.object("material");
  scene.material.youngs_modulus = material.number("youngs_modulus", NumberRange::positive());
  scene.material.poisson_ratio = material.number("poisson_ratio", NumberRange::open(-1.0, 0.5));
  scene.material.density = material.number("density", NumberRange::positive());
  scene.stiffness = material.enumeration_or<fem::StiffnessMode>("stiffness", fem::StiffnessMode::warped, kStiffnessModes);
  scene.mass = material.enumeration_or<fem::MassModel>("mass", fem::MassModel::lumped, kMassModels);
  scene.element_model =
      material.enumeration_or<fem::ElementModel>("model", fem::ElementModel::corotational, kElementModels);
  material.finish();

  if (auto damping = root.optional_object("damping")) {
    scene.damping = std::array<double, 2>{damping->number_or("mass", 0.0, NumberRange::non_negative()),
                                          damping->number_or("stiffness", 0.0, NumberRange::non_negative())};
    damping->finish();
  }
  if (root.has("gravity")) scene.gravity = vec3(root, "gravity");
  if (auto fem = root.optional_object("fem")) {
    scene.fem_update = fem->enumeration_or<FemUpdate>("update", FemUpdate::local, kFemUpdates);
    fem->finish();
  }

  if (root.has("constraints"))
    for (JsonObject& constraint : root.objects("constraints")) {
      ConstraintSpec spec{read_selection(constraint.object("select")), std::nullopt, constraint.path()};
      if (constraint.has("velocity")) spec.velocity = vec3(constraint, "velocity");
      constraint.finish();
      scene.constraints.push_back(std::move(spec));
    }
  if (root.has("loads"))
    for (JsonObject& load : root.objects("loads")) {
      LoadSpec spec{read_selection(load.object("select")), vec3(load, "force"), load.path()};
      load.finish();
      scene.loads.push_back(std::move(spec));
    }

  JsonObject time = root.object("time");
  scene.time.dt = time.number("dt", NumberRange::positive());
  scene.time.duration = time.number("duration", NumberRange::positive());
  if (scene.time.duration < scene.time.dt)
    time.fail("duration", "must be at least time.dt (" + std::to_string(scene.time.dt) + ")");
  if (scene.time.duration / scene.time.dt > static_cast<double>(kMaxSteps))
    time.fail("duration", "duration / dt exceeds " + std::to_string(kMaxSteps) + " steps");
  time.finish();

  if (auto integrator = root.optional_object("integrator")) {
    scene.integrator.type = registered_name(*integrator, "type", "backward-euler", fem::integrator_names(), "integrator");
    if (integrator->has("newton_tolerance"))
      scene.integrator.newton_tolerance = integrator->number("newton_tolerance", NumberRange::positive());
    if (integrator->has("max_newton_iterations"))
      scene.integrator.max_newton_iterations = static_cast<int>(integrator->integer("max_newton_iterations", 1, 10000));
    integrator->finish();
  }
  if (scene.damping && (*scene.damping)[1] != 0.0 &&
      !fem::make_integrator(scene.integrator.type)->supports_stiffness_damping())
    root.object("damping").fail("stiffness", "the '" + scene.integrator.type +
                                                 "' integrator (explicit) has no stiffness-proportional damping; use 0, "
                                                 "or an implicit integrator such as backward-euler");
  if (auto solver = root.optional_object("solver")) {
    scene.solver.type = registered_name(*solver, "type", "cholmod", fem::linear_solver_names(), "linear solver");
    if (solver->has("tolerance")) scene.solver.tolerance = solver->number("tolerance", NumberRange::positive());
    if (solver->has("max_iterations"))
      scene.solver.max_iterations = static_cast<int>(solver->integer("max_iterations", 0, 100'000'000));
    if (solver->has("preconditioner_refresh_growth"))
      scene.solver.preconditioner_refresh_growth =
          solver->number("preconditioner_refresh_growth", NumberRange::non_negative());
    if (solver->has("threads")) scene.solver.threads = static_cast<int>(solver->integer("threads", 0, 64));
    if (solver->has("parallel_min_rows"))
      scene.solver.parallel_min_rows = static_cast<int>(solver->integer("parallel_min_rows", 0, 1'000'000'000));
    solver->finish();
  }
  if (auto cutter = root.optional_object("cutter")) scene.cutter = read_cutter(*cutter);
  if (auto probes = root.optional_object("probes")) {
    ProbeSpec spec;
    spec.energy = probes->boolean_or("energy", false);
    spec.quality = probes->boolean_or("quality", false);
    spec.inverted = probes->boolean_or("inverted", false);
    spec.condition = probes->boolean_or("condition", false);
    spec.lambda_max = probes->boolean_or("lambda_max", false);
    spec.every = static_cast<int>(probes->integer_or("every", 1, 1, 1'000'000));
    probes->finish();
    scene.probes = spec;
  }
  if (auto output = root.optional_object("output")) {
    scene.output.frames = output->boolean_or("frames", true);
    scene.output.frames_every = static_cast<int>(output->integer_or("frames_every", 1, 1, 1'000'000));
    scene.output.pictures = output->enumeration_or<Pictures>("pictures", Pictures::none, kPictures);
    if (output->has("picture_view")) scene.output.picture_view = output->numbers<2>("picture_view", NumberRange::closed(-360, 360));
    output->finish();
  }
  root.finish();
  return scene;
}

}  // namespace

std::string_view to_string(CutterVariant variant) {
  for (const auto& [name, value] : kCutterVariants)
    if (value == variant) return name;
  return "unknown";
}

long long Scene::num_steps() const {
  return std::max(1LL, std::llround(time.duration / time.dt));
}

Scene load_scene_text(std::string_view text, const std::string& source,
                      const std::filesystem::path& base_folder, std::span<const std::string> overrides) {
  nlohmann::json document = parse_json_text(text, source);
  for (const std::string& assignment : overrides) apply_override(document, assignment, "--set");
  return read_scene(document, source, base_folder);
}

Scene load_scene(const std::filesystem::path& file, std::span<const std::string> overrides) {
  nlohmann::json document = parse_json_file(file);
  for (const std::string& assignment : overrides) apply_override(document, assignment, "--set");
  Scene scene = read_scene(document, file.string(), file.parent_path());
  scene.file = file;
  return scene;
}

}  // namespace softcut::scenes
