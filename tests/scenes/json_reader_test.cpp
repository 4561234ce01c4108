// Checked JSON reading for scenes: every bad value, type, unknown key, duplicate key and syntax
// error names the file and the JSON path (or line and column); --set overrides edit the document.

#include <gtest/gtest.h>

#include <array>
#include <string>
#include <utility>

#include "scratch_folder.h"
#include "softcut/scenes/json_reader.h"

namespace softcut::scenes {
namespace {

using nlohmann::json;
using testing::expect_input_error;

enum class Mode { warped, exact };
constexpr std::array<std::pair<std::string_view, Mode>, 2> kModes = {
    {{"warped", Mode::warped}, {"exact-tangent", Mode::exact}}};

json doc(std::string_view text) { return parse_json_text(text, "scene.json"); }

TEST(JsonReader, ReadsTypedValuesWithDefaults) {
  const json d = doc(R"({"time": {"dt": 0.01, "steps": 20},
                         "material": {"nu": 0.45, "mode": "exact-tangent", "points": [[0, 1, 2], [3, 4, 5]]},
                         "quiet": true, "name": "beam"})");
  JsonObject scene(d, "scene.json");
  JsonObject time = scene.object("time");
  EXPECT_EQ(time.number("dt", NumberRange::positive()), 0.01);
  EXPECT_EQ(time.integer("steps", 1, 1000000), 20);
  EXPECT_EQ(time.number_or("duration", 2.5, NumberRange::positive()), 2.5);
  time.finish();
  JsonObject material = scene.object("material");
  EXPECT_EQ(material.number("nu", NumberRange::half_open(0.0, 0.5)), 0.45);
  EXPECT_EQ(material.enumeration<Mode>("mode", kModes), Mode::exact);
  EXPECT_EQ(material.enumeration_or<Mode>("other_mode", Mode::warped, kModes), Mode::warped);
  const json& points = material.value("points");
  EXPECT_EQ(points.size(), 2u);
  material.finish();
  EXPECT_TRUE(scene.boolean_or("quiet", false));
  EXPECT_EQ(scene.string("name"), "beam");
  EXPECT_EQ(scene.string_or("output", "out"), "out");
  EXPECT_EQ(scene.path_of("time"), "time");
  EXPECT_EQ(time.path_of("dt"), "time.dt");
  scene.finish();
}

TEST(JsonReader, OutOfRangeAndWrongTypesNameThePathAndTheAllowedValues) {
  const json d = doc(R"({"time": {"dt": -0.01, "steps": 2.5, "flag": 1},
                         "material": {"nu": 0.5, "mode": "warpd", "E": "stiff"},
                         "blade": {"start": [0, 1], "end": [0, "a", 2]}})");
  JsonObject scene(d, "scene.json");
  JsonObject time = scene.object("time");
  expect_input_error([&] { time.number("dt", NumberRange::positive()); },
                     {"scene.json:time.dt:", "must be > 0", "got -0.01"});
  expect_input_error([&] { time.integer("steps", 1, 100); },
                     {"scene.json:time.steps:", "an integer in [1, 100]", "got 2.5"});
  expect_input_error([&] { time.boolean_or("flag", false); },
                     {"time.flag:", "true or false", "a number"});
  expect_input_error([&] { time.number("missing"); }, {"time.missing:", "required key is missing"});
  JsonObject material = scene.object("material");
  expect_input_error([&] { material.number("nu", NumberRange::half_open(0.0, 0.5)); },
                     {"material.nu:", "in [0, 0.5)", "got 0.5"});
  expect_input_error([&] { material.enumeration<Mode>("mode", kModes); },
                     {"material.mode:", "unknown value 'warpd'", "'warped' or 'exact-tangent'",
                      "did you mean 'warped'?"});
  expect_input_error([&] { material.number("E", NumberRange::positive()); },
                     {"material.E:", "must be a number > 0", "a string"});
  JsonObject blade = scene.object("blade");
  expect_input_error([&] { blade.numbers<3>("start"); },
                     {"blade.start:", "array of 3 numbers", "got 2 elements"});
  expect_input_error([&] { blade.numbers<3>("end"); }, {"blade.end[1]:", "must be a number", "a string"});
  expect_input_error([&] { scene.object("time").object("dt"); }, {"time.dt:", "must be an object"});
}

TEST(JsonReader, UnknownKeysAreErrorsWithASuggestion) {
  const json d = doc(R"({"time": {"dt": 0.01, "durration": 1.0}, "gravity": [0, 0, -9.81]})");
  JsonObject scene(d, "scene.json");
  JsonObject time = scene.object("time");
  time.number("dt");
  time.number_or("duration", 1.0);
  expect_input_error([&] { time.finish(); },
                     {"scene.json:time.durration:", "unknown key 'durration'",
                      "did you mean 'duration'?", "allowed here: 'dt' or 'duration'"});
  // A key that is nothing like the allowed ones gets no suggestion.
  JsonObject root(d, "scene.json");
  root.object("time");
  try {
    root.finish();
    ADD_FAILURE() << "unknown key 'gravity' not reported";
  } catch (const InputError& error) {
    EXPECT_EQ(error.location(), "gravity");
    EXPECT_EQ(std::string(error.what()).find("did you mean"), std::string::npos) << error.what();
  }
}

