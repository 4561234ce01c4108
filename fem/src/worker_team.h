#pragma once
// A team of threads kept alive across parallel loops (private to the library). A loop is a set
// of chunks (e.g. row blocks of a matrix); for_each_chunk(chunks, task) calls task(chunk) once
// per chunk, on whichever member claims it first (the caller is a member), and returns when all
// are done. PCG runs three such loops per iteration, a few hundred per solve: starting threads
// for each (tens of microseconds) would cost more than the work of a small system.
//
// Chunks are claimed, not assigned: on a shared machine a member that is descheduled, or wakes
// late, simply claims fewer chunks (none at worst, the caller then doing the whole loop at its
// serial speed) instead of holding the others at a barrier. What a chunk computes must therefore
// not depend on who runs it; a reduction keeps one partial result per chunk and adds them in
// chunk order, which makes it independent of the team size, too.
//
// Between loops a member spins for up to a millisecond (a PCG iteration's next loop follows
// within microseconds, an assembly's next one after a small system's linear solve), yielding its
// core now and then, and then sleeps on a condition variable: a team idle for longer takes no
// CPU from the other processes on the machine.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

namespace softcut::fem::detail {

class WorkerTeam {
 public:
  static constexpr int kMaxChunks = 0xffff;

  // num_threads >= 1 (1: the caller alone, no thread is started).
  explicit WorkerTeam(int num_threads);
  ~WorkerTeam();
  WorkerTeam(const WorkerTeam&) = delete;
  WorkerTeam& operator=(const WorkerTeam&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }

  // Calls task(chunk) for chunk = 0 .. chunks - 1 (at most kMaxChunks), each once, concurrently
  // on the members; rethrows an exception of a task after all chunks are done. One loop at a
  // time, from one thread.
  template <class Task>
  void for_each_chunk(int chunks, Task&& task) {
    if (workers_.empty()) {
      for (int chunk = 0; chunk < chunks; ++chunk) task(chunk);
      return;
    }
    run_erased(chunks, &invoke<std::remove_reference_t<Task>>, static_cast<void*>(&task));
  }

  // The rows [begin, end) of chunk `chunk` when `count` rows are split into `chunks` contiguous
  // chunks of about equal weight; weight_prefix has count + 1 non-decreasing entries (the row
  // offsets of a CSR matrix split the rows by their entries).
  static std::pair<int, int> balanced_range(const int* weight_prefix, int count, int chunk, int chunks);

 private:
  template <class Task>
  static void invoke(void* task, int chunk) {
    (*static_cast<Task*>(task))(chunk);
  }
  void run_erased(int chunks, void (*invoke)(void*, int), void* task);
  // Runs chunks of the loop `generation` until none is left unclaimed.
  void work_on(std::uint64_t generation);
  void worker_loop();
  // Spins, then sleeps on `sleep`, until ready() holds; `wake(sleep)` must follow every change
  // that can make it hold.
  template <class Ready>
  void wait_until(std::condition_variable& sleep, Ready ready);
  void wake(std::condition_variable& sleep);

  // The current loop, in one word so that a claim is one compare-and-swap that fails for a
  // member still working on an older loop: generation (bits 32-63), number of chunks (16-31),
  // next unclaimed chunk (0-15).
  std::atomic<std::uint64_t> loop_{0};
  std::atomic<int> done_chunks_{0};
  void (*invoke_)(void*, int) = nullptr;  // the current loop's task (written before loop_)
  void* task_ = nullptr;
  std::mutex sleep_mutex_;                  // guards the sleeps on the two condition variables
  std::condition_variable loop_started_;   // members sleep on it between loops
  std::condition_variable loop_finished_;  // the caller sleeps on it for the last chunks
  std::atomic<bool> stopping_{false};
  std::atomic<bool> failed_{false};
  std::exception_ptr failure_;            // the first exception of the current loop
  std::vector<std::jthread> workers_;     // the members other than the caller
};

}  // namespace softcut::fem::detail
