// fuzz_support.h — what the fuzz targets share: a private scratch folder for readers that take
// paths, and the way a broken invariant ends the run (libFuzzer keeps the input).
#pragma once

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

namespace graspd::fuzz {

// A folder made once per process under /tmp, named `tag`-XXXXXX.
inline const std::string& scratch_dir(const char* tag) {
  static const std::string dir = [tag] {
    std::string name = std::string("/tmp/") + tag + "_XXXXXX";
    if (mkdtemp(name.data()) == nullptr) std::abort();
    return name;
  }();
  return dir;
}

[[noreturn]] inline void fail(const char* what) {
  std::fprintf(stderr, "%s\n", what);
  std::abort();
}

}  // namespace graspd::fuzz
