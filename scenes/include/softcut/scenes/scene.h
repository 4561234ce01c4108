#pragma once
// A scene: what one `softcut run` simulates, read from a JSON file in SI units (DESIGN.md,
// "Scenes"). The scene builds only what it declares: no cutter without a "cutter" object, no
// damping without "damping", no probe nobody asked for. Every key is checked: unknown keys,
// wrong types and out-of-range values are InputErrors naming the file and the JSON path.
//
// The schema (keys marked * are required; [x, y, z] are arrays of three numbers):
//
//   name, description          strings, for reports
//   mesh*                      {"file": path}  (relative to the scene file's folder), or
//                              {"generator": "box", "min": [..], "max": [..], "cells": [nx, ny, nz]}
//                              {"generator": "beam", "resolution": n}  (10 x 1 x 1, 60 n^3 tets;
//                              node ids grow along x, one cross-section at a time, where "box"
//                              numbers x fastest: node lists of a scene name ids in that order)
//                              optional "scale": s (> 0) multiplies every rest position
//   material*                  {"youngs_modulus"* > 0, "poisson_ratio"* in (-1, 0.5),
//                               "density"* > 0, "stiffness": "warped" | "exact-tangent",
//                               "mass": "lumped" | "consistent",
//                               "model": "corotational" (default) | "linear" (R = I: plain
//                               linear elasticity, constant stiffness)}
//   damping                    {"mass": alpha >= 0, "stiffness": beta >= 0}   (Rayleigh)
//   fem                        {"update": how the FEM follows a cut: "local" (default; only the
//                               altered region), "rebuild" (everything from scratch, the
//                               reference) or "verify" (local, checked after every cut against a
//                               rebuild: matrices and right-hand side to 1e-12 relative, the
//                               step's solution to the solver tolerance; a mismatch stops the
//                               run as a numerical failure)}
//   gravity                    [gx, gy, gz]
//   constraints                [{"select"*: SELECT, "velocity": [..]}]  held at rest, or moving
//                              with a constant velocity from t = 0
//   loads                      [{"select"*: SELECT, "force"*: [..]}]  the force on each node
//   time*                      {"dt"* > 0, "duration"* >= dt}
//   integrator                 {"type": name (fem::integrator_names(); default "backward-euler"),
//                               "newton_tolerance" > 0, "max_newton_iterations" >= 1}
//   solver                     {"type": name (fem::linear_solver_names(); default "cholmod"),
//                               "tolerance" > 0, "max_iterations" >= 0,
//                               "preconditioner_refresh_growth" >= 0: pcg-ic rebuilds its factor
//                               when the iterations pass this times those after the last build
//                               (default 1.5; 0 = every step), "threads" 0..64: threads of
//                               the pcg-* products (0, the default, = the assembly's), and
//                               "parallel_min_rows" >= 0: only systems this large use them
//                               (default 6000)}
//   cutter                     {"variant"*: progressive-ss | progressive-ss-shortcut | mes |
//                               hybrid | element-deletion | nearest-node,
//                               "snap_threshold": in [0, 0.5) as a fraction of edge length,
//                               "face_rule": "chord-midpoint" (the paper's symmetric SS patterns;
//                                         the default of progressive-ss, -shortcut and hybrid
//                                         (its hull), and built only for them) | "quad-diagonal"
//                                         (the minimal patterns; every other variant's),
//                               "shape": "rest" (default) | "current": the shape the blade cuts,
//                               "blade"*: {"points"*: [[..], [..], ...]}  the cutting edge, a
//                                         polyline in the blade frame, no zero-length segment,
//                               "trajectory"*: [{"time"*, "position"*: [..],
//                                                "rotation": {"axis"*: [..], "degrees"*}}, ...]
//                                         keyframes at strictly increasing times, at least two}
//   probes                     {"energy", "quality", "inverted", "condition", "lambda_max":
//                               booleans, default false; "every": steps >= 1}
//   output                     {"frames_every": steps >= 1 (default 1), "frames": bool
//                               (default true; false writes the first and last frame only),
//                               "pictures": "none" | "final" | "frames" (PNG by gnuplot: of the
//                               last state, or of every frame; default "none"),
//                               "picture_view": [rot_x, rot_z] degrees (gnuplot's set view)}
//
// SELECT, a set of nodes chosen on the rest shape, is one of
//   {"box": {"min"*: [..], "max"*: [..]}}
//   {"half_space": {"point"*: [..], "normal"*: [..]}}    the side the normal points away from
//   {"nodes": [id, ...]}
//   {"physical_group": "name"}                            from the mesh file

#include <array>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "softcut/fem/corotational_tet.h"
#include "softcut/fem/mass_matrix.h"
#include "softcut/fem/material.h"
#include "softcut/fem/tet_mesh.h"

