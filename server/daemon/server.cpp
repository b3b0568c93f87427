// server.cpp — start-up, serving and clean shutdown of the daemon (see server.h).
#include "server/daemon/server.h"

#include <fcntl.h>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <filesystem>
#include <thread>

#include "core/common/confined_dir.h"
#include "server/daemon/benchmark_job.h"
#include "server/daemon/dispatcher.h"
#include "server/daemon/experiment_job.h"
#include "server/daemon/network.h"
#include "server/daemon/service_error.h"
#include "server/daemon/stored_models.h"
#include "server/daemon/sweep_job.h"

namespace graspd::server {
namespace {

namespace fs = std::filesystem;

std::shared_ptr<spdlog::logger> make_logger(const ServerConfig& config) {
  std::vector<spdlog::sink_ptr> sinks{std::make_shared<spdlog::sinks::stderr_color_sink_mt>()};
  if (!config.log_file.empty())
    sinks.push_back(std::make_shared<spdlog::sinks::basic_file_sink_mt>(config.log_file));
  auto log = std::make_shared<spdlog::logger>("graspd", sinks.begin(), sinks.end());
  log->set_pattern("%Y-%m-%d %H:%M:%S.%e %^%l%$ %v");
  log->set_level(spdlog::level::from_str(config.log_level));
  log->flush_on(spdlog::level::info);
  return log;
}

// Written atomically so that clients and tests never read half a file; throws when the disk
// refuses it (a full disk must not leave an empty server.json behind).
void write_server_json(const fs::path& data_dir, const Services& s) {
  const nlohmann::json info = {
      {"pid", static_cast<std::int64_t>(getpid())},
      {"tcp", s.config.tcp
                  ? nlohmann::json(s.config.bind_address + ":" + std::to_string(s.tcp_port.load()))
                  : nlohmann::json(nullptr)},
      {"unix", s.unix_socket.empty() ? nlohmann::json(nullptr) : nlohmann::json(s.unix_socket)},
      {"version", GRASPD_VERSION}};
  try {
    ConfinedDir::open_root(data_dir, data_dir.string())
        .write_file("server.json", info.dump(2) + "\n");
  } catch (const ConfinedFileError& e) {
    throw std::runtime_error(
        std::string("cannot write server.json: ") + e.what() +
        (e.kind() == ConfinedFileError::Kind::storage ? " (is the disk full?)" : ""));
  }
}

// The names the server keeps in its data directory must not be links: it would write through
// them (the store's files are opened by name, the folders are its own). A plant is refused at
// start, naming it; later ones are never followed (confined_dir.h opens everything else).
void refuse_links_in(const fs::path& data_dir) {
  for (const char* name : {"graspd.db", "graspd.db-wal", "graspd.db-shm", "graspd.db-journal",
                           "graspd.lock", "graspd.sock", "server.json", "cache", "reports"}) {
    std::error_code ec;
    if (fs::is_symlink(fs::symlink_status(data_dir / name, ec)))
      throw std::runtime_error((data_dir / name).string() +
                               " is a symlink: graspd does not follow links in its data "
                               "directory; remove it");
  }
}

// One server per data directory: a second one would resume the same jobs and take over the
// socket. The lock (flock) is released by the kernel when the process ends, even by kill -9.
class DataDirLock {
 public:
  explicit DataDirLock(const fs::path& data_dir) {
    const std::string path = (data_dir / "graspd.lock").string();
    fd_ = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0600);
    if (fd_ < 0) throw std::runtime_error("cannot open " + path + ": " + std::strerror(errno));
    if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      char pid[32] = {};
      const ssize_t n = pread(fd_, pid, sizeof(pid) - 1, 0);
      close(fd_);
      throw std::runtime_error("the data directory " + data_dir.string() +
                               " is in use by another graspd" +
                               (n > 0 ? std::string(" (pid ") + pid + ")" : std::string()));
    }
    // The pid is only a hint for the message above; the lock holds either way.
    const std::string text = std::to_string(getpid());
    const bool written = ftruncate(fd_, 0) == 0 && pwrite(fd_, text.data(), text.size(), 0) ==
                                                       static_cast<ssize_t>(text.size());
    (void)written;
  }
  ~DataDirLock() { close(fd_); }
  DataDirLock(const DataDirLock&) = delete;
  DataDirLock& operator=(const DataDirLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace

int run_server(ServerConfig config) {
  validate(config);
  // The store, server.json, the log and output files are the server user's alone.
  umask(0077);
  fs::create_directories(config.data_dir);
  const fs::path data_dir = fs::canonical(config.data_dir);
  config.data_dir = data_dir.string();
  refuse_links_in(data_dir);
  fs::create_directories(data_dir / "cache");
  const DataDirLock lock(data_dir);
  const auto log = make_logger(config);
  const int workers = config.workers > 0
                          ? config.workers
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));

  Database database((data_dir / "graspd.db").string());
  TaskPool pool(workers, config.worker_nice);
  ObjectBuildContext context{data_dir, config.objects_dir, (data_dir / "cache").string(),
                             config.limits.max_points_per_cloud};
  ObjectRegistry objects(database, context, config.limits.max_objects);
  // A benchmark's task reads a stored model through the services, which need the job manager:
  // set just below, before any job is created or restored.
  Services* served = nullptr;
  JobManager jobs(
      database, pool,
      [&objects, &pool, &served, limits = config.limits](
          JobKind kind, const nlohmann::json& params) -> std::unique_ptr<JobWork> {
        switch (kind) {
          case JobKind::sweep:
            return make_sweep_job(params, objects, pool, limits);
          case JobKind::experiment:
            return make_experiment_job(params, objects, pool, limits);
          case JobKind::benchmark:
            return make_benchmark_job(params, objects, pool, [&served](const std::string& id) {
              return stored_model(*served, id);
            });
        }
        return nullptr;
      },
      config.limits.max_queued_jobs);
  Services services{config, objects, jobs, pool, log};
  served = &services;

  jobs.set_event_log([log](const std::string& line) { log->info("{}", line); });
  for (const std::string& failure : objects.restore())
    log->warn("object not restored: {}", failure);
  if (objects.size() > 0) log->info("restored {} objects", objects.size());
  for (const std::string& line : jobs.restore()) log->info("{}", line);

  Dispatcher dispatcher(services);
  Network network(services, dispatcher);
  try {
    write_server_json(data_dir, services);
  } catch (const std::exception&) {
    // Running tasks report to the job manager: stop them before it goes away.
    jobs.stop();
    pool.stop();
    network.shutdown();  // removes the socket: nothing is left behind
    throw;
  }
  log->info(
      "graspd {} serving {} with {} workers; data in {}", GRASPD_VERSION,
      (config.tcp ? "tcp " + config.bind_address + ":" + std::to_string(services.tcp_port.load())
                  : std::string()) +
          (services.unix_socket.empty() ? "" : " unix " + services.unix_socket),
      workers, config.data_dir);
  if (!config.malloc_note.empty()) log->info("malloc huge pages: {}", config.malloc_note);
  network.run_until_signal([&] {
    jobs.stop();
    log->info("waiting for running tasks to finish");
    pool.stop();
  });
  network.shutdown();
  std::error_code ignored;
  fs::remove(data_dir / "server.json", ignored);
  log->info("stopped cleanly");
  return 0;
}

}  // namespace graspd::server
