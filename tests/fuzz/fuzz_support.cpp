#include "fuzz_support.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <system_error>

namespace softcut::fuzz {

void check_reader(const std::function<scenes::MeshFileData()>& read) {
  scenes::MeshFileData data;
  try {
    data = read();
  } catch (const scenes::InputError& error) {
    // The expected answer to a bad file; SOFTCUT_FUZZ_PRINT=1 shows it (to review messages).
    static const bool print = std::getenv("SOFTCUT_FUZZ_PRINT") != nullptr;
    if (print) std::fprintf(stderr, "InputError: %s\n", error.what());
    return;
  }
  // The readers accept a boundary that is not a 2-manifold at an edge or a vertex (parts that
  // touch, as a mesh written after cuts has); every other violation is a finding.
  for (const fem::MeshViolation& violation : data.mesh.validate()) {
    if (violation.kind == fem::MeshViolation::Kind::non_manifold_boundary_edge ||
        violation.kind == fem::MeshViolation::Kind::non_manifold_boundary_vertex)
      continue;
    std::fprintf(stderr, "reader returned an invalid mesh: %s\n", violation.message.c_str());
    std::abort();
  }
  if (data.tet_physical_tag.size() != data.mesh.num_tets()) {
    std::fprintf(stderr, "reader returned %zu physical tags for %zu tets\n",
                 data.tet_physical_tag.size(), static_cast<std::size_t>(data.mesh.num_tets()));
    std::abort();
  }
  if (std::getenv("SOFTCUT_FUZZ_PRINT") != nullptr)
    std::fprintf(stderr, "valid mesh: %zu nodes, %zu tets\n",
                 static_cast<std::size_t>(data.mesh.num_nodes()),
                 static_cast<std::size_t>(data.mesh.num_tets()));
  if (data.mesh.num_tets() == 0) {
    std::fprintf(stderr, "reader returned a mesh without tets\n");
    std::abort();
  }
}

namespace {

struct ScratchFolder {
  ScratchFolder()
      : path(std::filesystem::temp_directory_path() /
             ("softcut-fuzz-" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path);
  }
  ~ScratchFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
  std::filesystem::path path;
};

}  // namespace

const std::filesystem::path& scratch_folder() {
  static const ScratchFolder folder;
  return folder.path;
}

std::filesystem::path write_scratch_file(const std::string& name, std::string_view bytes) {
  const auto file = scratch_folder() / name;
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) {
    std::fprintf(stderr, "cannot write the scratch file %s\n", file.c_str());
    std::abort();
  }
  return file;
}

}  // namespace softcut::fuzz

// VTK 9.1's readers leak the arrays they had allocated when they give up on a malformed file
// (e.g. vtkUnstructuredGridReader on an unknown keyword after CELLS, vtkXMLUnstructuredGridReader
// on an unparsable types array): about 1.5 KB per bad file, inside VTK, which softcut cannot
// free. LeakSanitizer is told to ignore leaks allocated from VTK's libraries so that the fuzzers
// keep looking for findings in softcut's own code (which holds VTK objects only through
// vtkNew / vtkSmartPointer).
extern "C" const char* __lsan_default_suppressions() { return "leak:libvtk\n"; }
