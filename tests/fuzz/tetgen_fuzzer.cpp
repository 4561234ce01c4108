// libFuzzer target: TetGen .node + .ele. The input is the .node file, a NUL byte, then the .ele
// file (no NUL: all of it is the .node file and the .ele file is empty); both are written to
// temp files and read through read_mesh(), alternately by either name.
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t split = input.find('\0');
  const std::string_view node = input.substr(0, split);
  const std::string_view ele = split == std::string_view::npos ? std::string_view() : input.substr(split + 1);
  const auto node_file = softcut::fuzz::write_scratch_file("fuzz.node", node);
  const auto ele_file = softcut::fuzz::write_scratch_file("fuzz.ele", ele);
  const auto& named = size % 2 == 0 ? node_file : ele_file;
  softcut::fuzz::check_reader([&] { return softcut::scenes::read_mesh(named); });
  return 0;
}
