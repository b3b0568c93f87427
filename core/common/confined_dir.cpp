// confined_dir.cpp — openat, mkdirat, renameat2 and unlinkat relative to held descriptors (see
// confined_dir.h).
#include "core/common/confined_dir.h"

#include <dirent.h>
#include <fcntl.h>
#include <stdio.h>  // renameat2, RENAME_NOREPLACE
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <streambuf>
#include <utility>

namespace graspd {
namespace {

using Kind = ConfinedFileError::Kind;

constexpr std::size_t kMaxNameBytes = 255;  // NAME_MAX on Linux file systems

[[noreturn]] void fail(Kind kind, const std::string& path, const std::string& why, int error = 0) {
  throw ConfinedFileError(kind, path, "'" + path + "': " + why, error);
}

// The system's refusal as the kind it means.
[[noreturn]] void fail_errno(const std::string& path, const std::string& doing, int error) {
  Kind kind = Kind::other;
  if (is_storage_errno(error))
    kind = Kind::storage;
  else if (error == ELOOP || error == ENOTDIR || error == EISDIR || error == EACCES ||
           error == EPERM || error == EXDEV)
    kind = Kind::forbidden;
  else if (error == ENOENT)
    kind = Kind::missing;
  else if (error == EEXIST || error == ENOTEMPTY)
    kind = Kind::exists;
  std::string why = doing + ": " + std::strerror(error);
  if (error == ELOOP) why = doing + ": it is a symlink, which is never followed here";
  fail(kind, path, why, error);
}

// A descriptor closed on scope exit.
class Fd {
 public:
  explicit Fd(int fd = -1) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  Fd& operator=(Fd&& other) noexcept {
    std::swap(fd_, other.fd_);
    return *this;
  }
  [[nodiscard]] int get() const { return fd_; }
  // close(2) can report a deferred write error (NFS, quotas): a written file's close is checked.
  int close_checked() {
    const int rc = ::close(std::exchange(fd_, -1));
    return rc == 0 ? 0 : errno;
  }

 private:
  int fd_;
};

// A stream buffer over a descriptor that remembers the first write error.
class FdStreamBuffer : public std::streambuf {
 public:
  explicit FdStreamBuffer(int fd) : fd_(fd) {
    setp(buffer_.data(), buffer_.data() + buffer_.size());
  }
  [[nodiscard]] int error() const { return error_; }

 protected:
  int_type overflow(int_type c) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return drain() ? 0 : -1; }

 private:
  bool drain() {
    const char* p = pbase();
    while (p < pptr()) {
      const ssize_t n = ::write(fd_, p, static_cast<std::size_t>(pptr() - p));
      if (n < 0) {
        if (errno == EINTR) continue;
        if (error_ == 0) error_ = errno;
        return false;
      }
      p += n;
    }
    setp(buffer_.data(), buffer_.data() + buffer_.size());
    return true;
  }

  int fd_;
  int error_ = 0;
  std::array<char, 1 << 16> buffer_{};
};

// RENAME_NOREPLACE where the file system has it, else a hard link (which never replaces either)
// and the old name's removal.
int rename_no_replace(int from_dir, const char* from, int to_dir, const char* to) {
  if (::renameat2(from_dir, from, to_dir, to, RENAME_NOREPLACE) == 0) return 0;
  if (errno != EINVAL && errno != ENOSYS) return errno;
  if (::linkat(from_dir, from, to_dir, to, 0) != 0) return errno;
  ::unlinkat(from_dir, from, 0);
  return 0;
}

void remove_children(int dir_fd, const std::string& shown, int depth);

void remove_entry(int dir_fd, const std::string& name, const std::string& shown, int depth) {
  struct stat st {};
  if (::fstatat(dir_fd, name.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0) {
    if (errno == ENOENT) return;
    fail_errno(shown, "looking at it", errno);
  }
  if (S_ISDIR(st.st_mode)) {
    if (depth > 64) fail(Kind::forbidden, shown, "folders nested more than 64 deep");
    Fd child(::openat(dir_fd, name.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
    if (child.get() < 0) fail_errno(shown, "opening it", errno);
    remove_children(child.get(), shown, depth + 1);
    if (::unlinkat(dir_fd, name.c_str(), AT_REMOVEDIR) != 0 && errno != ENOENT)
      fail_errno(shown, "removing it", errno);
    return;
  }
  if (::unlinkat(dir_fd, name.c_str(), 0) != 0 && errno != ENOENT)
    fail_errno(shown, "removing it", errno);
}

std::vector<std::string> names_in(int dir_fd, const std::string& shown) {
  const int copy = ::openat(dir_fd, ".", O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (copy < 0) fail_errno(shown, "listing it", errno);
  DIR* d = ::fdopendir(copy);
  if (!d) {
    const int error = errno;
    ::close(copy);
    fail_errno(shown, "listing it", error);
  }
  std::vector<std::string> names;
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name != "." && name != "..") names.push_back(name);
  }
  ::closedir(d);
  std::sort(names.begin(), names.end());
  return names;
}

void remove_children(int dir_fd, const std::string& shown, int depth) {
  for (const std::string& name : names_in(dir_fd, shown))
    remove_entry(dir_fd, name, shown + "/" + name, depth);
}

}  // namespace

bool is_storage_errno(int error) {
  return error == ENOSPC || error == EDQUOT || error == EROFS || error == EIO || error == EFBIG;
}

ConfinedDir ConfinedDir::open_root(const std::filesystem::path& path, std::string shown) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) fail_errno(shown, "opening the folder", errno);
  return {fd, std::move(shown)};
}

