// child_process.cpp — run_in_child (child_process.h): fork, a pipe, poll with a deadline.
#include "core/common/child_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <new>
#include <stdexcept>

namespace graspd {
namespace {

void write_all(int fd, const std::string& bytes) {
  for (std::size_t done = 0; done < bytes.size();) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // the parent is gone or gave up
    done += static_cast<std::size_t>(n);
  }
}

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

// In the child: its address space may grow by `budget` beyond what it has now (the parent's,
// inherited: thread stacks, libraries, heap).
void limit_memory(std::size_t budget) {
  if (budget == 0 || kSanitized) return;
  unsigned long long pages = 0;
  if (FILE* statm = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(statm, "%llu", &pages) != 1) pages = 0;
    std::fclose(statm);
  }
  if (pages == 0) return;
  const auto now = static_cast<rlim_t>(pages) * static_cast<rlim_t>(::sysconf(_SC_PAGESIZE));
  const rlimit limit{now + budget, now + budget};
  ::setrlimit(RLIMIT_AS, &limit);
}

}  // namespace

std::string run_in_child(const std::function<std::string()>& work, double timeout_s,
                         std::size_t memory_budget_bytes) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    throw std::runtime_error(std::string("cannot create a pipe: ") + std::strerror(errno));
  const pid_t child = ::fork();
  if (child < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error(std::string("cannot fork: ") + std::strerror(errno));
  }
  if (child == 0) {
    ::close(fds[0]);
    limit_memory(memory_budget_bytes);
    // First byte: '+' the result follows, '-' an error message follows.
    std::string reply;
    try {
      reply = work();
      reply.insert(reply.begin(), '+');
    } catch (const std::bad_alloc&) {
      reply = "-it needs more than " + std::to_string(memory_budget_bytes >> 20) +
              " MB of memory to read";
    } catch (const std::exception& e) {
      reply = e.what();
      reply.insert(reply.begin(), '-');
    } catch (...) {
      reply = "-an unknown exception";
    }
    write_all(fds[1], reply);
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string reply;
  bool timed_out = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  char buffer[1 << 16];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(std::min<long long>(left.count(), 1000)));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;
    const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // EOF: the child has exited or closed the pipe
    reply.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  if (timed_out) ::kill(child, SIGKILL);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out)
    throw ChildProcessFailed("it took longer than " + std::to_string(static_cast<int>(timeout_s)) +
                             " s and was stopped");
  if (WIFSIGNALED(status))
    throw ChildProcessFailed(std::string("the reader crashed on it (") +
                             ::strsignal(WTERMSIG(status)) + ")");
  if (reply.empty()) throw ChildProcessFailed("the reader ended without an answer");
  if (reply[0] == '-') throw std::runtime_error(reply.substr(1));
  return reply.substr(1);
}

}  // namespace graspd
