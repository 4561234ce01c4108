// softcut run SCENE [--out DIR] [--set key.path=value]... [--quiet]: runs a scene and writes its
// output folder (run_output.h). Exit codes: 0 completed, 2 bad input, 3 numerical failure (the
// last good state is kept as the final frame), 130 stopped by Ctrl-C after a complete step.

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "commands.h"
#include "softcut/fem/linear_solver.h"
#include "softcut/fem/mesh_quality.h"
#include "softcut/fem/stability_probes.h"
#include "softcut/scenes/mesh_picture.h"
#include "softcut/scenes/run_output.h"
#include "softcut/scenes/scene.h"
#include "softcut/scenes/scene_builder.h"

namespace softcut::cli {
namespace {

std::atomic<bool> stop_requested{false};

extern "C" void request_stop(int) { stop_requested.store(true); }

// Restores the previous SIGINT handler when the run ends.
class InterruptGuard {
 public:
  InterruptGuard() { previous_ = std::signal(SIGINT, request_stop); }
  ~InterruptGuard() { std::signal(SIGINT, previous_); }
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

 private:
  void (*previous_)(int) = SIG_DFL;
};

// Progress on stderr: a bar redrawn in place on a terminal, a plain line every 10% otherwise.
class Progress {
 public:
  Progress(long long total, bool quiet) : total_(total), quiet_(quiet), terminal_(::isatty(2) != 0) {}

  void update(long long done) {
    if (quiet_) return;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
    const double eta = rate > 0 ? static_cast<double>(total_ - done) / rate : 0.0;
    const int percent = static_cast<int>(100 * done / total_);
    if (terminal_) {
      constexpr int kWidth = 30;
      const int filled = static_cast<int>(kWidth * done / total_);
      std::fprintf(stderr, "\r[%s%s] %3d%%  step %lld/%lld  %.1f steps/s  ETA %.0f s ",
                   std::string(static_cast<std::size_t>(filled), '#').c_str(),
                   std::string(static_cast<std::size_t>(kWidth - filled), '.').c_str(), percent, done, total_,
                   rate, eta);
      if (done == total_) std::fprintf(stderr, "\n");
    } else if (percent / 10 > last_tenth_ || done == total_) {
      last_tenth_ = percent / 10;
      std::fprintf(stderr, "step %lld/%lld (%d%%), %.1f steps/s\n", done, total_, percent, rate);
    }
  }
  void finish_line() {
    if (!quiet_ && terminal_) std::fprintf(stderr, "\n");
  }

 private:
  long long total_;
  bool quiet_;
  bool terminal_;
  int last_tenth_ = 0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

scenes::VtuFields frame_fields(const coupling::Simulation& simulation, const std::vector<fem::Vec3>& positions) {
  const fem::TetMesh& mesh = simulation.mesh();
  scenes::VtuFields fields;
  fields.point_data.push_back({"displacement", 3, simulation.displacements()});
  fields.point_data.push_back({"velocity", 3, simulation.velocities()});
  const std::vector<bool> hull = mesh.hull_tet_flags();
  const std::vector<fem::TetQuality> quality = fem::per_tet_quality(mesh, positions);
  scenes::CellField hull_field{"hull", 1, {}};
  scenes::CellField qar_field{"QAR", 1, {}};
  scenes::CellField dihedral_field{"min_dihedral_deg", 1, {}};
  mesh.for_each_tet([&](fem::TetId tet, const fem::TetNodes&) {
    const auto t = static_cast<std::size_t>(tet);
    hull_field.values.push_back(hull[t] ? 1.0 : 0.0);
    qar_field.values.push_back(quality[t].max_aspect_ratio_quotient);
    dihedral_field.values.push_back(quality[t].min_dihedral_deg);
  });
  // 0 never cut, 1 made by a cut, 2 temporary (a sub-tet the blade's next step may replace).
  std::vector<double> cut_state = simulation.tet_cut_states();
  std::vector<double> temporary(cut_state.size());
  for (std::size_t k = 0; k < cut_state.size(); ++k) temporary[k] = cut_state[k] == 2.0 ? 1.0 : 0.0;
  fields.cell_data = {std::move(hull_field), std::move(qar_field), std::move(dihedral_field),
                      scenes::CellField{"cut_state", 1, std::move(cut_state)},
                      scenes::CellField{"temporary", 1, std::move(temporary)}};
  return fields;
}

}  // namespace

int run_run(std::span<const std::string> args) {
  std::vector<std::string> rest;
  std::string out_dir;
  bool quiet = false;
  std::vector<std::string> filtered;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--out") {
      if (i + 1 == args.size()) throw UsageError{"run: --out needs a folder"};
      out_dir = args[++i];
    } else if (args[i] == "--quiet") {
      quiet = true;
    } else {
      filtered.push_back(args[i]);
    }
  }
  std::vector<std::string> positional;
  const std::vector<std::string> overrides = take_overrides(filtered, positional);
  if (positional.size() != 1)
    throw UsageError{"run: usage: softcut run SCENE [--out DIR] [--set key.path=value]... [--quiet]"};
  const std::filesystem::path scene_file = positional[0];
  const scenes::Scene scene = scenes::load_scene(scene_file, overrides);
  if (out_dir.empty())
    out_dir = (std::filesystem::path("out") / (scene.name.empty() ? scene_file.stem().string() : scene.name)).string();

