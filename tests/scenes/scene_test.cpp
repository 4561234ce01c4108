// Scene files: the shipped scenes load, every key is read into the Scene, overrides apply, and each
// kind of bad scene gives an error naming the file and the JSON path.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "scratch_folder.h"
#include "softcut/scenes/scene.h"
#include "test_data.h"

namespace softcut::scenes {
namespace {

using testing::expect_input_error;

// The smallest valid scene; tests add or break one key at a time.
const std::string kMinimal = R"({
  "mesh": {"generator": "box", "min": [0, 0, 0], "max": [1, 1, 1], "cells": [2, 2, 2]},
  "material": {"youngs_modulus": 1e4, "poisson_ratio": 0.45, "density": 1000},
  "time": {"dt": 0.01, "duration": 0.1}
})";

Scene load(const std::string& text, std::vector<std::string> overrides = {}) {
  return load_scene_text(text, "scene.json", testing::source_dir() / "scenes", overrides);
}

TEST(Scene, MinimalSceneBuildsOnlyWhatItDeclares) {
  const Scene scene = load(kMinimal);
  EXPECT_TRUE(std::holds_alternative<BoxMeshGenerator>(scene.mesh.source));
  EXPECT_EQ(scene.material.youngs_modulus, 1e4);
  EXPECT_EQ(scene.num_steps(), 10);
  EXPECT_FALSE(scene.cutter.has_value());
  EXPECT_FALSE(scene.probes.has_value());
  EXPECT_FALSE(scene.damping.has_value());
  EXPECT_TRUE(scene.constraints.empty());
  EXPECT_EQ(scene.gravity, Vec3::Zero());
  EXPECT_EQ(scene.integrator.type, "backward-euler");
  EXPECT_EQ(scene.solver.type, "cholmod");
  EXPECT_EQ(scene.fem_update, FemUpdate::local);
  EXPECT_EQ(load(kMinimal, {"fem.update=rebuild"}).fem_update, FemUpdate::rebuild);
}

