// task_pool.cpp — see task_pool.h.
#include "server/daemon/task_pool.h"

#include <atomic>
#include <exception>
#include <memory>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

namespace graspd::server {

TaskPool::TaskPool(int workers, int nice_increment) {
  for (int i = 0; i < std::max(1, workers); ++i)
    threads_.emplace_back([this, nice_increment] { run(nice_increment); });
}

TaskPool::~TaskPool() {
  stop();
}

void TaskPool::submit_interactive(std::function<void()> task) {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;
    interactive_.push_back(std::move(task));
  }
  wake_.notify_one();
}

void TaskPool::submit_batch(std::function<void()> task) {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;
    batch_.push_back(std::move(task));
  }
  wake_.notify_one();
}

void TaskPool::run_shared(std::size_t count, const std::function<void(std::size_t)>& work,
                          bool interactive) {
  struct Shared {
    const std::function<void(std::size_t)>* work;
    std::size_t count;
    std::atomic<std::size_t> next{0};
    std::size_t finished = 0;
    std::exception_ptr error;
    std::mutex mutex;
    std::condition_variable done;
  };
  auto shared = std::make_shared<Shared>();
  shared->work = &work;
  shared->count = count;
  auto take = [shared] {
    for (std::size_t i; (i = shared->next++) < shared->count;) {
      std::exception_ptr error;
      try {
        (*shared->work)(i);
      } catch (...) {
        error = std::current_exception();
      }
      std::lock_guard lock(shared->mutex);
      if (error && !shared->error) shared->error = error;
      if (++shared->finished == shared->count) shared->done.notify_all();
    }
  };
  for (std::size_t helper = 1; helper < threads_.size() && helper < count; ++helper)
    interactive ? submit_interactive(take) : submit_batch(take);
  take();
  std::unique_lock lock(shared->mutex);
  shared->done.wait(lock, [&] { return shared->finished == shared->count; });
  if (shared->error) std::rethrow_exception(shared->error);
}

void TaskPool::stop() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_ && threads_.empty()) return;
    stopping_ = true;
    interactive_.clear();
    batch_.clear();
  }
  wake_.notify_all();
  for (std::thread& t : threads_)
    if (t.joinable()) t.join();
  threads_.clear();
}

void TaskPool::run(int nice_increment) {
  // On Linux, setpriority(PRIO_PROCESS, tid) sets one thread's nice value.
  const auto tid = static_cast<id_t>(syscall(SYS_gettid));
  setpriority(PRIO_PROCESS, tid, getpriority(PRIO_PROCESS, tid) + nice_increment);
  for (;;) {
    std::function<void()> task;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || !interactive_.empty() || !batch_.empty(); });
      if (stopping_) return;
      std::deque<std::function<void()>>& queue = interactive_.empty() ? batch_ : interactive_;
      task = std::move(queue.front());
      queue.pop_front();
    }
    task();  // tasks catch their own exceptions (see the callers)
  }
}

}  // namespace graspd::server
