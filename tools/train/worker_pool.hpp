#pragma once
// A small persistent pool for the trainer's data-parallel phases: run(job)
// calls job(part) once for each part = 0 .. size()-1 and returns when all have
// finished. The caller and the workers claim parts in turn, so a part waits
// for no particular thread: on a busy machine, where a worker may not get a
// CPU for milliseconds, the caller runs the parts nobody has claimed.
// Determinism is the callers' part: each part writes its own fixed share of
// the outputs (a column range, a parameter range), computed in the same order
// as one thread would, so the bits do not depend on size() (docs/trainer.md,
// "Threads"). The workers live as long as the pool: no thread is created per
// job. A waiting thread spins briefly (a phase is tens of microseconds), then
// sleeps on a futex (std::atomic::wait), so an idle pool costs no CPU.
#include <atomic>
#include <cstdint>
#include <exception>
#include <thread>
#include <type_traits>
#include <vector>

namespace imb::train {

class WorkerPool {
 public:
  explicit WorkerPool(int threads);  // threads >= 1; 1 = no worker, run() calls job(0)
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }

  template <class Job>
  void run(Job&& job) {
    if (workers_.empty()) {
      job(0);
      return;
    }
    using Stored = std::remove_reference_t<Job>;
    dispatch(const_cast<void*>(static_cast<const void*>(&job)),
             [](void* j, int part) { (*static_cast<Stored*>(j))(part); });
  }

  // The thread count `imb train --threads 0` (automatic) uses: the CPUs this
  // process may run on, at most kMaxAutoThreads.
  static int automatic_threads();
  static constexpr int kMaxAutoThreads = 2;

 private:
  using Invoke = void (*)(void*, int);
  void dispatch(void* job, Invoke invoke);
  void worker_loop(int part);
  void wait_for_workers();
  void run_claimed_parts();

  std::vector<std::thread> workers_;
  void* job_ = nullptr;
  Invoke invoke_ = nullptr;
  std::atomic<std::uint32_t> generation_{0};  // bumped once per job; workers wait on it
  std::atomic<std::uint32_t> next_part_{0};   // the next unclaimed part of the current job
  std::atomic<std::uint32_t> done_parts_{0};  // parts of the current job finished
  std::atomic<std::uint32_t> sleepers_{0};    // workers asleep in generation_.wait()
  std::atomic<bool> caller_asleep_{false};    // the caller sleeps in done_parts_.wait()
  std::atomic<bool> stop_{false};
  std::exception_ptr error_;                  // the first exception a worker's part threw
  std::atomic<bool> failed_{false};
};

// The fixed share of [0, n) that part `part` of `parts` owns: contiguous,
// in order, every boundary a multiple of `grain` (so SIMD loops and GEMM
// register blocks see the same alignment as over the whole range), and
// everything in part 0 when a share would be smaller than min_share.
struct Range {
  long begin = 0, end = 0;
  long size() const { return end - begin; }
};
Range share_of(long n, int parts, int part, long grain, long min_share);

}  // namespace imb::train
