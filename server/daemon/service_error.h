// service_error.h — what the server's services refuse, said in their own terms: the job manager,
// the object registry, and the parsers below the handlers that turn a request's parameters into
// work (object building, sweep and experiment parameters, data-directory and output paths).
// They know nothing of the wire: the dispatcher turns a ServiceError into the protocol's error
// of the same name (proto/jsonrpc.h), with its subjects (and an OS error number) as the error's
// data. Only the handlers, the dispatcher and the network make protocol errors themselves.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace graspd::server {

enum class Refusal {
  invalid_params,  // the parameters cannot run: inconsistent, out of range or unusable
  not_found,       // no such job or object
  conflict,        // the request contradicts the state (a reused client key, an object in use)
  limit_exceeded,  // a configured limit is reached
  shutting_down,   // the server takes no new work
  path_forbidden,  // a path outside the data directory, or a file name the server will not write
  storage_error,   // the disk refused a write (full, read-only, I/O error); os_error() says how
};

// message() is the whole message (what() would end it at a NUL byte from a client's text).
class ServiceError : public std::runtime_error {
 public:
  // `subjects`: what the refusal concerns, as (kind, id): {"job", "job-3"}, {"object", "obj-2"},
  // {"path", "out/a.jsonl"}. `os_error`: the errno of a storage_error, 0 when there is none.
  using Subjects = std::vector<std::pair<std::string, std::string>>;
  ServiceError(Refusal refusal, const std::string& message, Subjects subjects = {},
               int os_error = 0)
      : std::runtime_error(message),
        refusal_(refusal),
        message_(message),
        subjects_(std::move(subjects)),
        os_error_(os_error) {}
  [[nodiscard]] Refusal refusal() const { return refusal_; }
  [[nodiscard]] const std::string& message() const { return message_; }
  [[nodiscard]] const Subjects& subjects() const { return subjects_; }
  [[nodiscard]] int os_error() const { return os_error_; }

 private:
  Refusal refusal_;
  std::string message_;
  Subjects subjects_;
  int os_error_;
};

// The common case: a request's parameters cannot work, and the message says why.
[[noreturn]] inline void refuse_params(const std::string& message) {
  throw ServiceError(Refusal::invalid_params, message);
}

}  // namespace graspd::server
