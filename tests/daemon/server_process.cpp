// server_process.cpp — see server_process.h.
#include "server_process.h"

#include <sqlite3.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace graspd::testing {

namespace fs = std::filesystem;

std::string make_temp_dir(const std::string& tag) {
  static int counter = 0;
  const fs::path dir =
      fs::temp_directory_path() /
      ("graspd-test-" + tag + "-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

ServerProcess::ServerProcess(std::string data_dir, std::vector<std::string> args)
    : data_dir_(std::move(data_dir)), log_path_(data_dir_ + ".log") {
  std::vector<std::string> argv = {GRASPD_BINARY, "serve", "--data-dir", data_dir_, "--port", "0"};
  argv.insert(argv.end(), args.begin(), args.end());
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    FILE* log = std::fopen(log_path_.c_str(), "a");
    if (log) {
      dup2(fileno(log), STDERR_FILENO);
      dup2(fileno(log), STDOUT_FILENO);
    }
    std::vector<char*> c_argv;
    for (std::string& a : argv) c_argv.push_back(a.data());
    c_argv.push_back(nullptr);
    execv(c_argv[0], c_argv.data());
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      throw std::runtime_error("graspd serve exited at start-up: " + log());
    }
    std::ifstream in(data_dir_ + "/server.json");
    const nlohmann::json info = nlohmann::json::parse(in, nullptr, false);
    if (!info.is_discarded() && info.value("pid", 0) == pid_) {
      endpoint_ = info["tcp"].is_string() ? info["tcp"].get<std::string>() : unix_endpoint();
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill_hard();
  throw std::runtime_error("graspd serve did not start within 60 s: " + log());
}

ServerProcess::~ServerProcess() {
  if (pid_ <= 0) return;
  kill(pid_, SIGTERM);
  for (int i = 0; i < 2000; ++i) {
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill_hard();
}

std::string ServerProcess::log() const {
  std::ifstream in(log_path_);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void ServerProcess::kill_hard() {
  if (pid_ <= 0) return;
  kill(pid_, SIGKILL);
  int status = 0;
  waitpid(pid_, &status, 0);
  pid_ = -1;
}

int ServerProcess::terminate() {
  if (pid_ <= 0) return -1;
  kill(pid_, SIGTERM);
  return wait_exit();
}

int ServerProcess::wait_exit() {
  if (pid_ <= 0) return -1;
  int status = 0;
  waitpid(pid_, &status, 0);
  pid_ = -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool ServerProcess::running() const {
  int status = 0;
  return pid_ > 0 && waitpid(pid_, &status, WNOHANG) == 0;
}

double test_time_scale() {
  const char* text = std::getenv("GRASPD_TEST_TIME_SCALE");
  const double scale = text ? std::atof(text) : 1.0;
  return scale >= 1.0 ? scale : 1.0;
}

nlohmann::json wait_for_job(client::RpcClient& c, const std::string& job) {
  const double limit_s = 120.0 * test_time_scale();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(limit_s);
  while (std::chrono::steady_clock::now() < deadline) {
    nlohmann::json s = c.call("job.status", {{"job", job}});
    if (s["state"] == "succeeded" || s["state"] == "failed" || s["state"] == "cancelled") return s;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  throw std::runtime_error("job " + job + " did not finish within " +
                           std::to_string(static_cast<int>(limit_s)) + " s");
}

nlohmann::json uninterrupted_sweep(
    const std::string& data_dir, const std::function<nlohmann::json(const std::string&)>& params) {
  ServerProcess server(data_dir, {"--workers", "2"});
  auto c = server.connect();
  const std::string can = c.call("object.submit", {{"type", "model"}, {"source", "can"}})["id"];
  const std::string job = c.call("sweep.start", params(can))["job"];
  const nlohmann::json status = wait_for_job(c, job);
  if (status["state"] != "succeeded")
    throw std::runtime_error("the reference sweep ended " + status.dump());
  return job_records(c, job);
}

long proc_status_kb(pid_t pid, const std::string& field) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind(field + ":", 0) == 0) return std::stol(line.substr(field.size() + 1));
  return -1;
}

nlohmann::json job_records(client::RpcClient& c, const std::string& job) {
  nlohmann::json records = nlohmann::json::array();
  for (nlohmann::json offset = 0; !offset.is_null();) {
    const nlohmann::json page =
        c.call("job.results", {{"job", job}, {"offset", offset}, {"limit", 1000}});
    for (const nlohmann::json& r : page["records"]) records.push_back(r);
    offset = page["next_offset"];
  }
  return records;
}

std::pair<int, std::string> run_command(const std::string& command) {
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return {-1, ""};
  std::string out;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0;) out.append(buffer, n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// PRAGMA integrity_check of a store, opened read-only: "ok" or what is wrong.
std::string integrity_check(const std::string& db_path) {
  sqlite3* db = nullptr;
  std::string verdict = "cannot open";
  if (sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_stmt* stmt = nullptr;
    if (sqlite3_prepare_v2(db, "PRAGMA integrity_check", -1, &stmt, nullptr) == SQLITE_OK &&
        sqlite3_step(stmt) == SQLITE_ROW)
      verdict = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
    sqlite3_finalize(stmt);
  }
  sqlite3_close(db);
  return verdict;
}

int execute_sql(const std::string& db_path, const std::string& sql) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK) {
    const std::string why = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw std::runtime_error("cannot open '" + db_path + "': " + why);
  }
  char* error = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &error);
  const int changed = sqlite3_changes(db);
  const std::string why = error ? error : "";
  sqlite3_free(error);
  sqlite3_close(db);
  if (rc != SQLITE_OK) throw std::runtime_error("'" + sql + "': " + why);
  return changed;
}

}  // namespace graspd::testing
