// data_paths.h — confining client-given file paths to the server's data directory.
//
// A client names files relative to the data directory. The path is refused when it is empty,
// absolute, contains a ".." component, does not exist, or resolves (following symlinks) to a
// place outside the data directory. Pure apart from reading the file system; thread-safe.
#pragma once

#include <filesystem>
#include <string>

namespace graspd::server {

// The canonical path inside `data_dir` (itself canonical). Throws RpcError(path_forbidden)
// with a message naming the rule that was broken.
std::filesystem::path confine_to_data_dir(const std::filesystem::path& data_dir,
                                          const std::string& client_path);

// A file the server may create or replace for a client: its folder must exist inside the data
// directory (same rules as above), its name must not be "." or "..", and it must not be an
// existing symlink. Throws RpcError(path_forbidden).
std::filesystem::path confine_new_file(const std::filesystem::path& data_dir,
                                       const std::string& client_path);

}  // namespace graspd::server
