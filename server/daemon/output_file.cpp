// output_file.cpp — see output_file.h.
#include "server/daemon/output_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <streambuf>

#include "server/daemon/service_error.h"

namespace graspd::server {
namespace {

constexpr std::size_t kMaxComponentBytes = 255;  // NAME_MAX on Linux file systems
constexpr std::size_t kMaxPathBytes = 1024;

[[noreturn]] void refuse(const std::string& client_path, const std::string& why) {
  throw ServiceError(Refusal::path_forbidden, "output '" + client_path + "': " + why,
                     {{"path", client_path}});
}

[[noreturn]] void storage_failure(const std::string& client_path, const std::string& doing,
                                  int error) {
  throw ServiceError(Refusal::storage_error,
                     "output '" + client_path + "': " + doing + ": " + std::strerror(error),
                     {{"path", client_path}}, error);
}

bool is_storage_errno(int error) {
  return error == ENOSPC || error == EDQUOT || error == EROFS || error == EIO || error == EFBIG;
}

// Owns a file descriptor.
class Fd {
 public:
  explicit Fd(int fd = -1) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  Fd(Fd&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }
  Fd& operator=(Fd&& other) noexcept {
    std::swap(fd_, other.fd_);
    return *this;
  }
  [[nodiscard]] int get() const { return fd_; }
  // close(2) can report a deferred write error (NFS, quotas): callers of a written file check it.
  int close_checked() {
    const int rc = ::close(fd_);
    fd_ = -1;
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

}  // namespace

bool is_server_file(const std::string& name) {
  return name.rfind("graspd.", 0) == 0 || name.rfind("server.json", 0) == 0 || name == "cache";
}

OutputTarget check_output_path(const std::filesystem::path& data_dir,
                               const std::string& client_path) {
  OutputTarget target{data_dir, {}, {}, client_path};
  if (client_path.empty()) refuse(client_path, "empty");
  if (client_path.find('\0') != std::string::npos) refuse(client_path, "contains a NUL byte");
  if (client_path.size() > kMaxPathBytes)
    refuse(client_path.substr(0, 64) + "…",
           "longer than " + std::to_string(kMaxPathBytes) + " bytes");
  if (client_path.front() == '/') refuse(client_path, "must be relative to the data directory");
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (start <= client_path.size()) {
    const std::size_t end = std::min(client_path.find('/', start), client_path.size());
    const std::string part = client_path.substr(start, end - start);
    if (part.empty() && end < client_path.size()) refuse(client_path, "has an empty component");
    if (part == "." || part == "..") refuse(client_path, "must not contain '.' or '..'");
    if (part.size() > kMaxComponentBytes)
      refuse(client_path, "a component is longer than 255 bytes");
    parts.push_back(part);
    start = end + 1;
  }
  if (parts.back().empty()) refuse(client_path, "names a folder, not a file");
  if (is_server_file(parts.front()))
    refuse(client_path, "the server's own files (graspd.*, server.json, cache/) cannot be written");
  target.name = parts.back();
  parts.pop_back();
  target.folders = std::move(parts);
  return target;
}

void write_output_file(const OutputTarget& target,
                       const std::function<void(std::ostream&)>& write) {
  const std::string& shown = target.client_path;
  Fd dir(::open(target.data_dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (dir.get() < 0) storage_failure(shown, "opening the data directory", errno);
  for (const std::string& folder : target.folders) {
    Fd next(::openat(dir.get(), folder.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
    if (next.get() < 0) {
      const int error = errno;
      if (error == ELOOP) refuse(shown, "folder '" + folder + "' is a symlink");
      if (error == ENOENT) refuse(shown, "folder '" + folder + "' does not exist");
      if (error == ENOTDIR) refuse(shown, "'" + folder + "' is not a folder");
      storage_failure(shown, "opening folder '" + folder + "'", error);
    }
    dir = std::move(next);
  }
  struct stat existing {};
  if (::fstatat(dir.get(), target.name.c_str(), &existing, AT_SYMLINK_NOFOLLOW) == 0) {
    if (S_ISLNK(existing.st_mode)) refuse(shown, "is a symlink");
    if (!S_ISREG(existing.st_mode)) refuse(shown, "exists and is not a regular file");
  }

  // A fresh name each time: O_EXCL refuses anything already there, symlinks included.
  static std::atomic<std::uint64_t> counter{0};
  std::string temp;
  Fd file;
  for (int tries = 0; tries < 16 && file.get() < 0; ++tries) {
    temp.assign(1, '.');
    temp.append(target.name, 0, 200)
        .append(".")
        .append(std::to_string(::getpid()))
        .append("-")
        .append(std::to_string(counter.fetch_add(1)))
        .append(".part");
    file = Fd(::openat(dir.get(), temp.c_str(),
                       O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644));
    if (file.get() < 0 && errno != EEXIST) storage_failure(shown, "creating the file", errno);
  }
  if (file.get() < 0) refuse(shown, "cannot create a temporary file beside it");

  auto discard = [&] { ::unlinkat(dir.get(), temp.c_str(), 0); };
  try {
    FdStreamBuffer buffer(file.get());
    std::ostream stream(&buffer);
    try {
      write(stream);
      stream.flush();
    } catch (const std::exception&) {
      // A writer that finds its stream failed says so in its own words; the errno behind it
      // (a full disk is the common case) is what the client needs to hear.
      if (buffer.error() == 0) throw;
    }
    const int error = buffer.error() != 0 ? buffer.error() : file.close_checked();
    if (error != 0) {
      if (is_storage_errno(error)) storage_failure(shown, "writing", error);
      throw std::runtime_error("writing output '" + shown + "': " + std::strerror(error));
    }
    if (!stream) throw std::runtime_error("writing output '" + shown + "' failed");
    if (::renameat(dir.get(), temp.c_str(), dir.get(), target.name.c_str()) != 0) {
      const int rename_error = errno;
      if (rename_error == EISDIR) refuse(shown, "is a folder");
      storage_failure(shown, "renaming into place", rename_error);
    }
  } catch (...) {
    discard();
    throw;
  }
}

}  // namespace graspd::server
