// output_file.h — files the server writes for a client inside its data directory (today the
// `output` of descriptor.compute), written so that no client name can reach anything else.
//
// The rules, all checked on the exact bytes that are opened:
// - the name is relative, has no NUL byte, no "." or ".." component, components of at most
//   255 bytes and at most 1024 bytes in all;
// - no component is a symlink (each folder is opened with O_NOFOLLOW, relative to the one
//   before, starting from the data directory's own descriptor), and every folder exists;
// - the server's own files (graspd.db and everything else named graspd.*, server.json*, the
//   cache/ folder) are never a target: see is_server_file;
// - the bytes go to a new temporary file beside the target (O_CREAT|O_EXCL|O_NOFOLLOW), which
//   is renamed over the target (renameat) only when complete: a reader never sees half a file,
//   nothing planted at the temporary name is ever opened, an existing target that is a symlink
//   or not a regular file is refused (and one swapped in later is replaced by the rename, not
//   followed). On any failure the temporary file is removed. All of this is
//   core/common/confined_dir.h; this file adds the client-name rules and the server's errors.
// - several files (descriptors and their sidecar) appear together or not at all: each is
//   written to its temporary name first, and renamed only once all of them were written.
//
// Errors are ServiceError (service_error.h): path_forbidden for a refused name, storage_error
// (with the errno) when the disk is full, read-only or failing. Thread-safe: no shared state.
#pragma once

#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace graspd::server {

// A checked output name: its folders (relative to the data directory) and file name.
struct OutputTarget {
  std::filesystem::path data_dir;
  std::vector<std::string> folders;
  std::string name;
  std::string client_path;  // as the client gave it, for messages
};

// True for a top-level name the server itself keeps in its data directory.
bool is_server_file(const std::string& top_level_name);

// Checks the name's form (not the file system): cheap, so callers check before expensive work.
OutputTarget check_output_path(const std::filesystem::path& data_dir,
                               const std::string& client_path);

// One file of write_output_files: where, and what `write` streams into it.
struct OutputContents {
  const OutputTarget* target;
  std::function<void(std::ostream&)> write;
};

// Creates the files in order; each target appears only once every one of them is written and
// flushed, and none does when any of them is refused or fails.
void write_output_files(const std::vector<OutputContents>& files);

}  // namespace graspd::server
