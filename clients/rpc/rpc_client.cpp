// rpc_client.cpp — POSIX sockets, line framing and request/response matching (rpc_client.h).
#include "clients/rpc/rpc_client.h"

#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>

#include "proto/jsonrpc.h"

namespace graspd::client {
namespace {

int connect_unix(const std::string& path) {
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  if (path.size() >= sizeof(address.sun_path))
    throw ConnectionError("socket path too long: " + path);
  std::memcpy(address.sun_path, path.c_str(), path.size() + 1);
  const int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0 || connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)) != 0) {
    const std::string why = std::strerror(errno);
    if (fd >= 0) close(fd);
    throw ConnectionError("cannot connect to unix:" + path + ": " + why);
  }
  return fd;
}

int connect_tcp(const std::string& host_port) {
  const auto colon = host_port.rfind(':');
  if (colon == std::string::npos)
    throw ConnectionError("endpoint '" + host_port + "' needs HOST:PORT");
  std::string host = host_port.substr(0, colon);
  const std::string port = host_port.substr(colon + 1);
  if (host.size() > 2 && host.front() == '[' && host.back() == ']')
    host = host.substr(1, host.size() - 2);
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  if (const int rc = getaddrinfo(host.c_str(), port.c_str(), &hints, &found); rc != 0)
    throw ConnectionError("cannot resolve " + host_port + ": " + gai_strerror(rc));
  std::string why = "no address";
  for (addrinfo* a = found; a; a = a->ai_next) {
    const int fd = socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) continue;
    if (connect(fd, a->ai_addr, a->ai_addrlen) == 0) {
      const int one = 1;
      setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
      freeaddrinfo(found);
      return fd;
    }
    why = std::strerror(errno);
    close(fd);
  }
  freeaddrinfo(found);
  throw ConnectionError("cannot connect to " + host_port + ": " + why);
}

}  // namespace

int connect_endpoint(const std::string& endpoint) {
  if (endpoint.rfind("unix:", 0) == 0) return connect_unix(endpoint.substr(5));
  if (endpoint.rfind("tcp://", 0) == 0) return connect_tcp(endpoint.substr(6));
  if (endpoint.find('/') != std::string::npos) return connect_unix(endpoint);
  return connect_tcp(endpoint);
}

RpcClient::RpcClient(const std::string& endpoint, double timeout_s)
    : fd_(connect_endpoint(endpoint)), timeout_s_(timeout_s) {}

RpcClient::~RpcClient() {
  if (fd_ >= 0) close(fd_);
}

void RpcClient::send_line(const std::string& line) {
  std::string data = line;
  data.push_back('\n');
  std::size_t sent = 0;
  while (sent < data.size()) {
    const ssize_t n = ::send(fd_, data.data() + sent, data.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw ConnectionError(std::string("send failed: ") + std::strerror(errno));
    sent += static_cast<std::size_t>(n);
  }
}

bool RpcClient::fill(double timeout_s) {
  pollfd p{fd_, POLLIN, 0};
  const int wait_ms = timeout_s > 0 ? static_cast<int>(timeout_s * 1000.0) : -1;
  int rc;
  do {
    rc = poll(&p, 1, wait_ms);
  } while (rc < 0 && errno == EINTR);
  if (rc == 0) return false;
  char chunk[65536];
  const ssize_t n = recv(fd_, chunk, sizeof(chunk), 0);
  if (n == 0) throw ConnectionError("the server closed the connection");
  if (n < 0) throw ConnectionError(std::string("receive failed: ") + std::strerror(errno));
  buffer_.append(chunk, static_cast<std::size_t>(n));
  return true;
}

std::string RpcClient::read_line() {
  std::size_t scanned = 0;
  for (;;) {
    const auto end = buffer_.find('\n', scanned);
    if (end != std::string::npos) {
      std::string line = buffer_.substr(0, end);
      buffer_.erase(0, end + 1);
      return line;
    }
    scanned = buffer_.size();
    if (!fill(timeout_s_)) throw ConnectionError("timed out waiting for the server");
  }
}

nlohmann::json RpcClient::call(const std::string& method, const nlohmann::json& params) {
  const std::int64_t id = next_id_++;
  send_line(proto::make_request(id, method, params).dump());
  for (;;) {
    nlohmann::json message = nlohmann::json::parse(read_line(), nullptr, false);
    if (message.is_discarded()) throw ConnectionError("the server sent a line that is not JSON");
    if (!message.contains("id")) {
      if (on_notification_) on_notification_(message);
      continue;
    }
    // An error without an id (e.g. a refused connection) answers whatever we asked.
    if (message["id"] != id && !message["id"].is_null()) continue;
    if (message.contains("error")) {
      const nlohmann::json& e = message["error"];
      throw proto::RpcError(static_cast<proto::ErrorCode>(e.value("code", 0)),
                            e.value("message", "unknown error"), e.value("data", nlohmann::json()));
    }
    return message["result"];
  }
}

std::optional<nlohmann::json> RpcClient::wait_notification(double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    const auto end = buffer_.find('\n');
    if (end != std::string::npos) {
      nlohmann::json message = nlohmann::json::parse(read_line(), nullptr, false);
      if (!message.is_discarded() && !message.contains("id")) return message;
      continue;
    }
    const double left =
        std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0 || !fill(left)) return std::nullopt;
  }
}

std::string endpoint_from_data_dir(const std::string& data_dir) {
  std::ifstream in(data_dir + "/server.json");
  if (!in)
    throw ConnectionError("no server.json in " + data_dir + ": is `graspd serve --data-dir " +
                          data_dir + "` running?");
  const nlohmann::json info = nlohmann::json::parse(in, nullptr, false);
  if (info.is_discarded()) throw ConnectionError(data_dir + "/server.json is not JSON");
  if (info.contains("tcp") && info["tcp"].is_string()) return info["tcp"];
  if (info.contains("unix") && info["unix"].is_string())
    return "unix:" + info["unix"].get<std::string>();
  throw ConnectionError(data_dir + "/server.json names no endpoint");
}

}  // namespace graspd::client
