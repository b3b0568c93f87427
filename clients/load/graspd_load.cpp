// graspd-load — a load generator for graspd: N concurrent connections, each sending requests
// back to back for a bounded time and/or request count, drawn from a weighted mix of methods.
// Like redis-benchmark, one thread (or --threads) multiplexes all connections. Prints throughput,
// latency percentiles (p50/p95/p99/max) per method and overall, and the error count; exits 1 when
// any request failed (so tests can assert zero errors).
//
// Methods in the mix: server.info, server.health, job.status (of --job, or of the newest job),
// object.list, descriptor.compute (needs --cloud: a cloud object id, 8 points per request),
// sweep.start (needs --object: a mesh object id; a 1-point, 1-angle sweep under one of 8
// client keys, so the load creates at most 8 jobs and then gets them back, created: false).
#include <fcntl.h>
#include <sys/epoll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <random>
#include <sstream>
#include <thread>

#include "clients/rpc/rpc_client.h"
#include "proto/jsonrpc.h"

namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

struct MixEntry {
  std::string method;
  double weight;
};

std::vector<MixEntry> parse_mix(const std::string& text) {
  std::vector<MixEntry> mix;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    const auto eq = item.find('=');
    MixEntry e{item.substr(0, eq), eq == std::string::npos ? 1.0 : std::stod(item.substr(eq + 1))};
    if (e.weight <= 0) throw std::invalid_argument("mix weights must be positive: " + item);
    mix.push_back(e);
  }
  if (mix.empty()) throw std::invalid_argument("--mix is empty");
  return mix;
}

double percentile(std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  const auto i = static_cast<std::size_t>(q * static_cast<double>(sorted.size() - 1) + 0.5);
  return sorted[std::min(i, sorted.size() - 1)];
}

// Many connections on one thread (like redis-benchmark): each sends a request, waits for its
// response, records the latency and sends the next.
class LoadLoop {
 public:
  std::vector<std::vector<double>> latencies_ms;
  std::size_t errors = 0;
  std::string first_error;

  LoadLoop(std::size_t methods, std::uint64_t seed, double weight_sum,
           const std::vector<MixEntry>& mix)
      : latencies_ms(methods),
        rng_(seed),
        pick_(0.0, weight_sum),
        mix_(mix),
        epoll_(epoll_create1(EPOLL_CLOEXEC)) {}
  ~LoadLoop() {
    for (const Conn& c : conns_) close(c.fd);
    close(epoll_);
  }

  void add(const std::string& endpoint, const std::string& token) {
    Conn c;
    c.fd = graspd::client::connect_endpoint(endpoint);
    conns_.push_back(c);
    if (!token.empty()) {
      const std::string auth = graspd::proto::to_line(
          graspd::proto::make_request(0, "session.auth", {{"token", token}}));
      write_all(c.fd, auth);
      const std::string reply = read_line_blocking(conns_.back());
      if (reply.find("\"error\"") != std::string::npos)
        throw std::runtime_error("session.auth refused: " + reply);
    }
    fcntl(c.fd, F_SETFL, fcntl(c.fd, F_GETFL) | O_NONBLOCK);
    epoll_event ev{};
    ev.events = EPOLLIN;
    ev.data.u64 = conns_.size() - 1;
    epoll_ctl(epoll_, EPOLL_CTL_ADD, c.fd, &ev);
  }

  // lines[method]: the request lines of that method (one is drawn per request).
  void run(const std::vector<std::vector<std::string>>& lines, Clock::time_point deadline,
           std::int64_t max_requests, std::atomic<std::int64_t>& issued) {
    std::size_t active = 0;
    auto send_next = [&](Conn& c) {
      if (Clock::now() >= deadline || (max_requests > 0 && issued.fetch_add(1) >= max_requests))
        return false;
      c.method = choose();
      c.sent = Clock::now();
      const auto& variants = lines[c.method];
      write_all(c.fd, variants[variants.size() == 1 ? 0 : rng_() % variants.size()]);
      return true;
    };
    for (Conn& c : conns_) active += send_next(c);
    std::vector<epoll_event> events(64);
    char chunk[65536];
    while (active > 0) {
      const int n = epoll_wait(epoll_, events.data(), static_cast<int>(events.size()), 1000);
      if (n < 0 && errno != EINTR)
        throw std::runtime_error(std::string("epoll: ") + std::strerror(errno));
      for (int i = 0; i < n; ++i) {
        Conn& c = conns_[events[static_cast<std::size_t>(i)].data.u64];
        const ssize_t got = recv(c.fd, chunk, sizeof(chunk), 0);
        if (got < 0 && (errno == EAGAIN || errno == EINTR)) continue;
        if (got <= 0) throw std::runtime_error("the server closed a connection");
        c.in.append(chunk, static_cast<std::size_t>(got));
        for (std::size_t end; (end = c.in.find('\n')) != std::string::npos;) {
          // graspd writes object keys in sorted order: an error response starts with "error".
          if (c.in.compare(0, 9, "{\"error\":") == 0) {
            if (errors++ == 0) first_error = mix_[c.method].method + ": " + c.in.substr(0, end);
          } else {
            latencies_ms[c.method].push_back(
                std::chrono::duration<double, std::milli>(Clock::now() - c.sent).count());
          }
          c.in.erase(0, end + 1);
          if (!send_next(c)) --active;
        }
      }
    }
  }

