// cancellation.h — stopping long computations from outside: a flag another thread sets (a job's
// cancel, a server's shutdown), read between units of work that are cheap next to the whole
// (one SVM training, one pose's descriptors). A stopped computation throws Cancelled and leaves
// nothing half-made behind it; the caller decides what a stop means.
#pragma once

#include <atomic>
#include <stdexcept>

namespace graspd {

// Null: never stopped. Read with relaxed order: a stop is seen at the next check, not at once.
using StopFlag = const std::atomic<bool>*;

struct Cancelled : std::runtime_error {
  Cancelled() : std::runtime_error("stopped before it finished") {}
};

inline bool stop_requested(StopFlag flag) {
  return flag != nullptr && flag->load(std::memory_order_relaxed);
}

inline void throw_if_stopped(StopFlag flag) {
  if (stop_requested(flag)) throw Cancelled();
}

}  // namespace graspd
