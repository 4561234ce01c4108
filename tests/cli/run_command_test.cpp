// softcut run: the output folder of a completed run, a numerical failure (exit 3) that keeps the
// last good frame, Ctrl-C (exit 130) after a complete step, and bad scenes (exit 2).

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <map>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "test_data.h"

namespace {

using softcut::cli_testing::CommandResult;
using softcut::cli_testing::read_text;
using softcut::cli_testing::run_with_softcut;
using softcut::cli_testing::shell_quoted;

std::size_t count_lines(const std::string& text) {
  std::size_t lines = 0;
  for (char c : text) lines += c == '\n';
  return lines;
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

  // The kidney scene run with `settings` is bad input (exit code 2) whose message holds `expected`.
  void expect_kidney_run_refused(const std::string& settings, const std::string& expected) const {
    const auto result = run_with_softcut("\"$SOFTCUT\" run " + scene("kidney-hybrid-cut.json") + " --out " + out() +
                                         " " + settings);
    EXPECT_EQ(result.exit_code, 2) << settings;
    EXPECT_NE(result.output.find(expected), std::string::npos) << result.output;
  }

  std::filesystem::path out_;
};

TEST_F(RunCommand, CompletedRunWritesFramesMetricsAndSummary) {
  const auto result = run_with_softcut("\"$SOFTCUT\" run " + scene("beam-sag.json") + " --out " + out() +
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
  const auto result = run_with_softcut("\"$SOFTCUT\" run " + scene("beam-sag.json") + " --out " + out() +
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
  const auto result = run_with_softcut("\"$SOFTCUT\" run " + scene("beam-sag.json") + " --out " + out() +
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
  const auto bad = run_with_softcut("\"$SOFTCUT\" run " + scene("beam-sag.json") + " --out " + out() + " --set time.dt=-1");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("beam-sag.json:time.dt: must be > 0"), std::string::npos) << bad.output;
  EXPECT_FALSE(std::filesystem::exists(out_)) << "a refused scene must not create outputs";
  EXPECT_EQ(run_with_softcut("\"$SOFTCUT\" run").exit_code, 2);
  EXPECT_EQ(run_with_softcut("\"$SOFTCUT\" run " + scene("beam-sag.json") + " --out").exit_code, 2);
  const auto empty_selection = run_with_softcut("\"$SOFTCUT\" run " + scene("beam-sag.json") + " --out " + out() +
                                         " --set 'constraints.0.select.half_space.point=[-5, 0, 0]'");
  EXPECT_EQ(empty_selection.exit_code, 2);
  EXPECT_NE(empty_selection.output.find("constraints[0].select: selects no node"), std::string::npos)
      << empty_selection.output;
}

TEST_F(RunCommand, BeamCutEndsInTwoValidPieces) {
  const auto result = run_with_softcut("\"$SOFTCUT\" run " + scene("beam-cut.json") + " --out " + out() +
                                " --set time.duration=1.1 --set output.frames_every=1000 --quiet");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const auto summary = nlohmann::json::parse(read_text(out_ / "summary.json"));
  EXPECT_EQ(summary["status"], "completed");
  EXPECT_GT(summary["tets"].get<int>(), 480) << "the cut subdivided tets";
  // The last frame, read back by softcut info: a valid mesh in two pieces.
  const auto info = run_with_softcut("\"$SOFTCUT\" info " + shell_quoted(out_ / "frames" / "000001.vtu") + " --json");
  ASSERT_EQ(info.exit_code, 0) << info.output;
  const auto json = nlohmann::json::parse(info.output);
  EXPECT_EQ(json["components"], 2);
  EXPECT_EQ(json["valid"], true);
}

// pcg-factor keeps a factor of the rest matrix and modifies it after the cut: beam-cut's drooping
// end makes the merged matrix indefinite, and the solver must fall back to the current matrix.
TEST_F(RunCommand, BeamCutRunsWithTheConstantFactorPreconditioner) {
  const auto result = run_with_softcut("\"$SOFTCUT\" run " + scene("beam-cut.json") + " --out " + out() +
                                " --set time.duration=0.4 --set solver.type=pcg-factor --quiet");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const auto summary = nlohmann::json::parse(read_text(out_ / "summary.json"));
  EXPECT_EQ(summary["status"], "completed");
  EXPECT_GT(summary["tets"].get<int>(), 480) << "the cut subdivided tets";
}

TEST_F(RunCommand, SnappingForAVariantThatCannotSnapIsBadInputNamingIt) {
  // Element deletion removes tets whole: it has nothing to snap.
  expect_kidney_run_refused("--set cutter.variant=element-deletion --set cutter.snap_threshold=0.15",
                            "cutter.snap_threshold: snapping is not built yet for the 'element-deletion' cutter");
}

TEST_F(RunCommand, SymmetricPatternsForAVariantWithoutThemAreBadInputNamingTheKey) {
  expect_kidney_run_refused("--set cutter.variant=mes --set cutter.face_rule=chord-midpoint",
                            "cutter.face_rule: the symmetric patterns (chord-midpoint) are built only for");
  expect_kidney_run_refused("--set cutter.face_rule=midpoints", "cutter.face_rule");
}

// ---- The extreme scenes (scenes/extreme-*.json) and the verification mode ----

// metrics.csv as columns by name; empty fields (not measured) are NaN.
std::map<std::string, std::vector<double>> read_metrics(const std::filesystem::path& file) {
  std::istringstream rows(read_text(file));
  std::string line, name;
  std::getline(rows, line);
  std::vector<std::string> names;
  std::istringstream header(line);
  while (std::getline(header, name, ',')) names.push_back(name);
  std::map<std::string, std::vector<double>> columns;
  while (std::getline(rows, line)) {
    std::istringstream fields(line);
    std::string field;
    for (const std::string& column : names) {
      if (!std::getline(fields, field, ',')) field.clear();
      columns[column].push_back(field.empty() ? std::nan("") : std::stod(field));
    }
  }
  return columns;
}

// Total energy (kinetic + elastic + potential) of each row that measured it.
std::vector<double> total_energies(std::map<std::string, std::vector<double>>& metrics) {
  std::vector<double> totals;
  for (std::size_t row = 0; row < metrics["step"].size(); ++row) {
    const double total = metrics["kinetic_energy"][row] + metrics["elastic_energy"][row] + metrics["potential_energy"][row];
    if (!std::isnan(total)) totals.push_back(total);
  }
  return totals;
}

class ExtremeScene : public RunCommand {
 protected:
  // Runs a shipped scene for `duration` seconds and expects it to complete.
  void run_to_completion(const char* name, const std::string& duration) {
    const auto result = run_with_softcut("\"$SOFTCUT\" run " + scene(name) + " --out " + out() + " --set time.duration=" +
                                  duration + " --set output.frames_every=1000 --quiet");
    ASSERT_EQ(result.exit_code, 0) << result.output;
    const auto summary = nlohmann::json::parse(read_text(out_ / "summary.json"));
    EXPECT_EQ(summary["status"], "completed");
    EXPECT_GT(summary["tets"].get<int>(), 480) << "the cut subdivided tets";
  }
  // The last frame (frame 1: frames_every is beyond the run), read back by softcut info.
  nlohmann::json last_frame_info() {
    const auto info = run_with_softcut("\"$SOFTCUT\" info " + shell_quoted(out_ / "frames" / "000001.vtu") + " --json");
    EXPECT_EQ(info.exit_code, 0) << info.output;
    return nlohmann::json::parse(info.output);
  }
  // Every cutting step was verified against a rebuild within the limits Simulation enforces
  // (1e-12 for matrices and right-hand side; 1e-9 of the step's change for CHOLMOD's solution),
  // and the verified steps are those with FEM update work.
  void expect_verified_cuts(std::map<std::string, std::vector<double>>& metrics) {
    int verified = 0;
    for (std::size_t row = 0; row < metrics["step"].size(); ++row) {
      const bool edited = metrics["tets_recomputed"][row] > 0 || metrics["rows_patched"][row] > 0;
      EXPECT_EQ(edited, !std::isnan(metrics["verify_max_rel_diff"][row])) << "row " << row;
      if (!edited) continue;
      ++verified;
      EXPECT_GT(metrics["rebuild_ms"][row], 0.0) << "row " << row;
      EXPECT_LE(metrics["verify_max_rel_diff"][row], 1e-12) << "row " << row;
      EXPECT_LE(metrics["verify_solution_rel_diff"][row], 1e-9) << "row " << row;
    }
    EXPECT_GE(verified, 3) << "the blade crossed the beam over several steps";
  }
  // Energy stays bounded: the damped beam under gravity never gains total energy beyond
  // rounding (1e-9 of the initial potential energy), however extreme the material.
  void expect_energy_bounded(std::map<std::string, std::vector<double>>& metrics) {
    const std::vector<double> totals = total_energies(metrics);
    ASSERT_GT(totals.size(), 2u);
    for (std::size_t i = 1; i < totals.size(); ++i)
      EXPECT_LE(totals[i], totals[0] + 1e-9 * std::abs(totals[0])) << "probe " << i;
  }
  // A cut of the beam next to its node layer x = 5 (the two grazing scenes): verified FEM
  // updates, bounded energy, sliver sub-tets that do not invert, two valid pieces.
  void expect_cut_through_with_slivers() {
    auto metrics = read_metrics(out_ / "metrics.csv");
    expect_verified_cuts(metrics);
    expect_energy_bounded(metrics);
    // The sub-tets beside the layer are slivers (measured: 1e-4 degrees), yet none inverts.
    const std::vector<double>& dihedral = metrics["min_dihedral_deg"];
    EXPECT_LT(dihedral.back(), 0.01);
    EXPECT_GT(dihedral.back(), 0.0);
    for (double inverted : metrics["inverted"]) EXPECT_TRUE(std::isnan(inverted) || inverted == 0.0);
    const auto info = last_frame_info();
    EXPECT_EQ(info["valid"], true);
    EXPECT_EQ(info["components"], 2);
  }
};

TEST_F(ExtremeScene, NearlyIncompressibleTissueIsCutThroughIntoTwoValidPieces) {
  run_to_completion("extreme-nu0499.json", "1.1");
  auto metrics = read_metrics(out_ / "metrics.csv");
  expect_verified_cuts(metrics);
  expect_energy_bounded(metrics);
  for (double inverted : metrics["inverted"]) EXPECT_EQ(inverted, 0.0);
  const auto info = last_frame_info();
  EXPECT_EQ(info["valid"], true);
  EXPECT_EQ(info["components"], 2);
}

TEST_F(ExtremeScene, SteelStiffTissueIsCutThroughWithAnIllConditionedButFiniteStep) {
  run_to_completion("extreme-stiff.json", "1.1");
  auto metrics = read_metrics(out_ / "metrics.csv");
  expect_verified_cuts(metrics);
  expect_energy_bounded(metrics);
  // h^2 K dominates M + h^2 K: the condition estimate is far above that of soft tissue, and the
  // explicit critical step far below dt. Bounds with a wide margin around the measured 4e7 and 6e-5 s.
  double largest_condition = 0.0, smallest_critical_dt = 1.0;
  for (std::size_t row = 0; row < metrics["step"].size(); ++row) {
    if (!std::isnan(metrics["condition_estimate"][row]))
      largest_condition = std::max(largest_condition, metrics["condition_estimate"][row]);
    if (!std::isnan(metrics["critical_dt"][row])) smallest_critical_dt = std::min(smallest_critical_dt, metrics["critical_dt"][row]);
  }
  EXPECT_GT(largest_condition, 1e6);
  EXPECT_LT(smallest_critical_dt, 1e-3);
  const auto info = last_frame_info();
  EXPECT_EQ(info["valid"], true);
  EXPECT_EQ(info["components"], 2);
}

// The blade exactly on the node layer (before the symbolic perturbation the run stopped at the
// first contact, step 26): its points sit 1e-6 of their edges from the layer, as a blade beside it.
TEST_F(ExtremeScene, AnExactlyGrazingBladeCutsThroughLikeOneBesideTheLayer) {
  run_to_completion("extreme-grazing-cut.json", "1.1");
  expect_cut_through_with_slivers();
}

TEST_F(ExtremeScene, ABladeOneMicrometreOffTheNodeLayerCutsThroughWithSlivers) {
  run_to_completion("extreme-near-grazing-cut.json", "1.1");
  expect_cut_through_with_slivers();
}

// A blade shorter than the beam is wide descends through it (cutting/README.md, "The blade tip"):
// its tip's path ends the cut, so the beam is slit through its height but stays one piece, and
// every cut is verified against a rebuild like the through-cuts.
TEST_F(ExtremeScene, ABladeShorterThanTheBeamSlitsItAndLeavesItInOnePiece) {
  run_to_completion("beam-slit-cut.json", "1.1");
  auto metrics = read_metrics(out_ / "metrics.csv");
  expect_verified_cuts(metrics);
  expect_energy_bounded(metrics);
  const auto info = last_frame_info();
  EXPECT_EQ(info["valid"], true);
  EXPECT_EQ(info["components"], 1);
}

// The scene flag reaches the simulation: fem.update=verify on beam-cut fills the verification
// columns; the default (local) leaves them empty.
TEST_F(RunCommand, TheFemUpdateFlagSelectsVerification) {
  const auto verified = run_with_softcut("\"$SOFTCUT\" run " + scene("beam-cut.json") + " --out " + out() +
                                  " --set time.duration=0.6 --set fem.update=verify --set output.frames_every=1000 --quiet");
  ASSERT_EQ(verified.exit_code, 0) << verified.output;
  auto metrics = read_metrics(out_ / "metrics.csv");
  int verified_rows = 0;
  for (double d : metrics["verify_max_rel_diff"]) verified_rows += !std::isnan(d);
  EXPECT_GT(verified_rows, 0);
  std::filesystem::remove_all(out_);
  const auto local = run_with_softcut("\"$SOFTCUT\" run " + scene("beam-cut.json") + " --out " + out() +
                               " --set time.duration=0.6 --set output.frames_every=1000 --quiet");
  ASSERT_EQ(local.exit_code, 0) << local.output;
  metrics = read_metrics(out_ / "metrics.csv");
  for (double d : metrics["verify_max_rel_diff"]) EXPECT_TRUE(std::isnan(d));
  const auto bad = run_with_softcut("\"$SOFTCUT\" run " + scene("beam-cut.json") + " --out " + out() + " --set fem.update=check");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("fem.update:"), std::string::npos) << bad.output;
}

}  // namespace
