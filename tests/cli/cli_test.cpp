// The CLI contract later issues build on: exit codes 0 / 2 / 1, `info --json` keys and values.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <fstream>
#include <string>

#include "cli_runner.h"
#include "test_data.h"

namespace {

using softcut::cli_testing::CommandResult;
using softcut::cli_testing::run_softcut;
using softcut::cli_testing::shell_quoted;

TEST(Cli, HelpListsTheCommands) {
  const auto result = run_softcut("--help");
  EXPECT_EQ(result.exit_code, 0);
  EXPECT_NE(result.output.find("softcut info MESH"), std::string::npos);
  EXPECT_NE(result.output.find("softcut convert IN OUT"), std::string::npos);
}

TEST(Cli, UnknownCommandIsBadInput) {
  const auto result = run_softcut("frobnicate");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.output.find("unknown command 'frobnicate'"), std::string::npos);
}

TEST(Cli, InfoOnMissingFileIsBadInputNamingTheFile) {
  const auto result = run_softcut("info /nonexistent/organ.msh");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.output.find("/nonexistent/organ.msh"), std::string::npos) << result.output;
}

TEST(Cli, InfoOnMalformedFileIsBadInputNamingTheLine) {
  const auto file = std::filesystem::temp_directory_path() / "softcut_cli_bad.msh";
  std::ofstream(file) << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n1 0 0 0\n2 1 0 zero\n3 0 1 0\n"
                          "4 0 0 1\n$EndNodes\n$Elements\n1\n1 4 0 1 2 3 4\n$EndElements\n";
  const auto result = run_softcut("info " + shell_quoted(file));
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.output.find(file.string()), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("line 7"), std::string::npos) << result.output;
  std::filesystem::remove(file);
}

TEST(Cli, InfoJsonOnTheBunny) {
  SOFTCUT_EXTERNAL_FILE_OR_RETURN(bunny, "ipc/bunny.msh");
  const auto result = run_softcut("info " + shell_quoted(bunny) + " --json", /*merge_stderr=*/false);
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const auto info = nlohmann::json::parse(result.output);
  // Counts from ../shared/data/README.md.
  EXPECT_EQ(info.at("nodes"), 4670);
  EXPECT_EQ(info.at("tets"), 19379);
  EXPECT_EQ(info.at("components"), 1);
  EXPECT_EQ(info.at("valid"), true);
  EXPECT_TRUE(info.at("violations").empty());
  EXPECT_GT(info.at("boundary_faces").get<int>(), 0);
  // Closed surface of triangles: every edge in two faces, so 3 F = 2 E and F is even.
  EXPECT_EQ(info.at("boundary_faces").get<int>() % 2, 0);
  EXPECT_GT(info.at("volume").get<double>(), 0.0);
  const double qar = info.at("QAR");
  EXPECT_GT(qar, 0.0);
  EXPECT_LE(qar, 1.0);
  EXPECT_GE(info.at("AvgD").get<double>(), 0.0);
  const double min_dihedral = info.at("min_dihedral_deg");
  EXPECT_GT(min_dihedral, 0.0);
  EXPECT_LT(min_dihedral, 70.53);
}

TEST(Cli, InfoTextReportsValidity) {
  const auto kidney = softcut::testing::source_dir() / "scenes/meshes/kidney.msh";
  const auto result = run_softcut("info " + shell_quoted(kidney));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("valid             yes"), std::string::npos) << result.output;
}

