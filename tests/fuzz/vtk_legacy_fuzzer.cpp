// libFuzzer target: legacy .vtk through VTK, from a temp file.
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = softcut::fuzz::write_scratch_file(
      "fuzz.vtk", std::string_view(reinterpret_cast<const char*>(data), size));
  softcut::fuzz::check_reader([&] { return softcut::scenes::read_mesh(file); });
  return 0;
}
