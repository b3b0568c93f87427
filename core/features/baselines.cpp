// baselines.cpp — the baselines' entry points: descriptor lengths, and forwarding to the PCL
// plug-in module (graspd_pcl), which is loaded with dlopen on first use so that processes that
// never compute a baseline do not pay PCL's start-up cost.
//
// The module is looked for at $GRASPD_PCL_MODULE, next to the running executable, in
// ../lib/graspd beside it (the installed layout, `cmake --install`), one folder above the shared
// object this code is in when it is one (the Python module, installed in lib/graspd/python),
// and at the build tree's path compiled in as GRASPD_PCL_MODULE_PATH.
#include <dlfcn.h>

#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/features/baselines.h"
#include "core/features/pcl_baseline_table.h"

namespace graspd {
namespace {

const PclBaselineTable& table() {
  static const PclBaselineTable* loaded = nullptr;
  static std::string failure;
  static std::once_flag once;
  std::call_once(once, [] {
    std::vector<std::string> candidates;
    if (const char* env = std::getenv("GRASPD_PCL_MODULE")) candidates.emplace_back(env);
    std::error_code ec;
    const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) {
      candidates.push_back((exe.parent_path() / "libgraspd_pcl.so").string());
      // The installed layout (PREFIX/bin/graspd, PREFIX/lib/graspd/libgraspd_pcl.so).
      candidates.push_back(
          (exe.parent_path().parent_path() / "lib/graspd/libgraspd_pcl.so").string());
    }
    // This code inside a shared object that is not the executable (graspd_engine, in Python).
    static const char anchor = 0;
    Dl_info self{};
    if (dladdr(&anchor, &self) && self.dli_fname) {
      const std::filesystem::path object = std::filesystem::absolute(self.dli_fname, ec);
      if (!ec && object != exe)
        candidates.push_back((object.parent_path().parent_path() / "libgraspd_pcl.so").string());
    }
#ifdef GRASPD_PCL_MODULE_PATH
    candidates.emplace_back(GRASPD_PCL_MODULE_PATH);
#endif
    for (const std::string& path : candidates) {
      if (!std::filesystem::exists(path, ec)) continue;
      void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!handle) {
        failure += "\n  " + path + ": " + dlerror();
        continue;
      }
      using Entry = const PclBaselineTable* (*)();
      const auto entry = reinterpret_cast<Entry>(dlsym(handle, "graspd_pcl_baseline_table"));
      const PclBaselineTable* t = entry ? entry() : nullptr;
      if (t && t->abi == kPclBaselineAbi) {
        loaded = t;
        return;
      }
      failure += "\n  " + path + ": not a compatible graspd_pcl module";
    }
    if (candidates.empty() || failure.empty()) failure += "\n  (no candidate file exists)";
  });
  if (!loaded)
    throw std::runtime_error(
        "the PCL baselines module (libgraspd_pcl.so) cannot be loaded; set "
        "GRASPD_PCL_MODULE to its path. Tried:" +
        failure);
  return *loaded;
}

}  // namespace

int shot_length() {
  return 352;
}
int fpfh_length() {
  return 33;
}
int spin_image_length(const BaselineParams& params) {
  return (params.spin_image_width + 1) * (2 * params.spin_image_width + 1);
}

DescriptorSet compute_shot(const PointCloud& cloud, std::span<const DescriptorQuery> queries,
                           const BaselineParams& params, const ComputeOptions& options) {
  return table().shot(cloud, queries, params, options);
}

DescriptorSet compute_spin_image(const PointCloud& cloud, std::span<const DescriptorQuery> queries,
                                 const BaselineParams& params, const ComputeOptions& options) {
  return table().spin_image(cloud, queries, params, options);
}

DescriptorSet compute_fpfh(const PointCloud& cloud, std::span<const DescriptorQuery> queries,
                           const BaselineParams& params, const ComputeOptions& options) {
  return table().fpfh(cloud, queries, params, options);
}

}  // namespace graspd
