#pragma once
// Small output helpers shared by the experiment drivers of benchmarks/experiments/: numbers for
// CSV and markdown cells, and the command-line options every driver takes the same way.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace softcut::experiments {

// A CSV field: shortest round-trip text of a finite value, empty for NaN (as coupling's
// metrics.csv writes values a step did not measure).
inline std::string csv_number(double value) {
  if (std::isnan(value)) return "";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

// A markdown cell with `digits` significant digits ("-" for NaN).
inline std::string cell(double value, int digits = 3) {
  if (std::isnan(value)) return "-";
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  return buffer;
}

// "a,b,c" -> {"a", "b", "c"}; empty items are dropped.
inline std::vector<std::string> split_list(std::string_view text) {
  std::vector<std::string> items;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    if (comma > start) items.emplace_back(text.substr(start, comma - start));
    start = comma + 1;
  }
  return items;
}

// The value after option `name` at argv[index], advancing index; throws naming the option.
inline std::string option_value(int argc, char** argv, int& index, std::string_view name) {
  if (index + 1 >= argc) throw std::invalid_argument("option " + std::string(name) + " needs a value");
  return argv[++index];
}

inline double parse_number(const std::string& text, std::string_view option) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(value))
    throw std::invalid_argument("option " + std::string(option) + ": '" + text + "' is not a finite number");
  return value;
}

// "1e3,1e5" -> {1e3, 1e5}: a list of finite numbers for `option` (at least one).
inline std::vector<double> parse_numbers(std::string_view text, std::string_view option) {
  std::vector<double> values;
  for (const std::string& item : split_list(text)) values.push_back(parse_number(item, option));
  if (values.empty()) throw std::invalid_argument("option " + std::string(option) + " needs at least one number");
  return values;
}

}  // namespace softcut::experiments