TEST(Scene, ASceneUsingEveryKeyReadsThemAll) {
  const Scene scene = load(R"({
    "name": "all", "description": "every key",
    "mesh": {"file": "meshes/kidney.msh", "scale": 2},
    "material": {"youngs_modulus": 3000, "poisson_ratio": 0.49, "density": 1050,
                 "stiffness": "exact-tangent", "mass": "consistent", "model": "linear"},
    "damping": {"mass": 0.5, "stiffness": 0.01},
    "gravity": [0, -9.81, 0],
    "fem": {"update": "verify"},
    "constraints": [{"select": {"box": {"min": [-1, -1, -1], "max": [0, 1, 1]}}},
                    {"select": {"half_space": {"point": [0, 0, 0], "normal": [0, 0, 1]}}, "velocity": [0, 0, 0.01]},
                    {"select": {"nodes": [0, 5, 7]}},
                    {"select": {"physical_group": "capsule"}}],
    "loads": [{"select": {"nodes": [3]}, "force": [0, 0, -1]}],
    "time": {"dt": 0.002, "duration": 0.5},
    "integrator": {"type": "backward-euler-newton", "newton_tolerance": 1e-9, "max_newton_iterations": 12},
    "solver": {"type": "pcg-jacobi", "tolerance": 1e-6, "max_iterations": 500, "preconditioner_refresh_growth": 2,
               "threads": 2, "parallel_min_rows": 100},
    "cutter": {"variant": "progressive-ss-shortcut", "snap_threshold": 0.05, "shape": "current",
               "blade": {"points": [[0, 0, -1], [0, 0, 0], [0.1, 0, 1]]},
               "trajectory": [{"time": 0, "position": [0, -1, 0]},
                              {"time": 0.5, "position": [0, 1, 0], "rotation": {"axis": [0, 0, 2], "degrees": 30}}]},
    "probes": {"energy": true, "quality": true, "inverted": true, "condition": true, "lambda_max": true, "every": 5},
    "output": {"frames": false, "frames_every": 3, "pictures": "frames", "picture_view": [10, 20]}
  })");
  EXPECT_EQ(scene.name, "all");
  ASSERT_TRUE(std::holds_alternative<MeshFromFile>(scene.mesh.source));
  EXPECT_EQ(std::get<MeshFromFile>(scene.mesh.source).file, testing::source_dir() / "scenes/meshes/kidney.msh");
  EXPECT_EQ(scene.mesh.scale, 2.0);
  EXPECT_EQ(scene.stiffness, fem::StiffnessMode::exact_tangent);
  EXPECT_EQ(scene.element_model, fem::ElementModel::linear);
  EXPECT_EQ(scene.mass, fem::MassModel::consistent);
  ASSERT_TRUE(scene.damping.has_value());
  EXPECT_EQ((*scene.damping)[1], 0.01);
  EXPECT_EQ(scene.gravity, Vec3(0, -9.81, 0));
  EXPECT_EQ(scene.fem_update, FemUpdate::verify);
  ASSERT_EQ(scene.constraints.size(), 4u);
  EXPECT_TRUE(std::holds_alternative<BoxSelection>(scene.constraints[0].select));
  EXPECT_EQ(scene.constraints[1].velocity.value(), Vec3(0, 0, 0.01));
  EXPECT_EQ(std::get<NodeListSelection>(scene.constraints[2].select).nodes, (std::vector<fem::NodeId>{0, 5, 7}));
  EXPECT_EQ(std::get<PhysicalGroupSelection>(scene.constraints[3].select).name, "capsule");
  EXPECT_EQ(scene.constraints[3].path, "constraints[3]");
  ASSERT_EQ(scene.loads.size(), 1u);
  EXPECT_EQ(scene.loads[0].force, Vec3(0, 0, -1));
  EXPECT_EQ(scene.num_steps(), 250);
  EXPECT_EQ(scene.integrator.max_newton_iterations.value(), 12);
  EXPECT_EQ(scene.solver.type, "pcg-jacobi");
  EXPECT_EQ(scene.solver.max_iterations.value(), 500);
  EXPECT_EQ(scene.solver.preconditioner_refresh_growth.value(), 2.0);
  EXPECT_EQ(scene.solver.threads.value(), 2);
  EXPECT_EQ(scene.solver.parallel_min_rows.value(), 100);
  ASSERT_TRUE(scene.cutter.has_value());
  EXPECT_EQ(scene.cutter->variant, CutterVariant::progressive_ss_shortcut);
  EXPECT_EQ(scene.cutter->blade_points.size(), 3u);
  EXPECT_TRUE(scene.cutter->cut_current_shape);
  ASSERT_EQ(scene.cutter->trajectory.size(), 2u);
  EXPECT_EQ(scene.cutter->trajectory[1].rotation_axis, Vec3(0, 0, 1));
  EXPECT_EQ(scene.cutter->trajectory[1].rotation_degrees, 30.0);
  ASSERT_TRUE(scene.probes.has_value());
  EXPECT_TRUE(scene.probes->lambda_max);
  EXPECT_EQ(scene.probes->every, 5);
  EXPECT_FALSE(scene.output.frames);
  EXPECT_EQ(scene.output.frames_every, 3);
  EXPECT_EQ(scene.output.pictures, Pictures::frames);
  EXPECT_EQ(scene.output.picture_view[1], 20.0);
}

