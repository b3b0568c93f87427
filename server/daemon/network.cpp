// network.cpp — Asio acceptors and sessions (see network.h).
#include "server/daemon/network.h"

#include <spdlog/spdlog.h>
#include <sys/stat.h>

#include <malloc.h>

#include <asio.hpp>
#include <condition_variable>
#include <csignal>
#include <deque>
#include <filesystem>
#include <set>
#include <thread>

#include "proto/jsonrpc.h"

namespace graspd::server {
namespace {

using proto::ErrorCode;
// A client that stops reading: past kPauseReadingBytes of unsent answers its requests are no
// longer read (TCP holds it back); past kMaxQueuedOutputBytes waiting behind the write in
// progress, not counting the largest waiting answer, it is dropped; and a write that moves no
// byte for idle_timeout_s closes it. So one answer of any size is always sent, even queued
// behind a small one and followed by notifications: a whole frame's descriptor matrix is 93 MB
// of base64 (until 2026-12-23 any answer over 64 MiB closed the connection instead).
constexpr std::size_t kPauseReadingBytes = 4u << 20;
constexpr std::size_t kMaxQueuedOutputBytes = 64u << 20;
// Before session.auth a line is at most this long: a token request is tiny, and a stranger's
// 40 MB line must not be parsed at all.
constexpr std::size_t kUnauthenticatedLineBytes = 64u << 10;
// From this length on a line is parsed by the LineParser, off the network thread (a 256 KiB
// line parses in about 2 ms).
constexpr std::size_t kOffThreadLineBytes = 256u << 10;

class SessionBase : public Connection {
 public:
  virtual void close() = 0;
};

// One thread that parses long lines, in arrival order, one at a time.
class LineParser {
 public:
  LineParser() : thread_([this] { loop(); }) {}
  ~LineParser() {
    {
      std::lock_guard lock(mutex_);
      exit_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  LineParser(const LineParser&) = delete;
  LineParser& operator=(const LineParser&) = delete;

  void submit(std::function<void()> work) {
    {
      std::lock_guard lock(mutex_);
      queue_.push_back(std::move(work));
    }
    wake_.notify_one();
  }

 private:
  void loop() {
    std::unique_lock lock(mutex_);
    for (;;) {
      wake_.wait(lock, [this] { return exit_ || !queue_.empty(); });
      if (exit_) return;  // what is queued is dropped: the server is going away
      std::function<void()> work = std::move(queue_.front());
      queue_.pop_front();
      lock.unlock();
      work();
      work = nullptr;  // its line and session are released here, not under the lock
      lock.lock();
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> queue_;
  bool exit_ = false;
  std::thread thread_;  // last: started after everything it uses
};

template <class Socket>
class Session : public SessionBase, public std::enable_shared_from_this<Session<Socket>> {
 public:
  Session(Socket socket, Services& services, Dispatcher& dispatcher, LineParser& parser,
          std::uint64_t id, bool tcp, std::string peer, std::function<void(std::uint64_t)> on_close)
      : socket_(std::move(socket)),
        services_(services),
        dispatcher_(dispatcher),
        parser_(parser),
        timer_(socket_.get_executor()),
        id_(id),
        on_close_(std::move(on_close)) {
    client_ = std::make_shared<ClientSession>();
    client_->id = id;
    client_->peer = peer;
    client_->authenticated = !(tcp && !services.config.token.empty());
  }

  void start() {
    client_->connection = this->shared_from_this();
    last_activity_ = std::chrono::steady_clock::now();
    watch();
    read();
  }

  void send(std::string line) override {
    asio::dispatch(socket_.get_executor(), [self = this->shared_from_this(),
                                            line = std::move(line)]() mutable {
      if (self->closed_) return;
      const std::size_t waiting =
          self->queued_bytes_ - (self->writing_ ? self->batch_.size() : std::size_t{0});
      const std::size_t largest = std::max(self->largest_waiting_, line.size());
      if (waiting + line.size() - largest > kMaxQueuedOutputBytes) {
        self->services_.log->warn("connection {}: client is not reading; closing", self->id_);
        self->close();
        return;
      }
      self->largest_waiting_ = largest;
      self->queued_bytes_ += line.size();
      self->peak_queued_bytes_ = std::max(self->peak_queued_bytes_, self->queued_bytes_);
      self->last_activity_ = std::chrono::steady_clock::now();
      self->out_.push_back(std::move(line));
      if (!self->writing_) self->write();
    });
  }

  [[nodiscard]] std::uint64_t id() const override { return id_; }

  void close_after_reply() override { close_after_write_ = true; }

  void close() override {
    if (closed_) return;
    closed_ = true;
    asio::error_code ignored;
    timer_.cancel();
    socket_.shutdown(Socket::shutdown_both, ignored);
    socket_.close(ignored);
    on_close_(id_);
    // Megabytes of answers a slow reader never took: give them back to the system.
    if (peak_queued_bytes_ > (16u << 20)) malloc_trim(0);
  }

 private:
  [[nodiscard]] std::size_t line_limit() const {
    return client_->authenticated ? services_.config.limits.max_message_bytes
                                  : kUnauthenticatedLineBytes;
  }

  void read() {
    asio::async_read_until(socket_, asio::dynamic_buffer(input_, line_limit() + 1), '\n',
                           [self = this->shared_from_this()](asio::error_code ec, std::size_t n) {
                             self->on_read(ec, n);
                           });
  }

  // Closes a connection that has not authenticated within auth_timeout_s, or that has been
  // silent both ways for idle_timeout_s with nothing in progress: idle sockets must not hold
  // the connection slots for ever.
  void watch() {
    timer_.expires_after(std::chrono::milliseconds(500));
    timer_.async_wait([self = this->shared_from_this()](asio::error_code ec) {
      if (ec || self->closed_) return;
      const Limits& l = self->services_.config.limits;
      const double idle_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - self->last_activity_)
              .count();
      const double age_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - self->opened_).count();
      std::string why;
      if (!self->client_->authenticated && l.auth_timeout_s > 0 && age_s > l.auth_timeout_s)
        why = "no session.auth within " + std::to_string(static_cast<int>(l.auth_timeout_s)) +
              " s (auth_timeout_s)";
      else if (l.idle_timeout_s > 0 && idle_s > l.idle_timeout_s && self->client_->pending == 0 &&
               !self->parsing_ && !self->writing_)
        why = "idle for " + std::to_string(static_cast<int>(l.idle_timeout_s)) +
              " s (idle_timeout_s)";
      const double stalled_s = std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                                             self->last_write_progress_)
                                   .count();
      if (why.empty() && self->writing_ && l.idle_timeout_s > 0 && stalled_s > l.idle_timeout_s) {
        // The client takes no byte of its answer: nothing can be sent to say why.
        self->services_.log->warn(
            "connection {}: answer not read for {} s (idle_timeout_s); closing", self->id_,
            static_cast<int>(l.idle_timeout_s));
        self->close();
        return;
      }
      if (why.empty()) {
        self->watch();
        return;
      }
      self->services_.log->info("connection {}: closing: {}", self->id_, why);
      self->close_after_write_ = true;
      self->send(proto::to_line(
          proto::make_error(nullptr, ErrorCode::unauthorized, "closing the connection: " + why)));
    });
  }

  void on_read(asio::error_code ec, std::size_t n) {
    if (closed_) return;
    if (ec == asio::error::not_found) {  // the buffer filled up without a newline
      const std::size_t limit = line_limit();
      services_.log->warn("connection {}: message over {} bytes; closing", id_, limit);
      close_after_write_ = true;
      send(proto::to_line(
          proto::make_error(nullptr, ErrorCode::message_too_large,
                            "message exceeds " + std::to_string(limit) +
                                (client_->authenticated ? " bytes (max_message_bytes)"
                                                        : " bytes, the limit before session.auth") +
                                "; closing the connection")));
      return;
    }
    if (ec) {
      close();
      return;
    }
    // The line is taken out of the buffer without copying it (it may be tens of megabytes).
    std::string line, rest = input_.substr(n);
    input_.resize(n - 1);
    line.swap(input_);
    input_ = std::move(rest);
    last_activity_ = std::chrono::steady_clock::now();
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.size() >= kOffThreadLineBytes) {
      parse_elsewhere(std::move(line));
      return;
    }
    if (line.find_first_not_of(" \t") != std::string::npos) dispatcher_.handle(line, client_);
    read_on();
  }

