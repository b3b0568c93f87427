// stock_objects.cpp — the default of every --objects-dir flag.
#include "server/commands/stock_objects.h"

#include <CLI/CLI.hpp>
#include <filesystem>
#include <system_error>

namespace graspd::commands {

std::string stock_objects_dir() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share/graspd/data/objects";
    if (fs::is_directory(installed, ec)) return installed.string();
  }
  return GRASPD_SOURCE_DATA_DIR "/objects";
}

void add_object_folder_options(CLI::App& command, std::string& objects_dir,
                               std::string& cache_dir) {
  command.add_option("--objects-dir", objects_dir, "where the stock models live");
  command.add_option("--cache-dir", cache_dir, "cache for convex decompositions (default: none)");
}

}  // namespace graspd::commands
