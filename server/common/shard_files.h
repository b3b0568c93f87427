// shard_files.h — what the two kinds of shard files (a sweep's records, shard_records.h; the
// learning stage's grid scores, grid_shards.h) share on disk: files written whole or not at
// all, inputs given as files or folders, and the check that shards 0 … N-1 are each there once.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace graspd {

// Throws std::runtime_error naming the file when it cannot be read.
std::string read_file_bytes(const std::filesystem::path& path);

// Writes `text` to a temporary file beside `path` and renames it into place, so `path` is whole
// or absent. Throws std::runtime_error naming the file when either step fails.
void write_file_atomically(const std::filesystem::path& path, const std::string& text);
// The same, with `write` streaming the contents.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write);

bool ends_with(const std::string& text, const std::string& suffix);

// `inputs` with every folder replaced by its regular files whose names end in `suffix`, sorted
// by name. Throws std::runtime_error for a folder without one, naming `what` ("shard
// manifests (*.shard.json)").
std::vector<std::filesystem::path> expand_shard_folders(const std::vector<std::string>& inputs,
                                                        const std::string& suffix,
                                                        const std::string& what);

// Checks that the shards given (indices[k] is the shard in paths[k], each < count) are shards
// 0 … count-1, each once; throws std::runtime_error naming a doubled shard's two files or the
// missing shards. `what` names the kind: "shard", "grid shard".
void check_every_shard_once(const std::vector<std::size_t>& indices,
                            const std::vector<std::filesystem::path>& paths, std::size_t count,
                            const std::string& what);

}  // namespace graspd
