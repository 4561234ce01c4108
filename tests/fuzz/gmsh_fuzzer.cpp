// libFuzzer target: gmsh .msh (every version), from bytes in memory.
#include "fuzz_support.h"
#include "mesh_format_readers.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  softcut::fuzz::check_reader([&] { return softcut::scenes::detail::read_gmsh(bytes, "fuzz.msh"); });
  return 0;
}
