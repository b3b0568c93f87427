// fuzz_cloud_readers.cpp — libFuzzer target: a file's bytes as object.submit's `path` and
// `graspd describe` read them, through the PCD and the PLY decoder (each sees every input; the
// header decides how far it gets). A decoder may only throw std::runtime_error (the message the
// user sees), must never allocate for more points than the file can hold, and what it returns
// must be consistent: one value per declared point in every column.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "core/io/cloud_formats.h"

namespace {

// Far below libFuzzer's default 2 GB RSS limit, so an allocation the header alone asked for is
// refused here (PointLimitExceeded) as the server's --max-points refuses it.
constexpr std::size_t kMaxPoints = 1 << 20;

void check(const graspd::cloud_formats::DecodedColumns& c) {
  const auto points = static_cast<Eigen::Index>(c.points);
  if (c.positions.cols() != points || (c.normals.size() > 0 && c.normals.cols() != points)) {
    std::fprintf(stderr, "columns disagree with the point count %zu\n", c.points);
    std::abort();
  }
}

template <typename Decode>
void run(Decode decode, std::string_view bytes) {
  try {
    check(decode(bytes, kMaxPoints));
  } catch (const std::runtime_error&) {  // a malformed file: the documented answer
  } catch (const std::exception& e) {
    std::fprintf(stderr, "not a runtime_error: %s\n", e.what());
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // libFuzzer's own buffer, exactly `size` bytes: a read one past the end is caught by ASan (a
  // std::string copy would hide it behind its terminating NUL).
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  run(graspd::cloud_formats::decode_pcd, bytes);
  run(graspd::cloud_formats::decode_ply, bytes);
  return 0;
}