ConfinedDir::ConfinedDir(ConfinedDir&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), shown_(std::move(other.shown_)) {}

ConfinedDir& ConfinedDir::operator=(ConfinedDir&& other) noexcept {
  std::swap(fd_, other.fd_);
  std::swap(shown_, other.shown_);
  return *this;
}

ConfinedDir::~ConfinedDir() {
  if (fd_ >= 0) ::close(fd_);
}

void ConfinedDir::check_name(const std::string& name) const {
  // Character loops, not find(): GCC 12 misreads the bounds of memchr here (-Wstringop-overread).
  const bool has_nul = std::any_of(name.begin(), name.end(), [](char c) { return c == '\0'; });
  const bool has_slash = std::any_of(name.begin(), name.end(), [](char c) { return c == '/'; });
  if (name.empty()) fail(Kind::forbidden, shown_ + "/", "an empty name");
  if (has_nul) fail(Kind::forbidden, shown_ + "/…", "a name with a NUL byte");
  if (name == "." || name == "..") fail(Kind::forbidden, shown(name), "'.' and '..' are refused");
  if (has_slash) fail(Kind::forbidden, shown(name), "a name is one component, without '/'");
  if (name.size() > kMaxNameBytes)
    fail(Kind::forbidden, shown(std::string(name.begin(), name.begin() + 32) + "…"),
         "a name is at most 255 bytes");
}

