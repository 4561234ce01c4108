#pragma once
// The `softcut` subcommands. Each returns the process exit code and throws InputError (exit 2)
// for bad input; main() maps every other exception to exit 1.

#include <span>
#include <string>
#include <vector>

namespace softcut::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitNumericalFailure = 3;  // softcut run: the simulation diverged or a solve failed
inline constexpr int kExitInterrupted = 130;     // softcut run: stopped by Ctrl-C (128 + SIGINT)

// Bad command-line use: unknown option, missing argument. Reported like bad input (exit 2).
struct UsageError {
  std::string message;
};

// softcut info MESH [--json]
int run_info(std::span<const std::string> args);
// softcut convert IN OUT
int run_convert(std::span<const std::string> args);
// softcut validate SCENE [--set key.path=value]...
int run_validate(std::span<const std::string> args);
// softcut render MESH OUT.png [--cut-away PX,PY,PZ,NX,NY,NZ] [--view RX,RZ] [--size W,H]
int run_render(std::span<const std::string> args);
// softcut run SCENE [--out DIR] [--set key.path=value]... [--quiet]
int run_run(std::span<const std::string> args);

// Splits "--set K=V" / "--set=K=V" overrides from the positional arguments; other options are
// UsageErrors.
std::vector<std::string> take_overrides(std::span<const std::string> args, std::vector<std::string>& positional);

}  // namespace softcut::cli