namespace softcut::scenes {

using Vec3 = fem::Vec3;

struct MeshFromFile {
  std::filesystem::path file;  // resolved against the scene file's folder
};
struct BoxMeshGenerator {
  Vec3 min_corner = Vec3::Zero();
  Vec3 max_corner = Vec3::Ones();
  std::array<int, 3> cells{1, 1, 1};
};
struct BeamMeshGenerator {
  int resolution = 1;
};
struct MeshSpec {
  std::variant<MeshFromFile, BoxMeshGenerator, BeamMeshGenerator> source;
  double scale = 1.0;
};

struct BoxSelection {
  Vec3 min_corner;
  Vec3 max_corner;
};
struct HalfSpaceSelection {
  Vec3 point;
  Vec3 normal;
};
struct NodeListSelection {
  std::vector<fem::NodeId> nodes;
};
struct PhysicalGroupSelection {
  std::string name;
};
using NodeSelection =
    std::variant<BoxSelection, HalfSpaceSelection, NodeListSelection, PhysicalGroupSelection>;

struct ConstraintSpec {
  NodeSelection select;
  std::optional<Vec3> velocity;  // none: held at rest
  std::string path;              // JSON path, to name the constraint in later errors
};
struct LoadSpec {
  NodeSelection select;
  Vec3 force = Vec3::Zero();
  std::string path;
};

enum class FemUpdate { local, rebuild, verify };

struct TimeSpec {
  double dt = 0.01;
  double duration = 1.0;
};
struct IntegratorSpec {
  std::string type = "backward-euler";
  std::optional<double> newton_tolerance;
  std::optional<int> max_newton_iterations;
};
struct SolverSpec {
  std::string type = "cholmod";
  std::optional<double> tolerance;
  std::optional<int> max_iterations;
  std::optional<double> preconditioner_refresh_growth;
  std::optional<int> threads;
  std::optional<int> parallel_min_rows;
};

enum class CutterVariant { progressive_ss, progressive_ss_shortcut, mes, hybrid, element_deletion, nearest_node };
std::string_view to_string(CutterVariant variant);
// cutting::FaceRule: the subdivision patterns.
enum class CutterFaceRule { chord_midpoint, quad_diagonal };

struct BladeKeyframe {
  double time = 0.0;
  Vec3 position = Vec3::Zero();
  Vec3 rotation_axis = Vec3::UnitZ();  // unit length
  double rotation_degrees = 0.0;
};
struct CutterSpec {
  CutterVariant variant = CutterVariant::hybrid;
  double snap_threshold = 0.0;
  std::optional<CutterFaceRule> face_rule;  // unset: the variant's default
  bool cut_current_shape = false;
  std::vector<Vec3> blade_points;  // the cutting edge in the blade frame
  std::vector<BladeKeyframe> trajectory;
};

struct ProbeSpec {
  bool energy = false;
  bool quality = false;
  bool inverted = false;
  bool condition = false;
  bool lambda_max = false;
  int every = 1;
};
enum class Pictures { none, final, frames };
struct OutputSpec {
  bool frames = true;
  int frames_every = 1;
  Pictures pictures = Pictures::none;
  std::array<double, 2> picture_view{55.0, 25.0};
};

struct Scene {
  std::filesystem::path file;  // the scene file ("" for a scene from text)
  std::string name;
  std::string description;
  MeshSpec mesh;
  fem::Material material;
  fem::StiffnessMode stiffness = fem::StiffnessMode::warped;
  fem::ElementModel element_model = fem::ElementModel::corotational;
  fem::MassModel mass = fem::MassModel::lumped;
  std::optional<std::array<double, 2>> damping;  // Rayleigh (mass, stiffness) coefficients
  Vec3 gravity = Vec3::Zero();
  FemUpdate fem_update = FemUpdate::local;
  std::vector<ConstraintSpec> constraints;
  std::vector<LoadSpec> loads;
  TimeSpec time;
  IntegratorSpec integrator;
  SolverSpec solver;
  std::optional<CutterSpec> cutter;
  std::optional<ProbeSpec> probes;
  OutputSpec output;

  // Number of steps: round(duration / dt), at least 1.
  long long num_steps() const;
};

// Reads and checks a scene file, after applying each "key.path=value" override in order (so a
// bad override value is reported like a bad file value, at its JSON path). Throws InputError.
Scene load_scene(const std::filesystem::path& file, std::span<const std::string> overrides = {});
// The same for JSON text; relative mesh paths resolve against `base_folder`.
Scene load_scene_text(std::string_view text, const std::string& source,
                      const std::filesystem::path& base_folder,
                      std::span<const std::string> overrides = {});

}  // namespace softcut::scenes