// Two tets on the same side of their shared face (a frame with a tet folded over its neighbour):
// render refuses the file, naming the element, unless --no-check, which draws it with a warning.
TEST(Cli, RenderRefusesTetsThatDoNotFitUnlessNoCheck) {
  const auto dir = std::filesystem::temp_directory_path();
  const auto file = dir / "softcut_cli_folded.msh";
  const auto picture = dir / "softcut_cli_folded.png";
  std::filesystem::remove(picture);
  std::ofstream(file) << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n5\n1 0 0 0\n2 1 0 0\n3 0 1 0\n"
                          "4 0.2 0.2 1\n5 0.3 0.3 0.5\n$EndNodes\n$Elements\n2\n1 4 0 1 2 3 4\n2 4 0 1 2 3 5\n"
                          "$EndElements\n";
  const auto refused = run_softcut("render " + shell_quoted(file) + " " + shell_quoted(picture));
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find("element"), std::string::npos) << refused.output;
  EXPECT_FALSE(std::filesystem::exists(picture));
  const auto drawn = run_softcut("render " + shell_quoted(file) + " " + shell_quoted(picture) + " --no-check");
  EXPECT_EQ(drawn.exit_code, 0) << drawn.output;
  EXPECT_NE(drawn.output.find("warning (--no-check)"), std::string::npos) << drawn.output;
  EXPECT_TRUE(std::filesystem::exists(picture));
  EXPECT_GT(std::filesystem::exists(picture) ? std::filesystem::file_size(picture) : 0u, 100u);
  std::filesystem::remove(file);
  std::filesystem::remove(picture);
}

TEST(Cli, ConvertRoundTripKeepsCounts) {
  const auto kidney = softcut::testing::source_dir() / "scenes/meshes/kidney.msh";
  const auto out = std::filesystem::temp_directory_path() / "softcut_cli_kidney.vtu";
  const auto converted = run_softcut("convert " + shell_quoted(kidney) + " " + shell_quoted(out));
  ASSERT_EQ(converted.exit_code, 0) << converted.output;
  const auto original = nlohmann::json::parse(run_softcut("info " + shell_quoted(kidney) + " --json", false).output);
  const auto round_trip = nlohmann::json::parse(run_softcut("info " + shell_quoted(out) + " --json", false).output);
  EXPECT_EQ(round_trip.at("nodes"), original.at("nodes"));
  EXPECT_EQ(round_trip.at("tets"), original.at("tets"));
  EXPECT_EQ(round_trip.at("QAR"), original.at("QAR"));
  EXPECT_EQ(round_trip.at("volume"), original.at("volume"));
  std::filesystem::remove(out);
}

TEST(Cli, ConvertWithoutArgumentsIsUsageError) {
  EXPECT_EQ(run_softcut("convert only-one.msh").exit_code, 2);
  EXPECT_EQ(run_softcut("info").exit_code, 2);
  EXPECT_EQ(run_softcut("info a.msh --frob").exit_code, 2);
}

TEST(Cli, ValidateAcceptsTheShippedSceneAndAppliesOverrides) {
  const auto scene = softcut::testing::source_dir() / "scenes/kidney-hybrid-cut.json";
  const auto ok = run_softcut("validate " + shell_quoted(scene) + " --set cutter.variant=mes --set time.dt=0.01");
  ASSERT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_NE(ok.output.find("valid scene 'kidney-hybrid-cut'"), std::string::npos) << ok.output;
  // The scene lasts 0.75 s: 75 steps of the overridden dt.
  EXPECT_NE(ok.output.find("75 steps of 0.01 s"), std::string::npos) << ok.output;
  EXPECT_NE(ok.output.find("cutter      mes"), std::string::npos) << ok.output;
}

TEST(Cli, ValidateReportsBadScenesWithTheJsonPath) {
  const auto scene = softcut::testing::source_dir() / "scenes/kidney-hybrid-cut.json";
  const auto bad = run_softcut("validate " + shell_quoted(scene) + " --set material.poisson_ratio=0.5");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("kidney-hybrid-cut.json:material.poisson_ratio: must be in (-1, 0.5), got 0.5"),
            std::string::npos)
      << bad.output;
  EXPECT_EQ(run_softcut("validate").exit_code, 2);
  EXPECT_EQ(run_softcut("validate " + shell_quoted(scene) + " --set").exit_code, 2);
  const auto missing = run_softcut("validate /nonexistent/scene.json");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find("/nonexistent/scene.json"), std::string::npos) << missing.output;
}

}  // namespace
