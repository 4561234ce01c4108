#pragma once
// AtomicFile: a write that never leaves a half-written file behind (DESIGN.md, "Outputs").
// The content goes to a temporary file in the target's folder, which then replaces the target
// with std::filesystem::rename (atomic on POSIX within one file system). If anything fails before
// that, the temporary is removed and an existing target is left untouched.

#include <filesystem>
#include <functional>
#include <iosfwd>

namespace softcut::scenes {

class AtomicFile {
 public:
  // Chooses a fresh temporary name ".<target name>.tmp-<pid>-<n>" beside `target`; creates nothing.
  explicit AtomicFile(std::filesystem::path target);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  // Removes the temporary file if commit() did not succeed.
  ~AtomicFile();

  const std::filesystem::path& target() const { return target_; }
  // Where the writer writes (by path, e.g. a VTK writer, or by stream).
  const std::filesystem::path& temporary() const { return temporary_; }

  // Renames the temporary onto the target. Throws std::runtime_error naming the target if the
  // temporary does not exist or the rename fails (the temporary is then removed).
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temporary_;
  bool committed_ = false;
};

// Opens the temporary as a binary stream, lets `write` fill it, checks the stream and commits.
// An exception from `write` propagates after the temporary is removed; a stream failure throws
// std::runtime_error naming the file.
void write_file_atomically(const std::filesystem::path& file,
                           const std::function<void(std::ostream&)>& write);

}  // namespace softcut::scenes
