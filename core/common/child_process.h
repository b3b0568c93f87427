// child_process.h — running a piece of untrusted-input work in a forked child, so that a crash,
// an abort or an endless loop in a third-party library costs an error, not the process.
//
// run_in_child forks; the child runs `work` and sends the bytes it returns back through a pipe,
// then exits with _exit (no destructors, no atexit handlers). The parent waits up to `timeout_s`
// and returns those bytes. An exception in `work` is rethrown as std::runtime_error with its
// message; a child that crashed, timed out (it is then killed) or ended without an answer
// throws ChildProcessFailed saying which. With a memory budget the child's address space may
// grow by at most that much beyond what it inherited (RLIMIT_AS; not under the sanitizers,
// whose shadow memory it would starve): a file that needs more is an error, like a crash, and
// the parent's memory is never at stake. Use it only for work that touches no locks other
// threads may hold at the fork (plain file parsing, say); the timeout also ends a child that
// deadlocks anyway. Thread-safe: each call has its own child and pipe.
#pragma once

#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>

namespace graspd {

struct ChildProcessFailed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string run_in_child(const std::function<std::string()>& work, double timeout_s,
                         std::size_t memory_budget_bytes = 0);

}  // namespace graspd