TEST(Scene, OverridesUseTheDocumentedKeyNames) {
  const std::string with_cutter = R"({
    "mesh": {"file": "meshes/kidney.msh"},
    "material": {"youngs_modulus": 1e4, "poisson_ratio": 0.45, "density": 1000},
    "time": {"dt": 0.01, "duration": 1},
    "cutter": {"variant": "hybrid", "blade": {"points": [[0, 0, 0], [0, 0, 1]]},
               "trajectory": [{"time": 0, "position": [0, 0, 0]}, {"time": 1, "position": [1, 0, 0]}]}
  })";
  const Scene scene = load(with_cutter, {"cutter.variant=mes", "cutter.snap_threshold=0.15", "time.dt=0.005",
                                         "solver.type=eigen-ldlt", "integrator.type=symplectic-euler",
                                         "mesh.file=meshes/kidney.msh"});
  EXPECT_EQ(scene.cutter->variant, CutterVariant::mes);
  EXPECT_EQ(scene.cutter->snap_threshold, 0.15);
  EXPECT_FALSE(scene.cutter->face_rule.has_value());  // unset: the variant's own
  EXPECT_EQ(load(with_cutter, {"cutter.face_rule=quad-diagonal"}).cutter->face_rule, CutterFaceRule::quad_diagonal);
  EXPECT_EQ(load(with_cutter, {"cutter.face_rule=chord-midpoint"}).cutter->face_rule, CutterFaceRule::chord_midpoint);
  expect_input_error([&] { load(with_cutter, {"cutter.face_rule=midpoint"}); }, {"cutter.face_rule:", "unknown value"});
  EXPECT_EQ(scene.time.dt, 0.005);
  EXPECT_EQ(scene.solver.type, "eigen-ldlt");
  EXPECT_EQ(scene.integrator.type, "symplectic-euler");
  // A bad override value is reported at its JSON path, like a bad file value.
  expect_input_error([&] { load(with_cutter, {"time.dt=-1"}); }, {"scene.json:time.dt:", "must be > 0"});
  expect_input_error([&] { load(with_cutter, {"cutter.variant=ss"}); }, {"cutter.variant:", "unknown value 'ss'"});
  expect_input_error([&] { load(with_cutter, {"cutter.variant=mse"}); }, {"did you mean 'mes'?"});
  expect_input_error([&] { load(with_cutter, {"time.dtt=1"}); }, {"time.dtt:", "unknown key", "did you mean 'dt'?"});
  expect_input_error([&] { load(with_cutter, {"time"}); }, {"--set:time:", "key.path=value"});
}

