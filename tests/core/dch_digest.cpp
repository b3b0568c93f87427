// dch_digest.cpp — prints the bits of DCH descriptors on a fixed cloud, for both presets, the
// global and the LRF frame and several rolls, as one FNV-1a digest per configuration. Built
// three times (tests/CMakeLists.txt): against graspd_core, which takes the AVX-512 or AVX2
// clones and compaction, whichever the processor has; against the same sources built for AVX2
// only; and against a baseline-only build of them. The outputs must be equal: the vector paths
// change no bit.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "core/common/fnv1a.h"
#include "core/features/dch.h"

int main() {
#if defined(GRASPD_FORCE_AVX2)  // the AVX2-only build: skipped (77) where it cannot run
#if defined(__x86_64__) && defined(__GNUC__)
  if (!__builtin_cpu_supports("avx2")) return 77;
#else
  return 77;
#endif
#endif
  // A wavy, noisy-looking but deterministic patch: z = f(x, y) with its exact normals.
  graspd::PointCloud cloud;
  const int side = 90;
  cloud.points.resize(3, side * side);
  cloud.normals.resize(3, side * side);
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j) {
      const int k = i * side + j;
      const double x = 0.0011 * i + 0.0003 * std::sin(7.0 * j), y = 0.0011 * j;
      const double z = 0.01 * std::sin(40.0 * x) * std::cos(30.0 * y);
      const double dzdx = 0.4 * std::cos(40.0 * x) * std::cos(30.0 * y);
      const double dzdy = -0.3 * std::sin(40.0 * x) * std::sin(30.0 * y);
      cloud.points.col(k) = Eigen::Vector3d(x, y, z).cast<float>();
      cloud.normals.col(k) = Eigen::Vector3d(-dzdx, -dzdy, 1.0).normalized().cast<float>();
    }
  std::vector<graspd::DescriptorQuery> queries;
  for (std::uint32_t p = 0; p < cloud.size(); p += 3)
    for (const float angle : {0.0f, 0.7f, 2.1f})
      queries.push_back({.point = p, .angle_rad = angle});
  for (const char* preset : {"schulz2017-grasp", "schulz2017-label"})
    for (const auto frame : {graspd::FrameKind::global, graspd::FrameKind::lrf}) {
      graspd::DchParams params = graspd::dch_preset(preset);
      params.radius_m = 0.012;
      params.frame.kind = frame;
      const graspd::DescriptorSet set = graspd::compute_dch(cloud, queries, params, {2, {}});
      std::uint64_t digest = graspd::fnv1a(
          set.values.data(), sizeof(float) * static_cast<std::size_t>(set.values.size()));
      digest = graspd::fnv1a(set.status.data(), set.status.size(), digest);
      std::printf("%s %s %zu queries: %s\n", preset,
                  frame == graspd::FrameKind::global ? "global" : "lrf", queries.size(),
                  graspd::hex_digest(digest).c_str());
    }
  return 0;
}