ConfinedDir ConfinedDir::subdir(const std::string& name) const {
  check_name(name);
  const int fd = ::openat(fd_, name.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) {
    const int error = errno;
    if (error == ENOENT) fail(Kind::missing, shown(name), "no such folder", error);
    struct stat st {};
    // O_DIRECTORY is checked before O_NOFOLLOW: a link to a folder says ENOTDIR, not ELOOP.
    if (error == ELOOP ||
        (::fstatat(fd_, name.c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISLNK(st.st_mode)))
      fail(Kind::forbidden, shown(name), "a symlink, which is never followed here", error);
    if (error == ENOTDIR) fail(Kind::forbidden, shown(name), "not a folder", error);
    fail_errno(shown(name), "opening the folder", error);
  }
  return {fd, shown(name)};
}

ConfinedDir ConfinedDir::make_subdir(const std::string& name, bool exclusive) const {
  check_name(name);
  if (::mkdirat(fd_, name.c_str(), 0755) != 0) {
    const int error = errno;
    if (error != EEXIST) fail_errno(shown(name), "creating the folder", error);
    if (exclusive) fail(Kind::exists, shown(name), "already exists", error);
  }
  return subdir(name);
}

bool ConfinedDir::contains(const std::string& name) const {
  check_name(name);
  struct stat st {};
  return ::fstatat(fd_, name.c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0;
}

std::vector<std::string> ConfinedDir::list() const {
  return names_in(fd_, shown_);
}

ConfinedDir::PendingFile::PendingFile(PendingFile&& other) noexcept
    : dir_fd_(std::exchange(other.dir_fd_, -1)),
      name_(std::move(other.name_)),
      shown_(std::move(other.shown_)),
      temporary_(std::move(other.temporary_)),
      replace_(other.replace_) {}

ConfinedDir::PendingFile::~PendingFile() {
  if (dir_fd_ < 0) return;
  ::unlinkat(dir_fd_, temporary_.c_str(), 0);
  ::close(dir_fd_);
}

void ConfinedDir::PendingFile::commit() {
  if (dir_fd_ < 0) return;
  const int fd = dir_fd_;
  const std::string& path = shown_;
  int error = 0;
  if (replace_) {
    error = ::renameat(fd, temporary_.c_str(), fd, name_.c_str()) == 0 ? 0 : errno;
  } else {
    error = rename_no_replace(fd, temporary_.c_str(), fd, name_.c_str());
  }
  if (error != 0) {
    if (error == EEXIST) fail(Kind::exists, path, "already exists", error);
    if (error == EISDIR) fail(Kind::forbidden, path, "is a folder", error);
    fail_errno(path, "renaming it into place", error);
  }
  ::close(std::exchange(dir_fd_, -1));
}

ConfinedDir::PendingFile ConfinedDir::prepare_file(const std::string& name,
                                                   const std::function<void(std::ostream&)>& write,
                                                   bool replace) const {
  check_name(name);
  const std::string path = shown(name);
  struct stat existing {};
  if (::fstatat(fd_, name.c_str(), &existing, AT_SYMLINK_NOFOLLOW) == 0) {
    if (!replace) fail(Kind::exists, path, "already exists");
    if (S_ISLNK(existing.st_mode)) fail(Kind::forbidden, path, "is a symlink");
    if (!S_ISREG(existing.st_mode)) fail(Kind::forbidden, path, "exists and is not a regular file");
  }
  // A fresh name each time: O_EXCL refuses anything already there, symlinks included.
  static std::atomic<std::uint64_t> counter{0};
  std::string temporary;
  Fd file;
  for (int tries = 0; tries < 16 && file.get() < 0; ++tries) {
    temporary.assign(1, '.');
    temporary.append(name, 0, 200)
        .append(".")
        .append(std::to_string(::getpid()))
        .append("-")
        .append(std::to_string(counter.fetch_add(1)))
        .append(".part");
    file = Fd(::openat(fd_, temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC,
                       0644));
    if (file.get() < 0 && errno != EEXIST) fail_errno(path, "creating the file", errno);
  }
  if (file.get() < 0) fail(Kind::forbidden, path, "cannot create a temporary file beside it");
  const int dir_copy = ::fcntl(fd_, F_DUPFD_CLOEXEC, 0);
  if (dir_copy < 0) {
    const int error = errno;
    ::unlinkat(fd_, temporary.c_str(), 0);
    fail_errno(path, "holding its folder", error);
  }
  // From here the pending file removes the temporary one on any throw.
  PendingFile pending(dir_copy, name, path, temporary, replace);

  FdStreamBuffer buffer(file.get());
  std::ostream stream(&buffer);
  try {
    write(stream);
    stream.flush();
  } catch (const std::exception&) {
    // A writer that finds its stream failed says so in its own words; the errno behind it (a
    // full disk is the common case) is what the caller needs to hear.
    if (buffer.error() == 0) throw;
  }
  const int error = buffer.error() != 0 ? buffer.error() : file.close_checked();
  if (error != 0) fail_errno(path, "writing it", error);
  if (!stream) fail(Kind::other, path, "writing it failed");
  return pending;
}

void ConfinedDir::write_file(const std::string& name,
                             const std::function<void(std::ostream&)>& write, bool replace) const {
  prepare_file(name, write, replace).commit();
}

void ConfinedDir::write_file(const std::string& name, std::string_view bytes, bool replace) const {
  write_file(
      name, [&](std::ostream& out) { out.write(bytes.data(), static_cast<long>(bytes.size())); },
      replace);
}

std::string ConfinedDir::read_file(const std::string& name, std::size_t max_bytes) const {
  check_name(name);
  const std::string path = shown(name);
  // O_NONBLOCK: a FIFO planted at the name must not hang the open.
  Fd file(::openat(fd_, name.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC));
  if (file.get() < 0) {
    if (errno == ENOENT) fail(Kind::missing, path, "no such file", ENOENT);
    fail_errno(path, "opening it", errno);
  }
  struct stat st {};
  if (::fstat(file.get(), &st) != 0) fail_errno(path, "looking at it", errno);
  if (!S_ISREG(st.st_mode)) fail(Kind::forbidden, path, "is not a regular file");
  if (static_cast<std::size_t>(st.st_size) > max_bytes)
    fail(Kind::forbidden, path,
         std::to_string(st.st_size) + " bytes, more than the " + std::to_string(max_bytes) +
             " allowed");
  std::string bytes(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::read(file.get(), bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail_errno(path, "reading it", errno);
    if (n == 0) break;  // it shrank meanwhile
    done += static_cast<std::size_t>(n);
  }
  bytes.resize(done);
  return bytes;
}

void ConfinedDir::rename_to(const std::string& name, const ConfinedDir& target,
                            const std::string& new_name) const {
  check_name(name);
  target.check_name(new_name);
  const int error = rename_no_replace(fd_, name.c_str(), target.fd_, new_name.c_str());
  if (error == EEXIST || error == ENOTEMPTY)
    fail(Kind::exists, target.shown(new_name), "already exists", error);
  if (error != 0) fail_errno(target.shown(new_name), "moving " + shown(name) + " there", error);
}

void ConfinedDir::remove_tree(const std::string& name) const {
  check_name(name);
  remove_entry(fd_, name, shown(name), 0);
}

}  // namespace graspd