TEST(JsonReader, ArraysOfObjectsCarryTheirIndexInPaths) {
  const json d = doc(R"({"constraints": [{"box": [0, 0, 0]}, {"half_space": 3}, 7]})");
  JsonObject scene(d, "scene.json");
  expect_input_error([&] { scene.objects("constraints"); }, {"constraints[2]:", "must be an object"});
  const json ok = doc(R"({"constraints": [{"box": [0, 0, 0]}, {"nodes": [1, 2], "typo": 1}]})");
  JsonObject scene_ok(ok, "scene.json");
  auto list = scene_ok.objects("constraints", 1);
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[1].path(), "constraints[1]");
  list[1].number_list("nodes", 1, 100);
  expect_input_error([&] { list[1].finish(); }, {"constraints[1].typo:", "unknown key"});
  expect_input_error([&] { JsonObject(ok, "s.json").objects("constraints", 3); },
                     {"constraints:", "at least 3 objects, got 2"});
}

TEST(JsonParse, SyntaxErrorsNameLineAndColumn) {
  expect_input_error([] { doc("{\n  \"time\": {\n    \"dt\": 0.01,\n  }\n}"); },
                     {"scene.json:line 4, column 3:", "syntax error"});
  expect_input_error([] { doc(""); }, {"scene.json:line 1, column 1:"});
  expect_input_error([] { doc("[1, 2"); }, {"scene.json:line 1"});
  expect_input_error([] { JsonObject(doc("[1, 2]"), "scene.json"); },
                     {"scene.json:", "the document must be an object, got an array"});
}

TEST(JsonParse, DuplicateKeysAreErrorsNamingThePath) {
  expect_input_error([] { doc(R"({"time": {"dt": 0.01, "dt": 0.02}})"); },
                     {"scene.json:time.dt:", "key given twice"});
  expect_input_error([] { doc(R"({"a": [{"x": 1}, {"y": [1, {"z": 1, "z": 2}]}]})"); },
                     {"scene.json:a[1].y[1].z:", "key given twice"});
  // The same key in different objects is fine.
  EXPECT_NO_THROW(doc(R"({"a": {"x": 1}, "b": {"x": 1}, "c": [{"x": 1}, {"x": 2}]})"));
}

TEST(JsonParse, FileErrorsNameTheFile) {
  testing::ScratchFolder folder;
  expect_input_error([&] { parse_json_file(folder.path() / "absent.json"); }, {"absent.json", "cannot open"});
  expect_input_error([&] { parse_json_file(folder.path()); }, {"is a directory"});
  const auto file = folder.write("bad.json", "{\"a\": 1,\n \"b\": tru}\n");
  expect_input_error([&] { parse_json_file(file); }, {"bad.json:line 2, column", "invalid literal"});
  EXPECT_EQ(parse_json_file(folder.write("ok.json", R"({"a": 1})"))["a"], 1);
}

TEST(JsonOverride, SetsNumbersStringsAndNestedKeys) {
  json d = doc(R"({"time": {"dt": 0.01}, "cutter": {"variant": "hybrid", "blade": {"points": [[0, 0, 0], [1, 0, 0]]}}})");
  apply_override(d, "time.dt=0.005", "--set");
  apply_override(d, "cutter.variant=mes", "--set");
  apply_override(d, "cutter.snap_threshold=0.15", "--set");
  apply_override(d, "solver.type=cholmod", "--set");
  apply_override(d, "cutter.blade.points.1=[2, 0, 0]", "--set");
  apply_override(d, "output.name=\"1.5\"", "--set");
  apply_override(d, "output.frames=true", "--set");
  EXPECT_EQ(d["time"]["dt"], 0.005);
  EXPECT_EQ(d["cutter"]["variant"], "mes");
  EXPECT_EQ(d["cutter"]["snap_threshold"], 0.15);
  EXPECT_EQ(d["solver"]["type"], "cholmod");
  EXPECT_EQ(d["cutter"]["blade"]["points"][1], json::parse("[2, 0, 0]"));
  EXPECT_EQ(d["output"]["name"], "1.5");
  EXPECT_EQ(d["output"]["frames"], true);
}

TEST(JsonOverride, BadAssignmentsNameThePath) {
  json d = doc(R"({"time": {"dt": 0.01}, "list": [1, 2]})");
  expect_input_error([&] { apply_override(d, "time.dt", "--set"); }, {"--set:time.dt:", "key.path=value"});
  expect_input_error([&] { apply_override(d, "=3", "--set"); }, {"key.path=value"});
  expect_input_error([&] { apply_override(d, "time..dt=3", "--set"); }, {"empty key"});
  expect_input_error([&] { apply_override(d, "time.dt.x=3", "--set"); },
                     {"'time.dt' is a number, not an object"});
  expect_input_error([&] { apply_override(d, "list.5=3", "--set"); }, {"index 5 is past the end"});
  expect_input_error([&] { apply_override(d, "list.first=3", "--set"); }, {"is an array", "not an index"});
  // A refused override leaves the document as it was.
  EXPECT_EQ(d, doc(R"({"time": {"dt": 0.01}, "list": [1, 2]})"));
}

TEST(NumberRange, DescribesAndContains) {
  EXPECT_EQ(NumberRange::positive().describe(), "> 0");
  EXPECT_EQ(NumberRange::non_negative().describe(), ">= 0");
  EXPECT_EQ(NumberRange::half_open(0, 0.5).describe(), "in [0, 0.5)");
  EXPECT_EQ(NumberRange::open(-1, 1).describe(), "in (-1, 1)");
  EXPECT_FALSE(NumberRange::positive().contains(0.0));
  EXPECT_TRUE(NumberRange::non_negative().contains(0.0));
  EXPECT_FALSE(NumberRange::half_open(0, 0.5).contains(0.5));
  EXPECT_TRUE(NumberRange::closed(0, 0.5).contains(0.5));
  EXPECT_EQ(edit_distance("durration", "duration"), 1u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("mse", "mes"), 1u);  // a transposition is one edit
}

}  // namespace
}  // namespace softcut::scenes
