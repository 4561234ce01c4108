#include "worker_team.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>

namespace softcut::fem::detail {
namespace {

// How long a member spins before it sleeps: longer than the serial work between two loops of a
// PCG iteration (a few sums of partial results), and than a small system's one-thread linear
// solve between two assemblies (0.35-0.4 ms at 3.8k tets). With 2000 pauses (0.03 ms here) the
// assembler's second thread slept there, woke late, and the caller did its chunk itself at
// one-thread speed: the backward Euler step with pcg-jacobi at 3.8k tets took 289 ns per tet,
// 218 with this 1 ms spin (medians of 15, benchmarks/results/microbenchmarks/assembly-numbering.md).
// A duration rather than a count of pauses, whose length differs tenfold between processors. The
// yields offer the core to other runnable threads, but a spinning member still keeps its core
// busy for up to this long after each loop (the assembler's and PCG's teams are separate, so
// at a hand-off between them one member spins while the other team works).
constexpr std::chrono::microseconds kSpinDuration{1000};
constexpr int kSpinsBetweenYields = 32;

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

constexpr std::uint64_t generation_of(std::uint64_t loop) { return loop >> 32; }
constexpr int chunks_of(std::uint64_t loop) { return static_cast<int>((loop >> 16) & 0xffff); }
constexpr int next_chunk_of(std::uint64_t loop) { return static_cast<int>(loop & 0xffff); }

}  // namespace

template <class Ready>
void WorkerTeam::wait_until(std::condition_variable& sleep, Ready ready) {
  const auto sleep_after = std::chrono::steady_clock::now() + kSpinDuration;
  for (int spin = 0;; ++spin) {
    if (ready()) return;
    // Now and then the core goes to another runnable thread: on an oversubscribed machine the
    // thread waited for may be queued behind this one on the same core.
    if (spin % kSpinsBetweenYields == kSpinsBetweenYields - 1) {
      if (std::chrono::steady_clock::now() >= sleep_after) break;
      std::this_thread::yield();
    } else {
      cpu_relax();
    }
  }
  std::unique_lock lock(sleep_mutex_);
  sleep.wait(lock, ready);
}

// Taking the mutex between the change and the notification makes it impossible for a sleeper
// to test ready() before the change and fall asleep after the notification.
void WorkerTeam::wake(std::condition_variable& sleep) {
  { const std::lock_guard lock(sleep_mutex_); }
  sleep.notify_all();
}

WorkerTeam::WorkerTeam(int num_threads) {
  if (num_threads < 1)
    throw std::invalid_argument("WorkerTeam: need at least one thread (got " + std::to_string(num_threads) + ")");
  workers_.reserve(static_cast<std::size_t>(num_threads - 1));
  for (int member = 1; member < num_threads; ++member) workers_.emplace_back([this] { worker_loop(); });
}

WorkerTeam::~WorkerTeam() {
  stopping_.store(true, std::memory_order_release);
  // A new generation with no chunks wakes every member, which then sees stopping_.
  loop_.store((generation_of(loop_.load(std::memory_order_relaxed)) + 1) << 32, std::memory_order_release);
  wake(loop_started_);
  workers_.clear();  // joins
}

void WorkerTeam::run_erased(int chunks, void (*invoke)(void*, int), void* task) {
  if (chunks <= 0) return;
  if (chunks > kMaxChunks)
    throw std::invalid_argument("WorkerTeam::for_each_chunk: at most " + std::to_string(kMaxChunks) +
                                " chunks (got " + std::to_string(chunks) + ")");
  invoke_ = invoke;
  task_ = task;
  failed_.store(false, std::memory_order_relaxed);
  failure_ = nullptr;
  done_chunks_.store(0, std::memory_order_relaxed);
  const std::uint64_t generation = generation_of(loop_.load(std::memory_order_relaxed)) + 1;
  loop_.store(generation << 32 | static_cast<std::uint64_t>(chunks) << 16, std::memory_order_release);
  wake(loop_started_);
  work_on(generation);
  wait_until(loop_finished_, [&] { return done_chunks_.load(std::memory_order_acquire) == chunks; });
  if (failed_.load(std::memory_order_relaxed)) std::rethrow_exception(failure_);
}

void WorkerTeam::work_on(std::uint64_t generation) {
  std::uint64_t loop = loop_.load(std::memory_order_acquire);
  for (;;) {
    if (generation_of(loop) != generation || next_chunk_of(loop) >= chunks_of(loop)) return;
    if (!loop_.compare_exchange_weak(loop, loop + 1, std::memory_order_acq_rel, std::memory_order_acquire))
      continue;
    // The loop cannot end before this chunk is done, so invoke_ and task_ are still its own.
    const int chunk = next_chunk_of(loop);
    try {
      invoke_(task_, chunk);
    } catch (...) {
      if (!failed_.exchange(true, std::memory_order_relaxed)) failure_ = std::current_exception();
    }
    const int chunks = chunks_of(loop);
    if (done_chunks_.fetch_add(1, std::memory_order_acq_rel) + 1 == chunks) wake(loop_finished_);
    loop = loop_.load(std::memory_order_acquire);
  }
}

void WorkerTeam::worker_loop() {
  // Generation 0 is the team's state before its first loop (the thread may start after loops
  // have run, even after the destructor: it must then see a new generation, or stopping_).
  std::uint64_t seen = 0;
  for (;;) {
    wait_until(loop_started_, [&] {
      return stopping_.load(std::memory_order_acquire) ||
             generation_of(loop_.load(std::memory_order_acquire)) != seen;
    });
    seen = generation_of(loop_.load(std::memory_order_acquire));
    if (stopping_.load(std::memory_order_relaxed)) return;
    work_on(seen);
  }
}

std::pair<int, int> WorkerTeam::balanced_range(const int* weight_prefix, int count, int chunk, int chunks) {
  const auto split = [&](int part) {
    if (part <= 0) return 0;
    if (part >= chunks) return count;
    const long long first = weight_prefix[0];
    const long long total = static_cast<long long>(weight_prefix[count]) - first;
    const long long target = first + total * part / chunks;
    const int* found = std::lower_bound(weight_prefix, weight_prefix + count + 1, target,
                                        [](int prefix, long long value) { return prefix < value; });
    return std::min(count, static_cast<int>(found - weight_prefix));
  };
  return {split(chunk), split(chunk + 1)};
}

}  // namespace softcut::fem::detail
