// softcut run: the output folder of a completed run, a numerical failure (exit 3) that keeps the
// last good frame, Ctrl-C (exit 130) after a complete step, and bad scenes (exit 2).

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include "test_data.h"

namespace {

struct CommandResult {
  int exit_code = -1;
  std::string output;
};

// Runs a shell command line (with the CLI as "$SOFTCUT") and collects stdout + stderr.
CommandResult run_shell(const std::string& script) {
  const std::string command = "SOFTCUT='" + std::string(SOFTCUT_CLI) + "'; " + script + " 2>&1";
  CommandResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), static_cast<int>(buffer.size()), pipe) != nullptr) result.output += buffer.data();
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::size_t count_lines(const std::string& text) {
  std::size_t lines = 0;
  for (char c : text) lines += c == '\n';
  return lines;
}

// Single-quoted for the shell (built by append: GCC 12 warns falsely, -Wrestrict, on "'" + string).
std::string shell_quoted(const std::filesystem::path& path) {
  std::string text(1, '\'');
  text.append(path.string()).push_back('\'');
  return text;
}

class RunCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    out_ = std::filesystem::temp_directory_path() / (std::string("softcut-run-") + info->name());
    std::filesystem::remove_all(out_);
  }
  void TearDown() override { std::filesystem::remove_all(out_); }

  std::string scene(const char* name) const { return shell_quoted(softcut::testing::source_dir() / "scenes" / name); }
  std::string out() const { return shell_quoted(out_); }

  std::filesystem::path out_;
};

TEST_F(RunCommand, CompletedRunWritesFramesMetricsAndSummary) {
  const auto result = run_shell("\"$SOFTCUT\" run " + scene("beam-sag.json") + " --out " + out() +
                                " --set time.duration=0.2 --set output.frames_every=5 --quiet");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  // 20 steps: frames at steps 0, 5, 10, 15, 20.
  const std::string pvd = read_text(out_ / "scene.pvd");
  std::size_t datasets = 0;
  for (std::size_t at = pvd.find("<DataSet"); at != std::string::npos; at = pvd.find("<DataSet", at + 1)) ++datasets;
  EXPECT_EQ(datasets, 5u) << pvd;
  for (int frame = 0; frame < 5; ++frame)
    EXPECT_TRUE(std::filesystem::exists(out_ / "frames" / ("00000" + std::to_string(frame) + ".vtu")));
  const std::string metrics = read_text(out_ / "metrics.csv");
  EXPECT_EQ(count_lines(metrics), 1u + 21u) << "a header and one row per step, from step 0";
  EXPECT_EQ(metrics.rfind("step,time,nodes,tets,AvgD,QAR,min_dihedral_deg,inverted,kinetic_energy", 0), 0u);
  const auto summary = nlohmann::json::parse(read_text(out_ / "summary.json"));
  EXPECT_EQ(summary["status"], "completed");
  EXPECT_EQ(summary["steps"], 20);
  EXPECT_EQ(summary["tets"], 480);
  // The beam sags: gravity did work, so the potential energy of the last row is below the first.
  std::istringstream rows(metrics);
  std::string header, first, line, last;
  std::getline(rows, header);
  std::getline(rows, first);
  while (std::getline(rows, line)) last = line;
  const auto field = [](const std::string& row, int index) {
    std::istringstream in(row);
    std::string value;
    for (int i = 0; i <= index; ++i) std::getline(in, value, ',');
    return std::stod(value);
  };
  EXPECT_LT(field(last, 10), field(first, 10)) << "potential_energy did not fall";
}

