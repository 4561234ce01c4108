#include "softcut/scenes/json_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>

namespace softcut::scenes {
namespace {

using nlohmann::json;

std::string shortest(double value) {
  std::array<char, 32> buffer;
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

std::string join_key(const std::string& path, std::string_view key) {
  if (path.empty()) return std::string(key);
  std::string joined = path;
  joined.append(".").append(key);
  return joined;
}

std::string single_quoted(std::string_view text) {
  std::string q(1, '\'');
  q.append(text).push_back('\'');
  return q;
}

// Tracks where the parser is, to name the path of a key given twice. nlohmann's parser keeps the
// last of duplicate keys without a word; its parse callback sees every key, so we check there.
class DuplicateKeyCheck {
 public:
  explicit DuplicateKeyCheck(const std::string& source) : source_(source) {}

  bool operator()(int /*depth*/, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start: frames_.push_back(Frame{false, {}, {}, 0}); break;
      case json::parse_event_t::array_start: frames_.push_back(Frame{true, {}, {}, 0}); break;
      case json::parse_event_t::key: {
        Frame& top = frames_.back();
        std::string key = parsed.get<std::string>();
        if (!top.keys.insert(key).second)
          throw InputError(source_, join_key(path_of_top(), key), "key given twice in one object");
        top.key = std::move(key);
        break;
      }
      case json::parse_event_t::value: element_done(); break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        frames_.pop_back();
        element_done();
        break;
    }
    return true;
  }

 private:
  struct Frame {
    bool is_array;
    std::set<std::string> keys;
    std::string key;    // the member being read (objects)
    std::size_t index;  // the element being read (arrays)
  };

  void element_done() {
    if (!frames_.empty() && frames_.back().is_array) ++frames_.back().index;
  }

  // The path of the innermost open object.
  std::string path_of_top() const {
    std::string path;
    for (std::size_t i = 0; i + 1 < frames_.size(); ++i) {
      const Frame& frame = frames_[i];
      if (frame.is_array)
        path += "[" + std::to_string(frame.index) + "]";
      else
        path = join_key(path, frame.key);
    }
    return path;
  }

  const std::string& source_;
  std::vector<Frame> frames_;
};

// "line L, column C" of the 1-based byte position `byte` that nlohmann reports.
std::string line_and_column(std::string_view text, std::size_t byte) {
  const std::size_t end = std::min(byte == 0 ? 0 : byte - 1, text.size());
  std::size_t line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < end; ++i)
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  return "line " + std::to_string(line) + ", column " + std::to_string(end - line_start + 1);
}

// nlohmann's message without its "[json.exception.parse_error.101] parse error at ...: " prefix.
std::string parse_problem(const json::parse_error& error) {
  std::string message = error.what();
  const std::size_t colon = message.find(": ");
  if (colon != std::string::npos) message = message.substr(colon + 2);
  return message;
}

}  // namespace

json parse_json_text(std::string_view text, const std::string& source) {
  DuplicateKeyCheck duplicates(source);
  try {
    return json::parse(text.begin(), text.end(),
                       [&](int depth, json::parse_event_t event, json& parsed) {
                         return duplicates(depth, event, parsed);
                       });
  } catch (const json::parse_error& error) {
    throw InputError(source, line_and_column(text, error.byte), parse_problem(error));
  }
}

json parse_json_file(const std::filesystem::path& file) {
  std::error_code ignored;
  if (std::filesystem::is_directory(file, ignored))
    throw InputError(file.string(), "", "is a directory, not a JSON file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "", "cannot open");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(file.string(), "", "read error");
  return parse_json_text(text, file.string());
}

void apply_override(json& document, std::string_view assignment, const std::string& source) {
  const std::size_t equals = assignment.find('=');
  const std::string where = std::string(assignment);
  if (equals == std::string_view::npos || equals == 0)
    throw InputError(source, where, "expected key.path=value");
  const std::string_view key_path = assignment.substr(0, equals);
  const std::string_view value_text = assignment.substr(equals + 1);

  json value;
  try {
    value = json::parse(value_text);
  } catch (const json::parse_error&) {
    value = std::string(value_text);  // a bare word: mes, kidney.msh, cholmod
  }

  // Edit a copy, so that a refused override leaves the document as it was.
  json edited = document;
  json* node = &edited;
  std::string walked;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key_path.find('.', start);
    const std::string_view segment =
        key_path.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start);
    if (segment.empty()) throw InputError(source, where, "empty key in '" + std::string(key_path) + "'");
    if (node->is_null()) *node = json::object();
    if (node->is_array()) {
      std::size_t index = 0;
      const auto [end, error] = std::from_chars(segment.data(), segment.data() + segment.size(), index);
      if (error != std::errc() || end != segment.data() + segment.size())
        throw InputError(source, where, (walked.empty() ? std::string("the document") : single_quoted(walked)) +
                                            " is an array; '" + std::string(segment) + "' is not an index");
      if (index >= node->size())
        throw InputError(source, where, single_quoted(walked) + " has " + std::to_string(node->size()) +
                                            " elements; index " + std::to_string(index) + " is past the end");
      node = &(*node)[index];
      walked += "." + std::string(segment);
    } else if (node->is_object()) {
      node = &(*node)[std::string(segment)];
      walked = join_key(walked, segment);
    } else {
      throw InputError(source, where, single_quoted(walked) + " is " + json_type_name(*node) + ", not an object");
    }
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  *node = std::move(value);
  document = std::move(edited);
}

