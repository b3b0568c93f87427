// service_error.h — what the server's services (the job manager, the object registry) refuse,
// said in their own terms. They know nothing of the wire: the dispatcher turns a ServiceError
// into the protocol's error of the same name (proto/jsonrpc.h), with its subjects as the
// error's data.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace graspd::server {

enum class Refusal {
  not_found,       // no such job or object
  conflict,        // the request contradicts the state (a reused client key, an object in use)
  limit_exceeded,  // a configured limit is reached
  shutting_down,   // the server takes no new work
};

class ServiceError : public std::runtime_error {
 public:
  // `subjects`: what the refusal concerns, as (kind, id): {"job", "job-3"}, {"object", "obj-2"}.
  using Subjects = std::vector<std::pair<std::string, std::string>>;
  ServiceError(Refusal refusal, const std::string& message, Subjects subjects = {})
      : std::runtime_error(message), refusal_(refusal), subjects_(std::move(subjects)) {}
  [[nodiscard]] Refusal refusal() const { return refusal_; }
  [[nodiscard]] const Subjects& subjects() const { return subjects_; }

 private:
  Refusal refusal_;
  Subjects subjects_;
};

}  // namespace graspd::server