 private:
  struct Conn {
    int fd = -1;
    std::string in;
    std::size_t method = 0;
    Clock::time_point sent;
  };

  std::size_t choose() {
    double r = pick_(rng_);
    std::size_t m = 0;
    while (m + 1 < mix_.size() && r >= mix_[m].weight) r -= mix_[m++].weight;
    return m;
  }

  static void write_all(int fd, const std::string& data) {
    std::size_t sent = 0;
    while (sent < data.size()) {
      const ssize_t n = ::send(fd, data.data() + sent, data.size() - sent, MSG_NOSIGNAL);
      if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
      if (n <= 0) throw std::runtime_error(std::string("send: ") + std::strerror(errno));
      sent += static_cast<std::size_t>(n);
    }
  }

  static std::string read_line_blocking(Conn& c) {
    char chunk[4096];
    for (;;) {
      if (const auto end = c.in.find('\n'); end != std::string::npos) {
        std::string line = c.in.substr(0, end);
        c.in.erase(0, end + 1);
        return line;
      }
      const ssize_t n = recv(c.fd, chunk, sizeof(chunk), 0);
      if (n <= 0) throw std::runtime_error("the server closed the connection");
      c.in.append(chunk, static_cast<std::size_t>(n));
    }
  }

  std::vector<Conn> conns_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> pick_;
  const std::vector<MixEntry>& mix_;
  int epoll_;
};

// The run's figures: per method and over all, requests, rate and latency percentiles.
json summarize(const std::vector<MixEntry>& mix, std::vector<std::vector<double>>& latencies_ms,
               int connections, double elapsed, std::size_t errors,
               const std::string& first_error) {
  json summary = {{"connections", connections},
                  {"seconds", elapsed},
                  {"errors", errors},
                  {"methods", json::object()}};
  std::vector<double> all;
  for (std::size_t m = 0; m < mix.size(); ++m) {
    std::vector<double>& v = latencies_ms[m];
    std::sort(v.begin(), v.end());
    all.insert(all.end(), v.begin(), v.end());
    summary["methods"][mix[m].method] = {
        {"requests", v.size()},          {"per_second", static_cast<double>(v.size()) / elapsed},
        {"p50_ms", percentile(v, 0.50)}, {"p95_ms", percentile(v, 0.95)},
        {"p99_ms", percentile(v, 0.99)}, {"max_ms", v.empty() ? 0.0 : v.back()}};
  }
  std::sort(all.begin(), all.end());
  summary["requests"] = all.size();
  summary["per_second"] = static_cast<double>(all.size()) / elapsed;
  summary["p50_ms"] = percentile(all, 0.50);
  summary["p95_ms"] = percentile(all, 0.95);
  summary["p99_ms"] = percentile(all, 0.99);
  if (!first_error.empty()) summary["first_error"] = first_error;
  return summary;
}

