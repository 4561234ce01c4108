#pragma once
// The output folder of one run (DESIGN.md, "Outputs"):
//
//   DIR/scene.pvd          ParaView collection of the frames written so far
//   DIR/frames/NNNNNN.vtu  one frame per output step (point data, cell data)
//   DIR/metrics.csv        one row per step
//   DIR/summary.json       what ran and how it ended
//
// Every file is written under a temporary name and renamed (AtomicFile), and scene.pvd and
// metrics.csv are rewritten after each frame, so a run stopped at any moment (Ctrl-C, a numerical
// failure, a crash) leaves a folder that ParaView and a CSV reader open, holding everything up to
// the last good frame.

#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "softcut/fem/tet_mesh.h"
#include "softcut/scenes/mesh_writer.h"

namespace softcut::scenes {

// A table of numbers with named columns, written as CSV. A NaN value is written as an empty
// field (a column the step did not measure, e.g. a condition estimate between probes).
class MetricsTable {
 public:
  explicit MetricsTable(std::vector<std::string> columns);

  const std::vector<std::string>& columns() const { return columns_; }
  std::size_t num_rows() const { return rows_.size() / columns_.size(); }
  // Appends a row; throws std::invalid_argument if values.size() != columns().size().
  void add_row(std::span<const double> values);
  double value(std::size_t row, std::size_t column) const;
  // Index of a column by name; throws std::invalid_argument naming the known columns.
  std::size_t column(std::string_view name) const;

  // CSV with a header line; numbers in shortest round-trip form.
  void write_csv(std::ostream& out) const;

 private:
  std::vector<std::string> columns_;
  std::vector<double> rows_;  // row-major
};

class RunOutput {
 public:
  // Creates `folder` and folder/frames if needed. Throws std::runtime_error naming the folder if
  // it cannot. Frames left from an earlier run in the same folder are not listed in the new
  // scene.pvd (they are overwritten as the new run reaches them).
  explicit RunOutput(std::filesystem::path folder);

  const std::filesystem::path& folder() const { return folder_; }
  std::filesystem::path pvd_file() const { return folder_ / "scene.pvd"; }
  std::filesystem::path metrics_file() const { return folder_ / "metrics.csv"; }
  std::filesystem::path summary_file() const { return folder_ / "summary.json"; }

  // Writes frames/NNNNNN.vtu (NNNNNN = the frame's index, from 0) at `positions`, then rewrites
  // scene.pvd to list it. Returns the frame's path.
  std::filesystem::path write_frame(double time, const fem::TetMesh& mesh,
                                    std::span<const fem::Vec3> positions, const VtuFields& fields);
  std::size_t num_frames() const { return frames_.size(); }

  // Rewrites metrics.csv from `table`.
  void write_metrics(const MetricsTable& table) const;
  // Writes summary.json (pretty-printed).
  void write_summary(const nlohmann::json& summary) const;

 private:
  std::filesystem::path folder_;
  std::vector<PvdEntry> frames_;
};

}  // namespace softcut::scenes