bool NumberRange::contains(double value) const {
  const bool above = min_inclusive ? value >= min : value > min;
  const bool below = max_inclusive ? value <= max : value < max;
  return above && below;
}

std::string NumberRange::describe() const {
  const bool no_min = std::isinf(min);
  const bool no_max = std::isinf(max);
  if (no_min && no_max) return "any finite number";
  if (no_max) return std::string(min_inclusive ? ">= " : "> ") + shortest(min);
  if (no_min) return std::string(max_inclusive ? "<= " : "< ") + shortest(max);
  return std::string("in ") + (min_inclusive ? "[" : "(") + shortest(min) + ", " + shortest(max) +
         (max_inclusive ? "]" : ")");
}

std::string json_type_name(const json& value) {
  switch (value.type()) {
    case json::value_t::null: return "null";
    case json::value_t::object: return "an object";
    case json::value_t::array: return "an array";
    case json::value_t::string: return "a string";
    case json::value_t::boolean: return "a boolean";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
    case json::value_t::number_float: return "a number";
    default: return "an unsupported value";
  }
}

// Optimal string alignment distance: insertions, deletions, substitutions and transpositions
// of adjacent characters each cost 1 (so the common typo "mse" for "mes" is one edit).
std::size_t edit_distance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::size_t> d((n + 1) * (m + 1));
  const auto at = [&](std::size_t i, std::size_t j) -> std::size_t& { return d[i * (m + 1) + j]; };
  for (std::size_t i = 0; i <= n; ++i) at(i, 0) = i;
  for (std::size_t j = 0; j <= m; ++j) at(0, j) = j;
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      at(i, j) = std::min({at(i - 1, j) + 1, at(i, j - 1) + 1, at(i - 1, j - 1) + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        at(i, j) = std::min(at(i, j), at(i - 2, j - 2) + 1);
    }
  return at(n, m);
}

JsonObject::JsonObject(const json& root, std::string source)
    : JsonObject(root, std::move(source), std::string()) {}

JsonObject::JsonObject(const json& value, std::string source, std::string path)
    : value_(&value), source_(std::move(source)), path_(std::move(path)) {
  if (!value.is_object())
    throw InputError(source_, path_.empty() ? "" : path_,
                     std::string(path_.empty() ? "the document" : "this value") + " must be an object, got " +
                         json_type_name(value));
}

std::string JsonObject::path_of(std::string_view key) const { return join_key(path_, key); }

bool JsonObject::has(std::string_view key) const { return value_->contains(key); }

void JsonObject::fail(std::string_view key, const std::string& problem) const {
  throw InputError(source_, key.empty() ? path_ : path_of(key), problem);
}

const json* JsonObject::find(std::string_view key) {
  asked_.emplace(key);
  const auto found = value_->find(key);
  return found == value_->end() ? nullptr : &*found;
}

const json& JsonObject::require(std::string_view key) {
  const json* v = find(key);
  if (v == nullptr) fail(key, "required key is missing");
  return *v;
}

const json& JsonObject::value(std::string_view key) { return require(key); }

double JsonObject::number(std::string_view key, const NumberRange& range) {
  const json& v = require(key);
  if (!v.is_number()) fail(key, "must be a number " + range.describe() + ", got " + json_type_name(v));
  const double x = v.get<double>();
  if (!std::isfinite(x)) fail(key, "must be a finite number, got " + v.dump());
  if (!range.contains(x)) fail(key, "must be " + range.describe() + ", got " + v.dump());
  return x;
}

double JsonObject::number_or(std::string_view key, double fallback, const NumberRange& range) {
  if (!has(key)) {
    asked_.emplace(key);
    return fallback;
  }
  return number(key, range);
}

long long JsonObject::integer(std::string_view key, long long min, long long max) {
  const json& v = require(key);
  const std::string allowed = "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (!v.is_number()) fail(key, "must be " + allowed + ", got " + json_type_name(v));
  const double x = v.get<double>();
  if (!std::isfinite(x) || x != std::floor(x)) fail(key, "must be " + allowed + ", got " + v.dump());
  if (x < static_cast<double>(min) || x > static_cast<double>(max))
    fail(key, "must be " + allowed + ", got " + v.dump());
  return v.is_number_integer() ? v.get<long long>() : static_cast<long long>(x);
}