void print_summary(const json& summary) {
  std::printf("%zu requests in %.2f s over %d connections: %.0f requests/s, %zu errors\n",
              summary["requests"].get<std::size_t>(), summary["seconds"].get<double>(),
              summary["connections"].get<int>(), summary["per_second"].get<double>(),
              summary["errors"].get<std::size_t>());
  std::printf("%-20s %9s %10s %8s %8s %8s %8s\n", "method", "requests", "per_s", "p50_ms", "p95_ms",
              "p99_ms", "max_ms");
  for (const auto& [method, m] : summary["methods"].items())
    std::printf("%-20s %9zu %10.0f %8.3f %8.3f %8.3f %8.3f\n", method.c_str(),
                m["requests"].get<std::size_t>(), m["per_second"].get<double>(),
                m["p50_ms"].get<double>(), m["p95_ms"].get<double>(), m["p99_ms"].get<double>(),
                m["max_ms"].get<double>());
  if (summary.contains("first_error"))
    std::printf("first error: %s\n", summary["first_error"].get<std::string>().c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"graspd-load — concurrent request load against a graspd server"};
  std::string connect = "127.0.0.1:7350", data_dir, mix_text = "server.info", job, cloud, token,
              object;
  int connections = 32, threads = 1;
  double duration_s = 5.0;
  std::int64_t max_requests = 0;
  bool json_output = false;
  app.add_option("--connect", connect, "HOST:PORT or unix:PATH");
  app.add_option("--data-dir", data_dir, "find the server through DIR/server.json");
  app.add_option("-c,--connections", connections, "concurrent connections")
      ->check(CLI::Range(1, 4096));
  app.add_option("-t,--threads", threads,
                 "client threads, each an event loop over its share of connections")
      ->check(CLI::Range(1, 64));
  app.add_option("-d,--duration", duration_s, "seconds to run (0: until --requests)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("-n,--requests", max_requests,
                 "stop after this many requests in all (0: no limit)");
  app.add_option("--mix", mix_text, "METHOD=WEIGHT,… e.g. server.info=9,job.status=1");
  app.add_option("--job", job, "job id for job.status (default: the newest job)");
  app.add_option("--cloud", cloud, "cloud object id for descriptor.compute");
  app.add_option("--object", object, "mesh object id for sweep.start");
  app.add_option("--token", token, "access token")->envname("GRASPD_TOKEN");
  app.add_flag("--json", json_output, "print the summary as JSON");
  app.set_version_flag("--version", std::string("graspd-load ") + GRASPD_VERSION);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // usage errors exit 2, as in graspd and graspctl
  }
  if (duration_s == 0 && max_requests == 0) {
    std::fprintf(stderr, "graspd-load: give --duration or --requests (a bound)\n");
    return 2;
  }

  threads = std::min(threads, connections);
  std::vector<MixEntry> mix;
  try {
    mix = parse_mix(mix_text);
    if (!data_dir.empty()) connect = graspd::client::endpoint_from_data_dir(data_dir);
    graspd::client::RpcClient probe(connect, 10.0);
    if (!token.empty()) probe.call("session.auth", {{"token", token}});
    for (const MixEntry& e : mix) {
      if (e.method == "job.status" && job.empty()) {
        const json jobs = probe.call("job.list")["jobs"];
        if (jobs.empty())
          throw std::runtime_error("job.status in the mix needs a job: start one or give --job");
        job = jobs.back()["job"];
      }
      if (e.method == "descriptor.compute" && cloud.empty())
        throw std::runtime_error("descriptor.compute in the mix needs --cloud OBJECT");
      if (e.method == "sweep.start" && object.empty())
        throw std::runtime_error("sweep.start in the mix needs --object OBJECT");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "graspd-load: %s\n", e.what());
    return 3;
  }
  auto params_for = [&](const std::string& method, int variant) -> json {
    if (method == "job.status") return {{"job", job}};
    if (method == "sweep.start")
      return {{"objects", {{{"object", object}, {"points_per_pose", 1}}}},
              {"angles_deg", {0}},
              {"client_key", "graspd-load-" + std::to_string(variant)}};
    if (method == "descriptor.compute")
      return {{"object", cloud}, {"points", {0, 1, 2, 3, 4, 5, 6, 7}}};
    return json::object();
  };
  double weight_sum = 0;
  for (const MixEntry& e : mix) weight_sum += e.weight;

  std::atomic<std::int64_t> issued{0};
  std::mutex merge;
  std::vector<std::vector<double>> latencies_ms(mix.size());
  std::size_t errors = 0;
  std::string first_error;
  const auto start = Clock::now();
  const auto deadline =
      start + std::chrono::duration_cast<Clock::duration>(
                  std::chrono::duration<double>(duration_s > 0 ? duration_s : 1e6));
  // One request line per method, prepared once: a connection has one request in flight, so a
  // fixed id is enough.
  std::vector<std::vector<std::string>> request_lines;
  for (const MixEntry& e : mix) {
    request_lines.emplace_back();
    for (int v = 0; v < (e.method == "sweep.start" ? 8 : 1); ++v)
      request_lines.back().push_back(graspd::proto::to_line(
          graspd::proto::make_request(1, e.method, params_for(e.method, v))));
  }

  std::vector<std::thread> workers;
  for (int t = 0; t < threads; ++t)
    workers.emplace_back([&, t] {
      LoadLoop loop(mix.size(), static_cast<std::uint64_t>(t) + 1, weight_sum, mix);
      std::string error;
      try {
        for (int c = t; c < connections; c += threads) loop.add(connect, token);
        loop.run(request_lines, deadline, max_requests, issued);
      } catch (const std::exception& e) {
        error = std::string("connection: ") + e.what();
      }
      std::lock_guard lock(merge);
      for (std::size_t m = 0; m < mix.size(); ++m)
        latencies_ms[m].insert(latencies_ms[m].end(), loop.latencies_ms[m].begin(),
                               loop.latencies_ms[m].end());
      errors += loop.errors + (error.empty() ? 0 : 1);
      if (first_error.empty()) first_error = !error.empty() ? error : loop.first_error;
    });
  for (std::thread& w : workers) w.join();
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();

  const json summary = summarize(mix, latencies_ms, connections, elapsed, errors, first_error);
  if (json_output)
    std::printf("%s\n", summary.dump(2).c_str());
  else
    print_summary(summary);
  return errors == 0 ? 0 : 1;
}
