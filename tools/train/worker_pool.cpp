#include "tools/train/worker_pool.hpp"

#include <algorithm>
#include <chrono>
#include <sched.h>
#include <stdexcept>
#include <utility>
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace imb::train {

namespace {

void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#else
  std::this_thread::yield();
#endif
}

// How long a waiting thread spins before it sleeps: longer than the gaps
// between the phases of one update (a few microseconds), far shorter than a
// plant episode between two rounds of updates.
constexpr auto kSpin = std::chrono::microseconds(200);

constexpr auto kPureSpin = std::chrono::microseconds(20);

// Spins until pred() or kSpin has passed; true when pred() held. After
// kPureSpin it yields between checks: on a busy CPU the thread it waits for
// may be queued behind it.
template <class Pred>
bool spin_until(Pred&& pred) {
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    for (int i = 0; i < 64; ++i) {
      if (pred()) return true;
      cpu_relax();
    }
    const auto waited = std::chrono::steady_clock::now() - start;
    if (waited > kSpin) return pred();
    if (waited > kPureSpin) std::this_thread::yield();
  }
}

}  // namespace

WorkerPool::WorkerPool(int threads) {
  if (threads < 1) throw std::invalid_argument("WorkerPool: threads must be >= 1");
  for (int part = 1; part < threads; ++part) workers_.emplace_back([this, part] { worker_loop(part); });
}

WorkerPool::~WorkerPool() {
  stop_.store(true);
  generation_.fetch_add(1);
  generation_.notify_all();
  for (auto& w : workers_) w.join();
}

int WorkerPool::automatic_threads() {
  cpu_set_t set;
  int cpus = 0;
  if (sched_getaffinity(0, sizeof set, &set) == 0) cpus = CPU_COUNT(&set);
  if (cpus < 1) cpus = static_cast<int>(std::thread::hardware_concurrency());
  return std::clamp(cpus, 1, kMaxAutoThreads);
}

void WorkerPool::dispatch(void* job, Invoke invoke) {
  done_parts_.store(0);
  job_ = job;
  invoke_ = invoke;
  next_part_.store(0);       // from here a spinning worker may claim parts
  generation_.fetch_add(1);  // seq_cst: a worker that counted itself asleep sees it
  if (sleepers_.load() > 0) generation_.notify_all();
  run_claimed_parts();
  wait_for_workers();
  if (failed_.exchange(false)) std::rethrow_exception(std::exchange(error_, nullptr));
}

// Runs parts of the current job until none is left unclaimed. A part that
// throws still counts as done (its exception goes to the caller).
void WorkerPool::run_claimed_parts() {
  const auto parts = static_cast<std::uint32_t>(size());
  for (std::uint32_t part = next_part_.fetch_add(1); part < parts; part = next_part_.fetch_add(1)) {
    try {
      invoke_(job_, static_cast<int>(part));
    } catch (...) {
      if (!failed_.exchange(true)) error_ = std::current_exception();
    }
    if (done_parts_.fetch_add(1) + 1 == parts && caller_asleep_.load()) done_parts_.notify_one();
  }
}

void WorkerPool::wait_for_workers() {
  const auto parts = static_cast<std::uint32_t>(size());
  if (spin_until([&] { return done_parts_.load(std::memory_order_acquire) == parts; })) return;
  caller_asleep_.store(true);  // seq_cst: the last part either sees it or we see it done
  for (std::uint32_t done = done_parts_.load(); done != parts; done = done_parts_.load()) done_parts_.wait(done);
  caller_asleep_.store(false);
}

void WorkerPool::worker_loop(int) {
  std::uint32_t seen = 0;
  for (;;) {
    if (!spin_until([&] { return generation_.load(std::memory_order_acquire) != seen; })) {
      sleepers_.fetch_add(1);
      generation_.wait(seen);
      sleepers_.fetch_sub(1);
    }
    seen = generation_.load(std::memory_order_acquire);
    if (stop_.load()) return;
    run_claimed_parts();
  }
}

Range share_of(long n, int parts, int part, long grain, long min_share) {
  if (parts <= 1 || n < static_cast<long>(parts) * min_share) return part == 0 ? Range{0, n} : Range{0, 0};
  const auto cut = [&](int p) {
    if (p >= parts) return n;
    const long at = n * p / parts;
    return std::min(n, at - at % grain);
  };
  return {cut(part), cut(part + 1)};
}

}  // namespace imb::train