TEST(Scene, BadScenesNameThePathAndTheAllowedValues) {
  const auto bad = [](const std::string& override_text, std::initializer_list<std::string_view> parts) {
    expect_input_error([&] { load(kMinimal, {override_text}); }, parts);
  };
  bad("material.poisson_ratio=0.5", {"material.poisson_ratio:", "in (-1, 0.5)", "got 0.5"});
  bad("material.youngs_modulus=0", {"material.youngs_modulus:", "> 0"});
  bad("material.density=\"heavy\"", {"material.density:", "a number", "a string"});
  bad("material.stiffness=corotated", {"material.stiffness:", "'warped' or 'exact-tangent'"});
  bad("time.dt=0", {"time.dt:", "> 0"});
  bad("time.duration=0.001", {"time.duration:", "at least time.dt"});
  bad("integrator.type=rk4", {"integrator.type:", "unknown integrator 'rk4'", "backward-euler"});
  bad("solver.type=cholmd", {"solver.type:", "unknown linear solver 'cholmd'", "did you mean 'cholmod'?"});
  bad("solver.preconditioner_refresh_growth=-1", {"solver.preconditioner_refresh_growth:", ">= 0"});
  bad("gravity=[0, -9.81]", {"gravity:", "array of 3 numbers"});
  bad("mesh.cells=[2, 0, 2]", {"mesh.cells[1]:", "in [1, 1000]"});
  bad("mesh.max=[1, 0, 1]", {"mesh.max:", "must exceed"});
  bad("mesh.generator=sphere", {"mesh.generator:", "unknown generator 'sphere'"});
  bad("mesh.file=absent.msh", {"mesh:", "either \"file\" or \"generator\""});
  bad("constraints=[{\"select\": {}}]", {"constraints[0].select:", "exactly one of"});
  bad("constraints=[{\"select\": {\"box\": {\"min\": [0, 0, 0]}}}]", {"constraints[0].select.box.max:", "required"});
  bad("constraints=[{\"select\": {\"half_space\": {\"point\": [0, 0, 0], \"normal\": [0, 0, 0]}}}]",
      {"constraints[0].select.half_space.normal:", "zero vector"});
  bad("constraints=[{\"select\": {\"nodes\": [1.5]}}]", {"constraints[0].select.nodes:", "integers"});
  bad("constraints=[{\"select\": {\"nodes\": [1]}, \"speed\": 1}]", {"constraints[0].speed:", "unknown key"});
  bad("loads=[{\"select\": {\"nodes\": [1]}}]", {"loads[0].force:", "required key is missing"});
  bad("probes.energies=true", {"probes.energies:", "unknown key", "did you mean 'energy'?"});
  bad("output.frames_every=0", {"output.frames_every:", "an integer in [1, 1000000]"});
  bad("extra=1", {"scene.json:extra:", "unknown key 'extra'"});
  bad("output.pictures=all", {"output.pictures:", "'none', 'final' or 'frames'"});
  bad("fem.update=fast", {"fem.update:", "'local', 'rebuild' or 'verify'"});
  bad("fem.updates=local", {"fem.updates:", "unknown key", "did you mean 'update'?"});
  // An explicit integrator cannot take stiffness-proportional damping: bad input at validation,
  // not a failure at the first step; mass-proportional damping is fine with it.
  for (const char* integrator : {"integrator.type=symplectic-euler", "integrator.type=central-difference"}) {
    expect_input_error([&] { load(kMinimal, {integrator, "damping={\"mass\": 0.5, \"stiffness\": 0.01}"}); },
                       {"damping.stiffness:", "integrator (explicit) has no stiffness-proportional damping"});
    EXPECT_NO_THROW(load(kMinimal, {integrator, "damping={\"mass\": 0.5}"})) << integrator;
  }
  EXPECT_NO_THROW(load(kMinimal, {"integrator.type=backward-euler", "damping={\"stiffness\": 0.01}"}));
}

TEST(Scene, BadCuttersNameThePath) {
  const std::string cutter_prefix = "cutter={\"variant\": \"hybrid\", ";
  const std::string two_keyframes =
      "\"trajectory\": [{\"time\": 0, \"position\": [0, 0, 0]}, {\"time\": 1, \"position\": [1, 0, 0]}]";
  const auto bad = [&](const std::string& body, std::initializer_list<std::string_view> parts) {
    expect_input_error([&] { load(kMinimal, {cutter_prefix + body + "}"}); }, parts);
  };
  bad("\"blade\": {\"points\": [[0, 0, 0], [0, 0, 0]]}, " + two_keyframes,
      {"cutter.blade.points[1]:", "zero length"});
  bad("\"blade\": {\"points\": [[0, 0, 0]]}, " + two_keyframes, {"cutter.blade.points:", "at least two points"});
  bad("\"blade\": {\"points\": [[0, 0, 0], [0, 1]]}, " + two_keyframes, {"cutter.blade.points[1]:", "three numbers"});
  bad("\"blade\": {\"points\": [[0, 0, 0], [0, 0, 1]]}, \"trajectory\": [{\"time\": 0, \"position\": [0, 0, 0]}]",
      {"cutter.trajectory:", "at least 2 objects"});
  bad("\"blade\": {\"points\": [[0, 0, 0], [0, 0, 1]]}, \"trajectory\": [{\"time\": 1, \"position\": [0, 0, 0]}, "
      "{\"time\": 1, \"position\": [1, 0, 0]}]",
      {"cutter.trajectory[1].time:", "increase strictly"});
  bad("\"blade\": {\"points\": [[0, 0, 0], [0, 0, 1]]}, \"snap_threshold\": 0.6, " + two_keyframes,
      {"cutter.snap_threshold:", "in [0, 0.5)"});
  bad("\"blade\": {\"points\": [[0, 0, 0], [0, 0, 1]]}, \"trajectory\": [{\"time\": 0, \"position\": [0, 0, 0], "
      "\"rotation\": {\"axis\": [0, 0, 0], \"degrees\": 5}}, {\"time\": 1, \"position\": [1, 0, 0]}]",
      {"cutter.trajectory[0].rotation.axis:", "zero vector"});
  expect_input_error([&] { load(kMinimal, {"cutter={\"variant\": \"laser\"}"}); },
                     {"cutter.variant:", "'progressive-ss'", "'element-deletion'", "'nearest-node'"});
}

