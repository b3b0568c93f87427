// malloc_huge_pages.cpp — the one restart of `graspd serve` with glibc.malloc.hugetlb=1.
#include "server/commands/malloc_huge_pages.h"

#include <unistd.h>
#if defined(__linux__)
#include <sys/auxv.h>
#endif

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string_view>

namespace graspd::commands {
namespace {

// Set for the restarted process only: "=" and the GLIBC_TUNABLES it was started with, or "-"
// when there was none. Its presence also stops a second restart, whatever glibc did.
constexpr const char* kRestartMarker = "GRASPD_MALLOC_RESTART";

std::string& state() {
  static std::string text = "not requested (not serving)";
  return text;
}

// The value of glibc.malloc.hugetlb in a GLIBC_TUNABLES string, or "" when absent.
std::string hugetlb_value(std::string_view tunables) {
  constexpr std::string_view kName = "glibc.malloc.hugetlb=";
  const auto at = tunables.find(kName);
  if (at == std::string_view::npos) return {};
  const auto begin = at + kName.size();
  return std::string(tunables.substr(begin, tunables.find(':', begin) - begin));
}

// GLIBC_TUNABLES back as the marker says it was.
void put_back_tunables(std::string_view marker) {
  if (!marker.empty() && marker[0] == '=')
    setenv("GLIBC_TUNABLES", std::string(marker.substr(1)).c_str(), 1);
  else
    unsetenv("GLIBC_TUNABLES");
  unsetenv(kRestartMarker);
}

// The kernel's transparent-huge-page mode, the bracketed word of its sysfs file.
std::string kernel_thp_mode() {
  std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string line;
  std::getline(in, line);
  const auto open = line.find('['), close = line.find(']');
  return open == std::string::npos || close == std::string::npos
             ? std::string("unknown")
             : line.substr(open + 1, close - open - 1);
}

}  // namespace

std::string malloc_huge_pages_state() {
  return state();
}

void use_malloc_huge_pages_when_serving(int argc, char** argv) {
  if (argc < 2 || std::string_view(argv[1]) != "serve") return;
#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 35)) && \
    defined(__linux__)
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  const std::string before = tunables ? tunables : "";
  if (const char* marker = std::getenv(kRestartMarker)) {  // the restarted process
    const std::string given = hugetlb_value(before);
    put_back_tunables(marker);
    state() = "glibc.malloc.hugetlb=" + (given.empty() ? std::string("?") : given) +
              " (restarted for it; kernel THP mode " + kernel_thp_mode() + ")";
    return;
  }
  if (const std::string given = hugetlb_value(before); !given.empty()) {
    state() = "glibc.malloc.hugetlb=" + given + " (from GLIBC_TUNABLES)";
    return;
  }
  if (getauxval(AT_SECURE) != 0) {
    state() = "not requested (secure-execution mode)";
    return;
  }
  char exe[4096];
  const ssize_t length = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (length <= 0) {
    state() = "not requested (/proc/self/exe unreadable)";
    return;
  }
  const std::string_view path(exe, static_cast<std::size_t>(length));
  if (path.substr(path.rfind('/') + 1).rfind("ld-", 0) == 0) {
    state() = "not requested (started through the dynamic loader)";
    return;
  }
  const std::string after = (before.empty() ? "" : before + ":") + "glibc.malloc.hugetlb=1";
  const std::string marker = tunables ? "=" + before : "-";
  if (setenv("GLIBC_TUNABLES", after.c_str(), 1) == 0 &&
      setenv(kRestartMarker, marker.c_str(), 1) == 0)
    execv("/proc/self/exe", argv);
  // Still here: the restart failed. Serve as started, without the tunable.
  const int error = errno;
  std::fprintf(stderr, "graspd serve: could not restart with transparent huge pages (%s)\n",
               std::strerror(error));
  put_back_tunables(marker);
  state() = std::string("not requested (the restart failed: ") + std::strerror(error) + ")";
#else
  (void)argv;
  state() = "not requested (this C library has no glibc.malloc.hugetlb)";
#endif
}

}  // namespace graspd::commands
