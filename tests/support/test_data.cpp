#include "test_data.h"

#include <gtest/gtest.h>

#include <cstdlib>

namespace softcut::testing {

std::filesystem::path external_data_dir() {
  if (const char* dir = std::getenv("SOFTCUT_EXTERNAL_DATA"); dir != nullptr && *dir != '\0')
    return dir;
  return SOFTCUT_DEFAULT_EXTERNAL_DATA;
}

bool external_data_required() {
  const char* dir = std::getenv("SOFTCUT_EXTERNAL_DATA");
  return dir != nullptr && *dir != '\0';
}

std::filesystem::path external_mesh(const std::string& relative_path) {
  const auto path = external_data_dir() / relative_path;
  if (std::filesystem::exists(path)) return path;
  if (external_data_required())
    ADD_FAILURE() << "SOFTCUT_EXTERNAL_DATA is set but " << path << " is missing";
  return {};
}

std::filesystem::path source_dir() { return SOFTCUT_SOURCE_DIR; }

}  // namespace softcut::testing