  // Reads the next line unless the connection is closing or its answers are piling up.
  void read_on() {
    if (closed_) return;
    if (close_after_write_) {
      if (!writing_ && out_.empty()) close();
      return;
    }
    if (queued_bytes_ > kPauseReadingBytes) {
      reading_paused_ = true;  // the write handler reads on once the answers have drained
      return;
    }
    reading_paused_ = false;
    read();
  }

  // A long line: parsed and checked on the parser thread while this connection is not read,
  // then dispatched here, on the network thread, as any other request.
  void parse_elsewhere(std::string line) {
    parsing_ = true;
    parser_.submit([self = this->shared_from_this(), line = std::move(line)]() mutable {
      std::optional<PreparedRequest> request = self->dispatcher_.prepare(line, self->client_);
      line = std::string();  // the text goes as soon as it is parsed
      asio::post(self->socket_.get_executor(), [self, request = std::move(request)]() mutable {
        self->parsing_ = false;
        if (self->closed_) return;
        if (request) self->dispatcher_.dispatch(std::move(*request), self->client_);
        self->read_on();
      });
    });
  }

  void write() {
    // Coalesce everything queued into one write; a single answer is moved, not copied (a
    // descriptor matrix's answer is tens of megabytes).
    batch_.clear();
    if (out_.size() == 1) {
      batch_ = std::move(out_.front());
      out_.pop_front();
    }
    while (!out_.empty()) {
      batch_ += out_.front();
      out_.pop_front();
    }
    largest_waiting_ = 0;
    writing_ = true;
    last_write_progress_ = std::chrono::steady_clock::now();
    // Writes of at most 64 KiB each (asio's transfer_all), each one progress for watch().
    auto progress = [self = this->shared_from_this(), all = asio::transfer_all()](
                        const asio::error_code& ec, std::size_t n) mutable {
      self->last_write_progress_ = std::chrono::steady_clock::now();
      return all(ec, n);
    };
    asio::async_write(socket_, asio::buffer(batch_), progress,
                      [self = this->shared_from_this()](asio::error_code ec, std::size_t n) {
                        self->writing_ = false;
                        self->queued_bytes_ -= n;
                        if (ec) {
                          self->close();
                          return;
                        }
                        if (!self->out_.empty())
                          self->write();
                        else if (self->close_after_write_)
                          self->close();
                        if (self->reading_paused_ && !self->closed_ && !self->parsing_ &&
                            self->queued_bytes_ <= kPauseReadingBytes / 2) {
                          self->reading_paused_ = false;
                          self->read();
                        }
                      });
  }

