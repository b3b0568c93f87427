// config.h — everything `graspd serve` can be told: where to listen, where to keep its data,
// how many workers, and the limits it enforces (each reported by server.info).
//
// Values come from flags, then GRASPD_* environment variables, then an optional config file
// (the first source that sets a value wins; see commands/serve.cpp). Plain data.
#pragma once

#include <cstdint>
#include <string>

namespace graspd::server {

struct Limits {
  std::size_t max_message_bytes = 64u << 20;  // one request line
  std::size_t max_points_per_cloud = 2'000'000;
  std::size_t max_objects = 1000;
  std::size_t max_connections = 256;  // per transport: TCP and the Unix socket each
  double auth_timeout_s = 10.0;       // a TCP connection must authenticate within this (0: no)
  double idle_timeout_s = 600.0;      // nothing in or out and nothing in progress (0: never)
  std::size_t max_queued_jobs = 64;   // queued + running
  std::size_t max_pending_per_connection = 16;     // requests waiting for a worker
  std::size_t max_descriptor_queries = 1'000'000;  // per descriptor.compute
  // A sweep's planned size, checked at sweep.start before anything is planned: a plan costs
  // about 160 bytes per attempt and up to 0.5 MB per pose (its sensed cloud).
  std::size_t max_attempts_per_job = 500'000;
  std::size_t max_poses_per_job = 256;
};

struct ServerConfig {
  std::string bind_address = "127.0.0.1";
  int port = 7350;  // 0: pick a free one (logged and written to server.json)
  bool tcp = true;
  std::string unix_socket;  // "" → DATA_DIR/graspd.sock; "none" disables it
  std::string data_dir;     // required: the store, the cache and client-visible files
  std::string objects_dir;  // stock models (drill, hammer, can, table)
  std::string token;        // required when bind_address is not loopback
  int workers = 0;          // 0: one per core
  int worker_nice = 19;     // added to the workers' nice value: the network thread goes first
  std::string log_level = "info";
  std::string log_file;  // "" → stderr only
  // What the process's start did about malloc's huge pages (commands/malloc_huge_pages.h),
  // logged at start-up; empty: nothing to say.
  std::string malloc_note;
  Limits limits;
};

// Throws std::invalid_argument naming the offending setting.
void validate(const ServerConfig& config);

bool is_loopback_address(const std::string& address);

}  // namespace graspd::server