long long JsonObject::integer_or(std::string_view key, long long fallback, long long min, long long max) {
  if (!has(key)) {
    asked_.emplace(key);
    return fallback;
  }
  return integer(key, min, max);
}

bool JsonObject::boolean_or(std::string_view key, bool fallback) {
  const json* v = find(key);
  if (v == nullptr) return fallback;
  if (!v->is_boolean()) fail(key, "must be true or false, got " + json_type_name(*v));
  return v->get<bool>();
}

std::string JsonObject::string(std::string_view key) {
  const json& v = require(key);
  if (!v.is_string()) fail(key, "must be a string, got " + json_type_name(v));
  return v.get<std::string>();
}

std::string JsonObject::string_or(std::string_view key, std::string fallback) {
  if (!has(key)) {
    asked_.emplace(key);
    return fallback;
  }
  return string(key);
}

std::vector<double> JsonObject::number_list(std::string_view key, std::size_t min_size,
                                            std::size_t max_size, const NumberRange& range) {
  const json& v = require(key);
  const std::string size_text = min_size == max_size
                                    ? std::to_string(min_size)
                                    : std::to_string(min_size) + " to " + std::to_string(max_size);
  if (!v.is_array() || v.size() < min_size || v.size() > max_size)
    fail(key, "must be an array of " + size_text + " numbers, got " +
                  (v.is_array() ? std::to_string(v.size()) + " elements" : json_type_name(v)));
  std::vector<double> values;
  values.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    const json& element = v[i];
    const std::string where = std::string(key) + "[" + std::to_string(i) + "]";
    if (!element.is_number()) fail(where, "must be a number, got " + json_type_name(element));
    const double x = element.get<double>();
    if (!std::isfinite(x) || !range.contains(x)) fail(where, "must be " + range.describe() + ", got " + element.dump());
    values.push_back(x);
  }
  return values;
}

JsonObject JsonObject::object(std::string_view key) {
  const json& v = require(key);
  if (!v.is_object()) fail(key, "must be an object, got " + json_type_name(v));
  return JsonObject(v, source_, path_of(key));
}

std::optional<JsonObject> JsonObject::optional_object(std::string_view key) {
  if (find(key) == nullptr) return std::nullopt;
  return object(key);
}

std::vector<JsonObject> JsonObject::objects(std::string_view key, std::size_t min_size) {
  const json& v = require(key);
  if (!v.is_array()) fail(key, "must be an array of objects, got " + json_type_name(v));
  if (v.size() < min_size)
    fail(key, "must hold at least " + std::to_string(min_size) + " objects, got " + std::to_string(v.size()));
  std::vector<JsonObject> list;
  list.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string where = path_of(key) + "[" + std::to_string(i) + "]";
    if (!v[i].is_object()) throw InputError(source_, where, "must be an object, got " + json_type_name(v[i]));
    list.push_back(JsonObject(v[i], source_, where));
  }
  return list;
}

std::string quoted_list(std::span<const std::string_view> names) {
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) text += i + 1 == names.size() ? " or " : ", ";
    text += single_quoted(names[i]);
  }
  return text;
}

namespace {

// The name in `names` closest to `given`, if it is close enough to be a likely typo.
std::string_view closest_name(std::string_view given, std::span<const std::string_view> names) {
  std::string_view closest;
  std::size_t best = given.size() / 2 + 1;
  for (std::string_view name : names)
    if (const std::size_t d = edit_distance(given, name); d < best) {
      best = d;
      closest = name;
    }
  return closest;
}

}  // namespace

std::string unknown_name_problem(std::string_view given, std::span<const std::string_view> allowed,
                                 std::string_view what) {
  std::string problem = "unknown " + std::string(what) + " " + single_quoted(given) + "; allowed: " + quoted_list(allowed);
  if (const std::string_view closest = closest_name(given, allowed); !closest.empty())
    problem += " (did you mean " + single_quoted(closest) + "?)";
  return problem;
}

void JsonObject::finish() const {
  for (auto it = value_->begin(); it != value_->end(); ++it) {
    if (asked_.contains(it.key())) continue;
    const std::vector<std::string_view> known(asked_.begin(), asked_.end());
    std::string problem = "unknown key " + single_quoted(it.key());
    if (const std::string_view closest = closest_name(it.key(), known); !closest.empty())
      problem += " (did you mean " + single_quoted(closest) + "?)";
    problem += known.empty() ? "; this object takes no keys" : "; allowed here: " + quoted_list(known);
    throw InputError(source_, path_of(it.key()), problem);
  }
}

}  // namespace softcut::scenes