  std::unique_ptr<coupling::Simulation> simulation = scenes::build_simulation(scene);
  scenes::RunOutput output(out_dir);
  scenes::MetricsTable metrics(coupling::StepMetrics::columns());
  scenes::PictureOptions picture;
  picture.view_rotation_x = scene.output.picture_view[0];
  picture.view_rotation_z = scene.output.picture_view[1];
  const auto write_picture = [&](const std::filesystem::path& file) {
    picture.title = (scene.name.empty() ? scene_file.stem().string() : scene.name) + ", t = " +
                    std::to_string(simulation->state().time).substr(0, 6) + " s";
    scenes::write_mesh_picture(file, simulation->mesh(), simulation->positions(), picture);
  };
  const auto write_frame = [&] {
    const std::vector<fem::Vec3> x = simulation->positions();
    const auto frame = output.write_frame(simulation->state().time, simulation->mesh(), x, frame_fields(*simulation, x));
    output.write_metrics(metrics);
    if (scene.output.pictures == scenes::Pictures::frames) write_picture(std::filesystem::path(frame).replace_extension(".png"));
  };
  const auto summary = [&](const std::string& status, const std::string& message) {
    nlohmann::json s;
    s["scene"] = scene_file.string();
    s["name"] = scene.name;
    s["status"] = status;
    if (!message.empty()) s["message"] = message;
    s["steps"] = simulation->steps_taken();
    s["planned_steps"] = scene.num_steps();
    s["time"] = simulation->state().time;
    s["dt"] = scene.time.dt;
    s["nodes"] = simulation->mesh().num_nodes();
    s["tets"] = simulation->mesh().num_tets();
    s["integrator"] = scene.integrator.type;
    s["solver"] = scene.solver.type;
    s["frames"] = output.num_frames();
    s["overrides"] = overrides;
    output.write_summary(s);
  };

  metrics.add_row(simulation->initial_metrics().values());
  write_frame();
  InterruptGuard interrupt_guard;
  stop_requested.store(false);
  Progress progress(scene.num_steps(), quiet);
  const long long steps = scene.num_steps();
  bool last_written = true;
  for (long long step = 1; step <= steps; ++step) {
    try {
      metrics.add_row(simulation->step(/*force_probes=*/step == steps).values());
    } catch (const std::exception& error) {
      // SimulationDiverged, LinearSolverError or any failure inside the step: the state is the
      // last good one; keep it as the final frame.
      progress.finish_line();
      const std::string message = "step " + std::to_string(step) + " (t = " +
                                  std::to_string(static_cast<double>(step) * scene.time.dt) + " s) failed: " + error.what();
      if (!last_written) write_frame();
      output.write_metrics(metrics);
      summary("failed", message);
      std::cerr << "softcut: " << scene_file.string() << ": " << message << "\n"
                << "softcut: the last good state is the final frame in " << output.folder().string() << "\n";
      return kExitNumericalFailure;
    }
    last_written = false;
    if (step % scene.output.frames_every == 0 && scene.output.frames) {
      write_frame();
      last_written = true;
    }
    progress.update(step);
    if (stop_requested.load() && step < steps) {
      progress.finish_line();
      if (!last_written) write_frame();
      summary("interrupted", "stopped by the user after step " + std::to_string(step));
      std::cerr << "softcut: interrupted after step " << step << "; outputs in " << output.folder().string() << "\n";
      return kExitInterrupted;
    }
  }
  if (!last_written) write_frame();
  output.write_metrics(metrics);
  if (scene.output.pictures == scenes::Pictures::final) write_picture(output.folder() / "final.png");
  summary("completed", "");
  if (!quiet)
    std::cout << "wrote " << output.folder().string() << ": " << output.num_frames() << " frames (scene.pvd), "
              << metrics.num_rows() << " metric rows (metrics.csv), summary.json\n";
  return kExitOk;
}

}  // namespace softcut::cli
