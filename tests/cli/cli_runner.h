#pragma once
// Running the softcut CLI from the CLI tests: one shell command line, its exit code and output.
// SOFTCUT_CLI (a compile definition of the test target) is the path of the built executable.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace softcut::cli_testing {

struct CommandResult {
  int exit_code = -1;   // -1 if the command could not start or did not exit normally
  std::string output;   // what the command line printed (stdout, and stderr when merged)
};

// Runs a shell command line and collects its stdout (and stderr with `merge_stderr`).
inline CommandResult run_shell(const std::string& script, bool merge_stderr = true) {
  const std::string command = script + (merge_stderr ? " 2>&1" : " 2>/dev/null");
  CommandResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), static_cast<int>(buffer.size()), pipe) != nullptr)
    result.output += buffer.data();
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

// Single-quoted for the shell. (Built by append: GCC 12 warns falsely, -Wrestrict, on
// "'" + std::string.)
inline std::string shell_quoted(const std::filesystem::path& path) {
  std::string text(1, '\'');
  text.append(path.string()).push_back('\'');
  return text;
}

// `softcut ARGUMENTS` (ARGUMENTS as the shell reads them).
inline CommandResult run_softcut(const std::string& arguments, bool merge_stderr = true) {
  return run_shell(shell_quoted(SOFTCUT_CLI) + " " + arguments, merge_stderr);
}

// A script that may use "$SOFTCUT" for the CLI (pipelines, kill, background jobs).
inline CommandResult run_with_softcut(const std::string& script) {
  return run_shell("SOFTCUT=" + shell_quoted(SOFTCUT_CLI) + "; " + script);
}

inline std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace softcut::cli_testing
