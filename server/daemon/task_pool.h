// task_pool.h — the server's worker threads, one per core, and its two queues.
//
// Interactive tasks (a descriptor request, an object build, a capture) always run before batch
// tasks (one grasp attempt of a sweep, one sweep plan), so a short request waits at most for one
// attempt to end even while sweeps keep every worker busy. Workers run at a lower scheduling
// priority than the network thread, which therefore answers status requests promptly. Each
// task runs on one thread: code inside calls core with threads = 1, so OpenMP never adds
// threads on top of the pool.
//
// Thread safety: submit_* and counts may be called from any thread.
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace graspd::server {

class TaskPool {
 public:
  // `workers` ≥ 1; `nice_increment` is added to each worker's nice value (Linux, per thread).
  TaskPool(int workers, int nice_increment = 19);
  ~TaskPool();  // drains nothing: call stop() first to finish queued tasks or drop them
  TaskPool(const TaskPool&) = delete;
  TaskPool& operator=(const TaskPool&) = delete;

  void submit_interactive(std::function<void()> task);
  void submit_batch(std::function<void()> task);

  // Runs work(0 … count−1) on the calling worker and on helpers queued to this pool (at most
  // one per other worker, on the interactive or the batch queue), and returns when every index
  // is done, rethrowing the first exception. The caller takes indices too, so this finishes
  // even if no helper ever runs; a helper that starts late finds nothing left and returns
  // without touching `work`. Each index runs exactly once.
  void run_shared(std::size_t count, const std::function<void(std::size_t)>& work,
                  bool interactive);

  // Waits for running tasks; queued tasks are dropped (their owners see stop via their own
  // state). Idempotent.
  void stop();

  [[nodiscard]] int workers() const { return static_cast<int>(threads_.size()); }

 private:
  void run(int nice_increment);

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> interactive_, batch_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace graspd::server