TEST_F(RunCommand, DivergenceIsExitThreeAndKeepsTheLastGoodFrame) {
  // Symplectic Euler far above its critical step (about 1e-4 s for this beam) blows up.
  const auto result = run_shell("\"$SOFTCUT\" run " + scene("beam-sag.json") + " --out " + out() +
                                " --set integrator.type=symplectic-euler --set time.dt=0.01 --quiet");
  ASSERT_EQ(result.exit_code, 3) << result.output;
  EXPECT_NE(result.output.find("failed"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("step "), std::string::npos) << result.output;
  const auto summary = nlohmann::json::parse(read_text(out_ / "summary.json"));
  EXPECT_EQ(summary["status"], "failed");
  EXPECT_LT(summary["steps"].get<int>(), 300);
  // The final frame holds finite numbers only (the state was restored to the last good step).
  const std::string pvd = read_text(out_ / "scene.pvd");
  ASSERT_NE(pvd.find("<DataSet"), std::string::npos);
  const auto last_frame = out_ / "frames" / pvd.substr(pvd.rfind("frames/") + 7, 10);
  const std::string bytes = read_text(last_frame);
  EXPECT_EQ(bytes.find("nan"), std::string::npos);
  EXPECT_EQ(bytes.find("inf"), std::string::npos);
}

TEST_F(RunCommand, CtrlCStopsAfterACompleteStepWithValidOutputs) {
  const auto result = run_shell("\"$SOFTCUT\" run " + scene("beam-sag.json") + " --out " + out() +
                                " --set time.duration=1000 --quiet & pid=$!; sleep 1; kill -INT $pid; wait $pid");
  ASSERT_EQ(result.exit_code, 130) << result.output;
  const auto summary = nlohmann::json::parse(read_text(out_ / "summary.json"));
  EXPECT_EQ(summary["status"], "interrupted");
  const std::string metrics = read_text(out_ / "metrics.csv");
  EXPECT_EQ(count_lines(metrics), 2u + summary["steps"].get<std::size_t>()) << "header + step 0 + each step";
  for (const auto& entry : std::filesystem::recursive_directory_iterator(out_))
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << entry.path();
}

TEST_F(RunCommand, BadScenesAndUsageAreExitTwo) {
  const auto bad = run_shell("\"$SOFTCUT\" run " + scene("beam-sag.json") + " --out " + out() + " --set time.dt=-1");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("beam-sag.json:time.dt: must be > 0"), std::string::npos) << bad.output;
  EXPECT_FALSE(std::filesystem::exists(out_)) << "a refused scene must not create outputs";
  EXPECT_EQ(run_shell("\"$SOFTCUT\" run").exit_code, 2);
  EXPECT_EQ(run_shell("\"$SOFTCUT\" run " + scene("beam-sag.json") + " --out").exit_code, 2);
  const auto empty_selection = run_shell("\"$SOFTCUT\" run " + scene("beam-sag.json") + " --out " + out() +
                                         " --set 'constraints.0.select.half_space.point=[-5, 0, 0]'");
  EXPECT_EQ(empty_selection.exit_code, 2);
  EXPECT_NE(empty_selection.output.find("constraints[0].select: selects no node"), std::string::npos)
      << empty_selection.output;
}

TEST_F(RunCommand, BeamCutEndsInTwoValidPieces) {
  const auto result = run_shell("\"$SOFTCUT\" run " + scene("beam-cut.json") + " --out " + out() +
                                " --set time.duration=1.1 --set output.frames_every=1000 --quiet");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const auto summary = nlohmann::json::parse(read_text(out_ / "summary.json"));
  EXPECT_EQ(summary["status"], "completed");
  EXPECT_GT(summary["tets"].get<int>(), 480) << "the cut subdivided tets";
  // The last frame, read back by softcut info: a valid mesh in two pieces.
  const auto info = run_shell("\"$SOFTCUT\" info " + shell_quoted(out_ / "frames" / "000001.vtu") + " --json");
  ASSERT_EQ(info.exit_code, 0) << info.output;
  const auto json = nlohmann::json::parse(info.output);
  EXPECT_EQ(json["components"], 2);
  EXPECT_EQ(json["valid"], true);
}

TEST_F(RunCommand, AVariantThatIsNotBuiltIsBadInputNamingIt) {
  const auto result = run_shell("\"$SOFTCUT\" run " + scene("kidney-hybrid-cut.json") + " --out " + out() +
                                " --set cutter.variant=mes");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.output.find("kidney-hybrid-cut.json:cutter.variant: the 'mes' cutter is not built yet"),
            std::string::npos)
      << result.output;
  const auto snapping = run_shell("\"$SOFTCUT\" run " + scene("kidney-hybrid-cut.json") + " --out " + out() +
                                  " --set cutter.snap_threshold=0.15");
  EXPECT_EQ(snapping.exit_code, 2);
  EXPECT_NE(snapping.output.find("cutter.snap_threshold: snapping is not built yet"), std::string::npos)
      << snapping.output;
}

}  // namespace
