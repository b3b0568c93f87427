// confined_dir.h — a folder held open by its descriptor, through which files are created, read,
// renamed and removed without ever following a symlink: what a program writes under a folder
// stays under it, whatever links someone planted there.
//
// The rules, each checked on the exact bytes opened:
// - every name is one component: not empty, not "." or "..", no '/' or NUL, at most 255 bytes;
// - a subfolder is opened with O_NOFOLLOW relative to its parent's descriptor, so a symlink
//   anywhere below the root is refused (the root itself is the caller's choice and is trusted);
// - a file is written to a fresh temporary name beside it (O_CREAT|O_EXCL|O_NOFOLLOW: nothing
//   planted there is ever opened) and renamed into place only when complete, so a reader never
//   sees half a file; an existing target that is a symlink or not a regular file is refused;
//   `replace = false` (renameat2's RENAME_NOREPLACE) refuses any existing target;
// - a read opens with O_NOFOLLOW, needs a regular file and stops at a stated size;
// - remove_tree removes links as links and never descends through one.
// On any failure a temporary file is removed again.
//
// Errors are ConfinedFileError: its kind says whether the name was refused (forbidden), was
// already taken (exists), was not there (missing), or the disk failed (storage: full, read-only,
// quota, I/O; the errno travels with it). Messages name the file as `shown` + "/" + name.
// Thread-safe: an object only holds a descriptor; distinct names may be written concurrently.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace graspd {

class ConfinedFileError : public std::runtime_error {
 public:
  enum class Kind { forbidden, exists, missing, storage, other };
  ConfinedFileError(Kind kind, std::string path, const std::string& message, int os_error = 0)
      : std::runtime_error(message), kind_(kind), path_(std::move(path)), os_error_(os_error) {}
  [[nodiscard]] Kind kind() const { return kind_; }
  [[nodiscard]] const std::string& path() const { return path_; }  // as shown in the message
  [[nodiscard]] int os_error() const { return os_error_; }         // 0 when none

 private:
  Kind kind_;
  std::string path_;
  int os_error_;
};

// True for the errno values that mean the disk, not the name, is the problem.
bool is_storage_errno(int error);

class ConfinedDir {
 public:
  // Opens `path` (following symlinks: it is the trusted root). `shown` names it in messages.
  static ConfinedDir open_root(const std::filesystem::path& path, std::string shown);

  ConfinedDir(ConfinedDir&& other) noexcept;
  ConfinedDir& operator=(ConfinedDir&& other) noexcept;
  ConfinedDir(const ConfinedDir&) = delete;
  ConfinedDir& operator=(const ConfinedDir&) = delete;
  ~ConfinedDir();

  // An existing subfolder (missing when it is not there, forbidden for a symlink or a file).
  [[nodiscard]] ConfinedDir subdir(const std::string& name) const;
  // The subfolder, created (mode 0755) when absent; with `exclusive`, an existing one is refused
  // (exists).
  [[nodiscard]] ConfinedDir make_subdir(const std::string& name, bool exclusive = false) const;
  // True when anything (a file, folder or symlink) has this name.
  [[nodiscard]] bool contains(const std::string& name) const;
  // The names in the folder, sorted, without "." and "..".
  [[nodiscard]] std::vector<std::string> list() const;

  // A file written to its temporary name, not yet in place: commit() renames it there, and a
  // pending file destroyed uncommitted is removed. Lets several files appear only once all of
  // them could be written.
  class PendingFile {
   public:
    PendingFile(PendingFile&& other) noexcept;
    PendingFile& operator=(PendingFile&&) = delete;
    PendingFile(const PendingFile&) = delete;
    ~PendingFile();
    void commit();

   private:
    friend class ConfinedDir;
    PendingFile(int dir_fd, std::string name, std::string shown, std::string temporary,
                bool replace)
        : dir_fd_(dir_fd),
          name_(std::move(name)),
          shown_(std::move(shown)),
          temporary_(std::move(temporary)),
          replace_(replace) {}
    int dir_fd_;  // its own copy of the folder's descriptor; -1 once committed
    std::string name_, shown_, temporary_;
    bool replace_;
  };
  // The bytes `write` streams, in a temporary file beside `name`.
  [[nodiscard]] PendingFile prepare_file(const std::string& name,
                                         const std::function<void(std::ostream&)>& write,
                                         bool replace = true) const;
  void write_file(const std::string& name, const std::function<void(std::ostream&)>& write,
                  bool replace = true) const;
  void write_file(const std::string& name, std::string_view bytes, bool replace = true) const;

  // The whole file; refused (forbidden) when it is larger than max_bytes or not a regular file.
  [[nodiscard]] std::string read_file(const std::string& name, std::size_t max_bytes) const;

  // Moves `name` to `target`/`new_name`, refusing (exists) when that name is taken.
  void rename_to(const std::string& name, const ConfinedDir& target,
                 const std::string& new_name) const;
  // Removes `name` and, for a folder, everything in it; links are removed, never followed.
  // Nothing happens when there is no such name.
  void remove_tree(const std::string& name) const;

  [[nodiscard]] const std::string& shown() const { return shown_; }
  [[nodiscard]] std::string shown(const std::string& name) const { return shown_ + "/" + name; }

 private:
  ConfinedDir(int fd, std::string shown) : fd_(fd), shown_(std::move(shown)) {}
  void check_name(const std::string& name) const;
  int fd_ = -1;
  std::string shown_;
};

}  // namespace graspd