TEST(Scene, MissingMeshFileIsNamed) {
  const std::string text = R"({"mesh": {"file": "meshes/absent.msh"},
    "material": {"youngs_modulus": 1e4, "poisson_ratio": 0.45, "density": 1000},
    "time": {"dt": 0.01, "duration": 0.1}})";
  expect_input_error([&] { load(text); }, {"scene.json:mesh.file:", "no such mesh file", "absent.msh"});
}

TEST(Scene, ShippedScenesAreValid) {
  for (const char* name : {"kidney-hybrid-cut.json", "beam-sag.json", "beam-cut.json", "extreme-nu0499.json",
                           "extreme-stiff.json", "extreme-grazing-cut.json", "extreme-near-grazing-cut.json",
                           "beam-slit-cut.json"}) {
    SCOPED_TRACE(name);
    const Scene scene = load_scene(testing::source_dir() / "scenes" / name);
    EXPECT_FALSE(scene.name.empty());
    EXPECT_FALSE(scene.constraints.empty()) << "each shipped scene holds its body somewhere";
    EXPECT_GT(scene.num_steps(), 1);
  }
  const Scene kidney = load_scene(testing::source_dir() / "scenes/kidney-hybrid-cut.json");
  ASSERT_TRUE(kidney.cutter.has_value());
  EXPECT_EQ(kidney.cutter->variant, CutterVariant::hybrid);
  // The extremes are what their names say; the ones that cut verify every cut.
  EXPECT_EQ(load_scene(testing::source_dir() / "scenes/extreme-nu0499.json").material.poisson_ratio, 0.499);
  EXPECT_GE(load_scene(testing::source_dir() / "scenes/extreme-stiff.json").material.youngs_modulus, 1e7);
  for (const char* name : {"extreme-nu0499.json", "extreme-stiff.json", "extreme-near-grazing-cut.json"})
    EXPECT_EQ(load_scene(testing::source_dir() / "scenes" / name).fem_update, FemUpdate::verify) << name;
  // The grazing pair differs only by the blade's 1e-6 offset from the node layer x = 5.
  const Scene grazing = load_scene(testing::source_dir() / "scenes/extreme-grazing-cut.json");
  const Scene near = load_scene(testing::source_dir() / "scenes/extreme-near-grazing-cut.json");
  ASSERT_TRUE(grazing.cutter && near.cutter);
  EXPECT_EQ(grazing.cutter->blade_points[0].x(), 5.0);
  EXPECT_NEAR(near.cutter->blade_points[0].x() - 5.0, 1e-6, 1e-12);
}

TEST(Scene, FileErrorsNameTheFile) {
  testing::ScratchFolder folder;
  expect_input_error([&] { load_scene(folder.path() / "absent.json"); }, {"absent.json", "cannot open"});
  const auto file = folder.write("broken.json", "{\n  \"mesh\": {\"generator\": \"beam\"\n}\n");
  expect_input_error([&] { load_scene(file); }, {"broken.json:line 4, column"});
}

}  // namespace
}  // namespace softcut::scenes