  Socket socket_;
  Services& services_;
  Dispatcher& dispatcher_;
  LineParser& parser_;
  std::string input_;  // bytes read, up to and past the next newline
  asio::steady_timer timer_;
  std::chrono::steady_clock::time_point opened_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_activity_;
  std::chrono::steady_clock::time_point last_write_progress_;
  std::uint64_t id_;
  std::function<void(std::uint64_t)> on_close_;
  std::shared_ptr<ClientSession> client_;
  std::deque<std::string> out_;
  std::string batch_;
  std::size_t queued_bytes_ = 0, peak_queued_bytes_ = 0;
  std::size_t largest_waiting_ = 0;  // the longest line in out_ (not yet being written)
  bool writing_ = false, closed_ = false, close_after_write_ = false, reading_paused_ = false;
  bool parsing_ = false;  // a long line of this connection is with the LineParser
};

}  // namespace

struct Network::Impl {
  Services& services;
  Dispatcher& dispatcher;
  asio::io_context io{1};
  std::optional<asio::ip::tcp::acceptor> tcp;
  std::optional<asio::local::stream_protocol::acceptor> unix_acceptor;
  asio::signal_set signals{io, SIGINT, SIGTERM};
  std::map<std::uint64_t, std::weak_ptr<SessionBase>> sessions;
  std::set<std::uint64_t> unix_sessions;  // the Unix socket has max_connections slots of its own
  std::uint64_t next_id = 1;
  std::chrono::steady_clock::time_point last_accept_warning{};
  LineParser parser;  // after io: stopped (its thread joined) before io goes away

  Impl(Services& s, Dispatcher& d) : services(s), dispatcher(d) {}

  void on_close(std::uint64_t id) {
    unix_sessions.erase(id);
    if (sessions.erase(id)) {
      --services.connections;
      services.log->debug("connection {} closed", id);
    }
  }

  template <class Socket>
  void admit(Socket socket, bool is_tcp, const std::string& peer, const std::string& address) {
    const std::uint64_t id = next_id++;
    // Each transport has its own slots: strangers filling the TCP ones cannot lock out the
    // local users of the Unix socket.
    const std::size_t open = is_tcp ? sessions.size() - unix_sessions.size() : unix_sessions.size();
    if (open >= services.config.limits.max_connections) {
      services.log->warn("refusing connection from {}: {} {} connections open, the limit", peer,
                         open, is_tcp ? "TCP" : "Unix");
      const std::string line = proto::to_line(proto::make_error(
          nullptr, ErrorCode::limit_exceeded, "too many connections (max_connections); try later"));
      asio::error_code ignored;
      asio::write(socket, asio::buffer(line), ignored);
      socket.close(ignored);
      return;
    }
    ++services.connections;
    auto session = std::make_shared<Session<Socket>>(
        std::move(socket), services, dispatcher, parser, id, is_tcp, address,
        [this](std::uint64_t closed) { on_close(closed); });
    sessions[id] = session;
    if (!is_tcp) unix_sessions.insert(id);
    services.log->debug("connection {} from {}", id, peer);
    session->start();
  }

