#pragma once
// Where tests find meshes: the real meshes made by others (SOFTCUT_EXTERNAL_DATA, normally
// ../shared/data) and the meshes shipped in this repository.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace softcut::testing {

// The external data folder. When SOFTCUT_EXTERNAL_DATA is set, this is it (and a missing file is
// a failure); otherwise the default ../shared/data beside the checkout.
std::filesystem::path external_data_dir();

// True when SOFTCUT_EXTERNAL_DATA is set: tests needing external files must then fail, not skip.
bool external_data_required();

// Full path of a file under the external data folder (e.g. "ipc/bunny.msh"), or an empty path if
// it is missing (after recording a test failure when external data is required).
std::filesystem::path external_mesh(const std::string& relative_path);

// Root of the source tree (for shipped meshes and scenes).
std::filesystem::path source_dir();

}  // namespace softcut::testing

// In a test body: binds `var` to the external file, or ends the test: failed when
// SOFTCUT_EXTERNAL_DATA is set (external_mesh recorded the failure), skipped otherwise.
#define SOFTCUT_EXTERNAL_FILE_OR_RETURN(var, relative_path)                         \
  const std::filesystem::path var = ::softcut::testing::external_mesh(relative_path); \
  if (var.empty()) {                                                                 \
    if (!::softcut::testing::external_data_required())                               \
      GTEST_SKIP() << "external data not found; set SOFTCUT_EXTERNAL_DATA";          \
    return;                                                                          \
  }
