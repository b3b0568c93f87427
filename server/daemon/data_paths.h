// data_paths.h — confining client-given file paths to the server's data directory.
//
// A client names files relative to the data directory. The path is refused when it is empty,
// absolute, contains a ".." component, does not exist, or resolves (following symlinks) to a
// place outside the data directory. Pure apart from reading the file system; thread-safe.
#pragma once

#include <filesystem>
#include <string>

namespace graspd::server {

// The canonical path inside `data_dir` (itself canonical). Throws ServiceError(path_forbidden)
// with a message naming the rule that was broken.
std::filesystem::path confine_to_data_dir(const std::filesystem::path& data_dir,
                                          const std::string& client_path);

}  // namespace graspd::server