  void accept_tcp() {
    tcp->async_accept([this](asio::error_code ec, asio::ip::tcp::socket socket) {
      if (ec == asio::error::operation_aborted) return;
      if (ec) return accept_failed(ec, [this] { accept_tcp(); });
      asio::error_code ignored;
      socket.set_option(asio::ip::tcp::no_delay(true), ignored);
      const auto endpoint = socket.remote_endpoint(ignored);
      admit(std::move(socket), true,
            endpoint.address().to_string() + ":" + std::to_string(endpoint.port()),
            endpoint.address().to_string());
      accept_tcp();
    });
  }

  void accept_unix() {
    unix_acceptor->async_accept(
        [this](asio::error_code ec, asio::local::stream_protocol::socket socket) {
          if (ec == asio::error::operation_aborted) return;
          if (ec) return accept_failed(ec, [this] { accept_unix(); });
          admit(std::move(socket), false, "unix socket", "unix");
          accept_unix();
        });
  }

  // Out of file descriptors (or another accept error): the pending connection stays in the
  // backlog and would fail again at once, so wait a little before the next accept, and log
  // at most once a second instead of spinning a core.
  void accept_failed(const asio::error_code& ec, std::function<void()> again) {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_accept_warning > std::chrono::seconds(1)) {
      services.log->warn("accept failed: {} (retrying every 100 ms)", ec.message());
      last_accept_warning = now;
    }
    auto timer = std::make_shared<asio::steady_timer>(io, std::chrono::milliseconds(100));
    timer->async_wait([timer, again = std::move(again)](asio::error_code wait) {
      if (!wait) again();
    });
  }
};

Network::Network(Services& services, Dispatcher& dispatcher)
    : impl_(std::make_unique<Impl>(services, dispatcher)) {
  const ServerConfig& config = services.config;
  try {
    if (config.tcp) {
      const auto address = asio::ip::make_address(
          config.bind_address == "localhost" ? "127.0.0.1" : config.bind_address);
      asio::ip::tcp::endpoint endpoint(address, static_cast<unsigned short>(config.port));
      impl_->tcp.emplace(impl_->io);
      impl_->tcp->open(endpoint.protocol());
      impl_->tcp->set_option(asio::socket_base::reuse_address(true));
      impl_->tcp->bind(endpoint);
      impl_->tcp->listen(asio::socket_base::max_listen_connections);
      services.tcp_port = impl_->tcp->local_endpoint().port();
    }
    if (config.unix_socket != "none") {
      const std::string path =
          config.unix_socket.empty()
              ? (std::filesystem::path(config.data_dir) / "graspd.sock").string()
              : config.unix_socket;
      std::error_code fs_error;
      if (std::filesystem::is_socket(path, fs_error)) std::filesystem::remove(path, fs_error);
      // Created with mode 0600 (only the server's user; TCP with a token is the way to share).
      // The umask is process-wide: no other thread creates files during start-up.
      const mode_t previous = umask(0177);
      impl_->unix_acceptor.emplace(impl_->io, asio::local::stream_protocol::endpoint(path));
      umask(previous);
      services.unix_socket = path;
    }
  } catch (const std::system_error& e) {
    throw std::runtime_error(std::string("cannot listen: ") + e.what());
  }
  if (impl_->tcp) impl_->accept_tcp();
  if (impl_->unix_acceptor) impl_->accept_unix();
}

Network::~Network() = default;

void Network::run_until_signal(const std::function<void()>& drain) {
  std::thread drainer;
  impl_->signals.async_wait([this, &drain, &drainer](asio::error_code ec, int signal) {
    if (ec) return;
    impl_->services.log->info("signal {}: stopping", signal == SIGINT ? "SIGINT" : "SIGTERM");
    impl_->services.stopping = true;
    asio::error_code ignored;
    if (impl_->tcp) impl_->tcp->close(ignored);
    if (impl_->unix_acceptor) impl_->unix_acceptor->close(ignored);
    drainer = std::thread([this, &drain] {
      drain();
      asio::post(impl_->io, [this] { impl_->io.stop(); });
    });
  });
  impl_->io.run();
  if (drainer.joinable()) drainer.join();
}

void Network::shutdown() {
  impl_->io.restart();
  asio::post(impl_->io, [this] {
    for (auto& [id, weak] : std::map(impl_->sessions))
      if (auto session = weak.lock()) session->close();
  });
  impl_->io.run_for(std::chrono::seconds(2));
  // Releasing the signal set restores the default action, which would let a repeated SIGTERM
  // kill the process while it writes its last words: from here on, stop signals are ignored.
  asio::error_code ignored_ec;
  impl_->signals.clear(ignored_ec);
  std::signal(SIGINT, SIG_IGN);
  std::signal(SIGTERM, SIG_IGN);
  if (!impl_->services.unix_socket.empty()) {
    std::error_code ignored;
    std::filesystem::remove(impl_->services.unix_socket, ignored);
  }
}

}  // namespace graspd::server
