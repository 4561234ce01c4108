#include "softcut/scenes/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>

namespace softcut::scenes {
namespace {

// Distinguishes the temporaries of one process (the pid distinguishes processes).
std::atomic<unsigned long> temporary_counter{0};

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
  std::string name(".");
  name.append(target_.filename().string())
      .append(".tmp-")
      .append(std::to_string(static_cast<long>(::getpid())))
      .append("-")
      .append(std::to_string(temporary_counter.fetch_add(1)));
  temporary_ = target_.parent_path() / name;
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  std::error_code ignored;
  std::filesystem::remove(temporary_, ignored);
}

void AtomicFile::commit() {
  std::error_code error;
  if (!std::filesystem::exists(temporary_, error))
    throw std::runtime_error("cannot write " + target_.string() + ": the writer produced no file");
  std::filesystem::rename(temporary_, target_, error);
  if (error) {
    std::filesystem::remove(temporary_, error);
    throw std::runtime_error("cannot write " + target_.string() + ": " + error.message());
  }
  committed_ = true;
}

void write_file_atomically(const std::filesystem::path& file,
                           const std::function<void(std::ostream&)>& write) {
  AtomicFile atomic(file);
  {
    std::ofstream out(atomic.temporary(), std::ios::binary | std::ios::trunc);
    if (!out)
      throw std::runtime_error("cannot write " + file.string() + ": cannot create " +
                               atomic.temporary().string());
    write(out);
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + file.string() + ": write error");
    out.close();
    if (out.fail()) throw std::runtime_error("cannot write " + file.string() + ": close failed");
  }
  atomic.commit();
}

}  // namespace softcut::scenes
