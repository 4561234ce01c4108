#pragma once
// Checked reading of JSON scene files: every error is an InputError that names the file and the
// JSON path ("scene.json:time.dt: must be > 0, got -0.01"), and every key a reader did not ask
// for is an error too, so a misspelt key can never be silently ignored (DESIGN.md, "Scenes").
//
// Paths are written as dotted keys with array indices in brackets: "cutter.blade.points[1]".
// The same dotted keys (with indices as plain numbers, "cutter.blade.points.1") address values in
// command-line overrides: `--set time.dt=0.005`.
//
// Usage: open the document, read each object through a JsonObject, and call finish() on it once
// all its keys are read:
//
//   const nlohmann::json document = parse_json_file(file);
//   JsonObject scene(document, file.string());
//   JsonObject time = scene.object("time");
//   const double dt = time.number("dt", NumberRange::positive());
//   time.finish();   // "scene.json:time: unknown key 'dtt' (did you mean 'dt'?); ..."

#include <nlohmann/json.hpp>

#include <array>
#include <filesystem>
#include <limits>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "softcut/scenes/input_error.h"

namespace softcut::scenes {

// Parses a JSON file. Syntax errors name the line and column; a key given twice in one object
// is an error naming its path (plain JSON parsers keep the last silently).
nlohmann::json parse_json_file(const std::filesystem::path& file);
// The same for text in memory; `source` names it in messages.
nlohmann::json parse_json_text(std::string_view text, const std::string& source);

// Applies one override "key.path=value" to `document`. The value is read as JSON when it parses
// as JSON (0.005, true, [0, 1, 2], {"a": 1}, "quoted") and as a plain string otherwise (mes,
// kidney.msh). Missing objects along the path are created; a path through a non-object, or an
// array index past the end, is an InputError naming `source` (e.g. "--set") and the path.
// Whether the key is one the scene knows is checked later, by the readers' finish().
void apply_override(nlohmann::json& document, std::string_view assignment,
                    const std::string& source);

// An allowed interval of numbers, printed in messages as "> 0", "in [0, 0.5)", etc.
struct NumberRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_inclusive = true;
  bool max_inclusive = true;

  static NumberRange any() { return {}; }
  static NumberRange positive() { return {0.0, std::numeric_limits<double>::infinity(), false, true}; }
  static NumberRange non_negative() { return {0.0, std::numeric_limits<double>::infinity(), true, true}; }
  static NumberRange closed(double lo, double hi) { return {lo, hi, true, true}; }
  static NumberRange half_open(double lo, double hi) { return {lo, hi, true, false}; }
  static NumberRange open(double lo, double hi) { return {lo, hi, false, false}; }

  bool contains(double value) const;
  std::string describe() const;
};

// A name -> value table for enum-valued keys: {{"warped", StiffnessMode::warped}, ...}.
template <class Enum>
using EnumNames = std::span<const std::pair<std::string_view, Enum>>;

// One JSON object of a document, read key by key. Copies are cheap views: the document must
// outlive the readers.
class JsonObject {
 public:
  // The document root. InputError if it is not an object.
  JsonObject(const nlohmann::json& root, std::string source);

  const std::string& source() const { return source_; }
  // This object's path ("" for the root) and a key's path under it.
  const std::string& path() const { return path_; }
  std::string path_of(std::string_view key) const;

  bool has(std::string_view key) const;

  // Numbers. `integer` accepts only integral values (1 or 1.0, not 1.5).
  double number(std::string_view key, const NumberRange& range = NumberRange::any());
  double number_or(std::string_view key, double fallback, const NumberRange& range = NumberRange::any());
  long long integer(std::string_view key, long long min, long long max);
  long long integer_or(std::string_view key, long long fallback, long long min, long long max);
  bool boolean_or(std::string_view key, bool fallback);
  std::string string(std::string_view key);
  std::string string_or(std::string_view key, std::string fallback);
  // A fixed-size array of numbers, each in `range`: a point [x, y, z] is array<3>.
  template <std::size_t N>
  std::array<double, N> numbers(std::string_view key, const NumberRange& range = NumberRange::any());
  // An array of numbers of any length in [min_size, max_size].
  std::vector<double> number_list(std::string_view key, std::size_t min_size, std::size_t max_size,
                                  const NumberRange& range = NumberRange::any());

  // A string that names one of `names`; otherwise an error listing the allowed names.
  template <class Enum>
  Enum enumeration(std::string_view key, EnumNames<Enum> names);
  template <class Enum>
  Enum enumeration_or(std::string_view key, Enum fallback, EnumNames<Enum> names);

  // Nested objects and arrays of objects.
  JsonObject object(std::string_view key);
  std::optional<JsonObject> optional_object(std::string_view key);
  std::vector<JsonObject> objects(std::string_view key, std::size_t min_size = 0);

  // The raw value (marked as read), for values a caller checks itself.
  const nlohmann::json& value(std::string_view key);

  // InputError at `key`'s path (or at this object when key is empty).
  [[noreturn]] void fail(std::string_view key, const std::string& problem) const;

  // Every key of the object that no accessor asked for is an error: names the first unknown key,
  // suggests the closest allowed one, and lists the keys that were read. Call once all keys are
  // read; keys read conditionally count as allowed only when asked for.
  void finish() const;

 private:
  JsonObject(const nlohmann::json& value, std::string source, std::string path);
  const nlohmann::json* find(std::string_view key);
  const nlohmann::json& require(std::string_view key);

  const nlohmann::json* value_;
  std::string source_;
  std::string path_;
  std::set<std::string, std::less<>> asked_;
};

// The JSON type of a value in words, for messages: "a number", "an object", ...
std::string json_type_name(const nlohmann::json& value);
// Edit distance with adjacent transpositions (optimal string alignment), for "did you mean".
std::size_t edit_distance(std::string_view a, std::string_view b);
// "'a', 'b' or 'c'".
std::string quoted_list(std::span<const std::string_view> names);
// The problem text for a name that is not among `allowed`: "unknown value 'warpd'; allowed:
// 'warped' or 'exact-tangent' (did you mean 'warped'?)"; `what` replaces "value".
std::string unknown_name_problem(std::string_view given, std::span<const std::string_view> allowed,
                                 std::string_view what = "value");

// ---- templates ----

template <std::size_t N>
std::array<double, N> JsonObject::numbers(std::string_view key, const NumberRange& range) {
  const std::vector<double> list = number_list(key, N, N, range);
  std::array<double, N> result{};
  for (std::size_t i = 0; i < N; ++i) result[i] = list[i];
  return result;
}

template <class Enum>
Enum JsonObject::enumeration(std::string_view key, EnumNames<Enum> names) {
  const nlohmann::json& v = require(key);
  std::vector<std::string_view> allowed;
  for (const auto& [name, value] : names) allowed.push_back(name);
  if (!v.is_string())
    fail(key, "must be a string, one of " + quoted_list(allowed) + "; got " + json_type_name(v));
  const std::string& given = v.get_ref<const std::string&>();
  for (const auto& [name, value] : names)
    if (name == given) return value;
  fail(key, unknown_name_problem(given, allowed));
}

template <class Enum>
Enum JsonObject::enumeration_or(std::string_view key, Enum fallback, EnumNames<Enum> names) {
  if (!has(key)) {
    asked_.emplace(key);
    return fallback;
  }
  return enumeration(key, names);
}

}  // namespace softcut::scenes
