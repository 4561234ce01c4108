#pragma once
// What every mesh reader fuzzer checks: any input gives either a mesh that validates clean (but
// for a non-manifold boundary edge or vertex, which the readers accept) or one InputError.
// Another exception escapes to libFuzzer (a finding); a bad mesh aborts (a finding).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

#include "softcut/scenes/mesh_reader.h"

namespace softcut::fuzz {

// Calls `read`; returns normally for a valid mesh or an InputError, aborts for an invalid mesh.
void check_reader(const std::function<scenes::MeshFileData()>& read);

// A folder of this process under the temp folder (created once, removed at exit), for the readers
// that take a path.
const std::filesystem::path& scratch_folder();

// Writes `bytes` to scratch_folder() / name and returns the path.
std::filesystem::path write_scratch_file(const std::string& name, std::string_view bytes);

}  // namespace softcut::fuzz
