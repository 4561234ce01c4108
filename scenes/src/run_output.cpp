#include "softcut/scenes/run_output.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "softcut/scenes/atomic_file.h"

namespace softcut::scenes {
namespace {

void write_shortest(std::ostream& out, double value) {
  std::array<char, 32> buffer;
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  out.write(buffer.data(), result.ptr - buffer.data());
}

// A CSV field: quoted only if it holds a comma, quote or line break (RFC 4180).
void write_csv_field(std::ostream& out, const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) {
    out << text;
    return;
  }
  out << '"';
  for (char c : text) {
    if (c == '"') out << '"';
    out << c;
  }
  out << '"';
}

}  // namespace

MetricsTable::MetricsTable(std::vector<std::string> columns) : columns_(std::move(columns)) {
  if (columns_.empty()) throw std::invalid_argument("MetricsTable: no columns");
}

void MetricsTable::add_row(std::span<const double> values) {
  if (values.size() != columns_.size())
    throw std::invalid_argument("MetricsTable: row of " + std::to_string(values.size()) +
                                " values for " + std::to_string(columns_.size()) + " columns");
  rows_.insert(rows_.end(), values.begin(), values.end());
}

double MetricsTable::value(std::size_t row, std::size_t column) const {
  if (row >= num_rows() || column >= columns_.size())
    throw std::out_of_range("MetricsTable: no entry (" + std::to_string(row) + ", " + std::to_string(column) + ")");
  return rows_[row * columns_.size() + column];
}

std::size_t MetricsTable::column(std::string_view name) const {
  for (std::size_t c = 0; c < columns_.size(); ++c)
    if (columns_[c] == name) return c;
  std::string known;
  for (const std::string& column_name : columns_) known += (known.empty() ? "" : ", ") + column_name;
  throw std::invalid_argument("MetricsTable: no column '" + std::string(name) + "'; columns: " + known);
}

void MetricsTable::write_csv(std::ostream& out) const {
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    if (c > 0) out << ',';
    write_csv_field(out, columns_[c]);
  }
  out << '\n';
  for (std::size_t r = 0; r < num_rows(); ++r) {
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      if (c > 0) out << ',';
      const double v = rows_[r * columns_.size() + c];
      if (!std::isnan(v)) write_shortest(out, v);
    }
    out << '\n';
  }
}

RunOutput::RunOutput(std::filesystem::path folder) : folder_(std::move(folder)) {
  std::error_code error;
  std::filesystem::create_directories(folder_ / "frames", error);
  if (error || !std::filesystem::is_directory(folder_ / "frames"))
    throw std::runtime_error("cannot create the output folder " + (folder_ / "frames").string() +
                             (error ? ": " + error.message() : ""));
}

std::filesystem::path RunOutput::write_frame(double time, const fem::TetMesh& mesh,
                                             std::span<const fem::Vec3> positions,
                                             const VtuFields& fields) {
  if (!std::isfinite(time)) throw std::invalid_argument("RunOutput: frame time is not finite");
  std::array<char, 16> name;
  std::snprintf(name.data(), name.size(), "%06zu", frames_.size());
  const std::string relative = std::string("frames/") + name.data() + ".vtu";
  const std::filesystem::path file = folder_ / relative;
  write_vtu(file, mesh, positions, fields);
  frames_.push_back(PvdEntry{time, relative});
  write_pvd(pvd_file(), frames_);
  return file;
}

void RunOutput::write_metrics(const MetricsTable& table) const {
  write_file_atomically(metrics_file(), [&](std::ostream& out) { table.write_csv(out); });
}

void RunOutput::write_summary(const nlohmann::json& summary) const {
  write_file_atomically(summary_file(), [&](std::ostream& out) { out << summary.dump(2) << '\n'; });
}

}  // namespace softcut::scenes
