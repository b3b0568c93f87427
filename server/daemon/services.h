// services.h — what request handlers work with: the configuration, the object store, the job
// manager, the worker pool and live counters. Owned by Server (server.h); handlers get a
// reference. The counters are atomics; everything else is thread-safe on its own.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <thread>

#include "server/daemon/auth_throttle.h"
#include "server/daemon/config.h"
#include "server/daemon/job_manager.h"
#include "server/daemon/object_registry.h"
#include "server/daemon/task_pool.h"

namespace spdlog {
class logger;
}

namespace graspd::server {

struct Services {
  Services(const ServerConfig& c, ObjectRegistry& o, JobManager& j, TaskPool& p,
           std::shared_ptr<spdlog::logger> l)
      : config(c), objects(o), jobs(j), pool(p), log(std::move(l)) {}

  const ServerConfig& config;
  ObjectRegistry& objects;
  JobManager& jobs;
  TaskPool& pool;
  std::shared_ptr<spdlog::logger> log;
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
  std::atomic<std::size_t> connections{0};
  std::atomic<std::size_t> pending_requests{0};  // waiting for or running on a worker
  std::atomic<bool> stopping{false};
  std::atomic<int> tcp_port{0};  // the bound port (after --port 0)
  std::string unix_socket;       // "" when disabled
  AuthThrottle auth_throttle;
  // Read once: std::thread::hardware_concurrency() opens a /sys file on every call.
  unsigned cores = std::max(1u, std::thread::hardware_concurrency());
};

}  // namespace graspd::server
