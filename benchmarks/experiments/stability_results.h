#pragma once
// The results of the solver stability experiment (solver_stability.cpp) and their output: CSV
// files and the markdown tables of report.md.

#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "softcut/fem/mesh_quality.h"
#include "softcut/fem/tet_mesh.h"

namespace softcut::experiments {

inline constexpr const char* kUncut = "uncut";  // the reference "variant": no cut

struct CellConfig {
  double youngs_modulus = 0.0;
  double poisson_ratio = 0.0;
  double dt = 0.0;
};

// One variant's mesh after the cut, or why the cut failed.
struct CutMesh {
  std::string variant;
  std::optional<fem::TetMesh> mesh;
  std::string error;
  fem::MeshQualityReport quality;
  std::size_t orphan_nodes = 0;  // used by no tet: massless, given a unit diagonal by the solver
  double cut_ms = 0.0;
  std::string same_as;  // an earlier variant whose cut left exactly this mesh (its results reused)
};

struct RunOutcome {
  std::string status;  // ok, energy-growth, bounded, unstable, diverged, not-converged, breakdown, error
  int steps_done = 0;
  double max_abs_drift = std::numeric_limits<double>::quiet_NaN();
  double final_drift = std::numeric_limits<double>::quiet_NaN();
  double max_energy_of_motion = std::numeric_limits<double>::quiet_NaN();  // max (kinetic + elastic)
  int max_inverted = 0;
  double condition_estimate = std::numeric_limits<double>::quiet_NaN();  // 1 / rcond of the first step (cholmod only)
  double mean_iterations = std::numeric_limits<double>::quiet_NaN();
  double max_iterations = std::numeric_limits<double>::quiet_NaN();
  double mean_step_ms = std::numeric_limits<double>::quiet_NaN();
  std::string message;
};

struct CellResult {
  std::string variant;
  CellConfig config;
  double lambda_max = std::numeric_limits<double>::quiet_NaN();
  double critical_dt = std::numeric_limits<double>::quiet_NaN();
  RunOutcome backward_euler, pcg_jacobi, pcg_ic, explicit_run;
};

// meshes.csv: one row per variant's cut mesh.
void write_meshes_csv(const std::filesystem::path& file, const std::vector<CutMesh>& cuts);
// stability.csv: one row per variant and grid cell.
void write_stability_csv(const std::filesystem::path& file, const std::vector<CellResult>& cells);
// summary.csv: per variant, the grid cells where each solver stayed stable.
void write_summary_csv(const std::filesystem::path& file, const std::vector<CutMesh>& cuts,
                       const std::vector<CellResult>& cells);
// stability_map.dat (for gnuplot): one line per variant and grid cell with the variant's index,
// the cell's index and label, and 1 / 0 per solver for stable or not (the verdicts of summary.csv).
void write_stability_map(const std::filesystem::path& file, const std::vector<CutMesh>& cuts,
                         const std::vector<CellResult>& cells);
// tables.md: the tables of report.md; `steps` and `pcg_steps` name the run lengths in titles.
void write_tables(const std::filesystem::path& file, const std::vector<CutMesh>& cuts,
                  const std::vector<CellResult>& cells, int steps, int pcg_steps);

}  // namespace softcut::experiments
