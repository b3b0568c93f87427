// server_process.h — test helper: a real `graspd serve` child process on an ephemeral port and
// a temporary data directory, with its log captured, and clients connected to it.
#pragma once

#include <sys/types.h>

#include <functional>
#include <string>
#include <vector>

#include "clients/rpc/rpc_client.h"

namespace graspd::testing {

// A fresh directory under the system temp dir, unique per process and tag.
std::string make_temp_dir(const std::string& tag);

// $GRASPD_TEST_TIME_SCALE (at least 1; tests/fuzz/sanitize_all.sh sets it for the slower
// sanitized server): the factor on the tests' own waiting limits.
double test_time_scale();

class ServerProcess {
 public:
  // Starts `graspd serve --data-dir DIR --port 0 <args>` and waits (up to 60 s) until it has
  // written DIR/server.json. Throws std::runtime_error when it exits or times out.
  explicit ServerProcess(std::string data_dir, std::vector<std::string> args = {});
  ~ServerProcess();  // SIGTERM, then SIGKILL if it has not exited after 20 s
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  [[nodiscard]] const std::string& endpoint() const { return endpoint_; }  // HOST:PORT
  [[nodiscard]] std::string unix_endpoint() const { return "unix:" + data_dir_ + "/graspd.sock"; }
  [[nodiscard]] const std::string& data_dir() const { return data_dir_; }
  [[nodiscard]] pid_t pid() const { return pid_; }
  [[nodiscard]] std::string log() const;

  // `timeout_s` is stretched by test_time_scale() (a sanitized server answers slower).
  client::RpcClient connect(double timeout_s = 60.0) const {
    return client::RpcClient(endpoint_, timeout_s * test_time_scale());
  }

  void kill_hard();  // SIGKILL, waits for the process
  int terminate();   // SIGTERM, waits; returns the exit status (or -1 if killed by a signal)
  int wait_exit();   // waits without signalling (a signal was already sent); as terminate()
  [[nodiscard]] bool running() const;

 private:
  std::string data_dir_, log_path_, endpoint_;
  pid_t pid_ = -1;
};

// Polls job.status until the job has ended (at most 120 s × test_time_scale()); returns its
// final status.
nlohmann::json wait_for_job(client::RpcClient& c, const std::string& job);

// Every attempt record of a job, read page by page with job.results.
nlohmann::json job_records(client::RpcClient& c, const std::string& job);

// A sweep of the stock can, `params(can_id)`, on a fresh two-worker server in `data_dir`, run
// to the end: its records, the reference that interrupted runs are compared with.
nlohmann::json uninterrupted_sweep(const std::string& data_dir,
                                   const std::function<nlohmann::json(const std::string&)>& params);

// A kB field of /proc/PID/status ("VmRSS", "VmHWM"); -1 when absent.
long proc_status_kb(pid_t pid, const std::string& field);

// Runs a command line through the shell; returns (exit code, stdout).
std::pair<int, std::string> run_command(const std::string& command);

// PRAGMA integrity_check of the store at `db_path`, opened read-only: "ok" or what is wrong.
std::string integrity_check(const std::string& db_path);

// Runs `sql` on the store at `db_path` (no server may hold it); returns the rows it changed.
// Throws std::runtime_error with SQLite's message. For tests that stand in for another build's
// store.
int execute_sql(const std::string& db_path, const std::string& sql);

}  // namespace graspd::testing
