#pragma once
// Test helpers for the mesh file tests: a scratch folder per test, files written from strings or
// bytes, and a check that a call throws InputError with the expected parts in its message.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <iterator>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "softcut/scenes/input_error.h"

namespace softcut::testing {

// A fresh folder under the system temp folder, removed with its content at the end of the test.
class ScratchFolder {
 public:
  ScratchFolder() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string("softcut-") + info->test_suite_name() + "-" + info->name();
    for (char& c : name)
      if (c == '/') c = '_';
    path_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;

  const std::filesystem::path& path() const { return path_; }

  std::filesystem::path write(const std::string& name, std::string_view bytes) const {
    const auto file = path_ / name;
    std::ofstream out(file, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return file;
  }

  // Names in the folder (to check that no temporary file is left behind).
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(path_))
      names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

 private:
  std::filesystem::path path_;
};

inline std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Builds binary test files: text and values in this machine's byte order (little-endian on
// every platform the project supports, which is what gmsh binary files hold).
class BinaryBytes {
 public:
  BinaryBytes& text(std::string_view s) {
    bytes_.append(s);
    return *this;
  }
  template <class T>
  BinaryBytes& value(T v) {
    static_assert(std::is_trivially_copyable_v<T>);
    char raw[sizeof(T)];
    std::memcpy(raw, &v, sizeof(T));
    bytes_.append(raw, sizeof(T));
    return *this;
  }
  BinaryBytes& i32(std::int32_t v) { return value(v); }
  BinaryBytes& u64(std::uint64_t v) { return value(v); }
  BinaryBytes& f64(double v) { return value(v); }
  const std::string& bytes() const { return bytes_; }
  std::size_t size() const { return bytes_.size(); }

 private:
  std::string bytes_;
};

// Expects `call` to throw InputError whose message contains every one of `parts`.
inline void expect_input_error(const std::function<void()>& call,
                               std::initializer_list<std::string_view> parts) {
  try {
    call();
    ADD_FAILURE() << "no InputError thrown";
  } catch (const scenes::InputError& error) {
    const std::string message = error.what();
    for (std::string_view part : parts)
      EXPECT_NE(message.find(part), std::string::npos)
          << "message \"" << message << "\" lacks \"" << part << "\"";
  } catch (const std::exception& other) {
    ADD_FAILURE() << "threw something other than InputError: " << other.what();
  }
}

}  // namespace softcut::testing
