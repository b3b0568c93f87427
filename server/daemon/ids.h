// ids.h — the server's identifiers and timestamps: objects are "obj-N" and jobs "job-N", N a
// positive decimal number that is never reused; times are Unix seconds (wall clock).
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>

namespace graspd::server {

// N for "<prefix>N"; 0 for anything else (so a malformed id is simply not found).
inline std::int64_t id_number(const std::string& id, std::string_view prefix) {
  if (id.size() <= prefix.size() || id.size() > prefix.size() + 18 ||
      id.compare(0, prefix.size(), prefix) != 0)
    return 0;
  std::int64_t n = 0;
  for (std::size_t i = prefix.size(); i < id.size(); ++i) {
    if (id[i] < '0' || id[i] > '9') return 0;
    n = n * 10 + (id[i] - '0');
  }
  return n;
}

inline double unix_time_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace graspd::server
