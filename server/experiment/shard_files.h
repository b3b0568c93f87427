// shard_files.h — what the two kinds of shard files (a sweep's records, shard_records.h; the
// learning stage's grid scores, grid_shards.h) share on disk: files written whole or not at
// all, inputs given as files or folders, and the check that shards 0 … N-1 are each there once.
//
// Shard files come from other machines, so they are data, not instructions: every read is of
// a regular file and bounded in size (a named /dev/zero or FIFO is refused, not read for ever);
// a file a manifest names is one plain name read from the manifest's own folder without
// following a link; and every write goes to a fresh O_EXCL temporary file renamed into place
// (core/common/confined_dir.h), so nothing planted at a temporary name redirects it.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

namespace graspd {

// The largest shard file read: a records file of 500,000 attempts is about 1 GB.
inline constexpr std::size_t kMaxShardFileBytes = std::size_t{4} << 30;

// A file the user named (a link to a regular file is followed: the user chose it). Throws
// std::runtime_error naming the file when it cannot be read, is not a regular file, or holds
// more than max_bytes.
std::string read_file_bytes(const std::filesystem::path& path,
                            std::size_t max_bytes = kMaxShardFileBytes);

// The file `name` that another file in `folder` names: one plain component (no '/', '.' or
// '..'), read without following a link. Throws std::runtime_error as read_file_bytes does.
std::string read_named_file(const std::filesystem::path& folder, const std::string& name,
                            std::size_t max_bytes = kMaxShardFileBytes);

// True when both paths name the same existing file (device and inode).
bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);

// Writes `text` to a fresh temporary file beside `path` and renames it into place, so `path` is
// whole or absent; an existing `path` that is a symlink or not a regular file is refused.
// Throws std::runtime_error naming the file when any step fails.
void write_file_atomically(const std::filesystem::path& path, const std::string& text);
// The same, with `write` streaming the contents.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write);

bool ends_with(const std::string& text, const std::string& suffix);

// doc[key] as a whole number in 0 … max (not 1.5, -1 or "3"). Throws std::runtime_error naming
// `shown` and the key, or nlohmann::json's out_of_range when the key is missing.
std::size_t whole_number(const nlohmann::json& doc, const char* key, std::size_t max,
                         const std::string& shown);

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
