// database.h — the server's persistent store: one SQLite file (WAL mode) in the data directory
// holding objects (their submit specification, from which they are rebuilt), jobs and every
// finished attempt record. A record is committed the moment its attempt finishes, so a crash
// loses at most attempts that were still running.
//
// The write-ahead log is checkpointed every 256 pages and truncated to 1 MB afterwards, so it
// cannot take a small disk for itself. A write the disk refuses (full, read-only, I/O error)
// throws StorageError and leaves the store as it was before the call: each call is one
// transaction, rolled back whole.
//
// Thread safety: every method may be called from any thread (one connection, serialised by a
// mutex). Throws std::runtime_error on other SQLite failures.
#pragma once

#include <cstdint>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "server/daemon/job_state.h"

struct sqlite3;

namespace graspd::server {

struct StoredObjectRow {
  std::string id;
  nlohmann::json spec;  // the object.submit parameters
  double created_at = 0.0;
};

struct StoredJobRow {
  std::string id;
  std::string kind;
  JobState state = JobState::queued;
  std::string client_key;  // "" when none
  nlohmann::json params;
  std::int64_t total = -1;  // -1 until planned
  std::string error;
  double created_at = 0.0, started_at = 0.0, finished_at = 0.0;
};

// The disk refused a write: full (SQLITE_FULL), read-only, or an I/O error. Nothing of the
// failed call was stored.
struct StorageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Database {
 public:
  // Opens or creates `path` (the schema is created when missing).
  explicit Database(const std::string& path);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  // The largest id number used so far in "objects" or "jobs" (ids are "obj-N", "job-N").
  std::int64_t max_sequence(const std::string& table);

  void insert_object(const StoredObjectRow& row);
  void delete_object(const std::string& id);
  std::vector<StoredObjectRow> load_objects();

  void insert_job(const StoredJobRow& row);
  void update_job(const StoredJobRow& row);  // state, total, error, timestamps
  std::vector<StoredJobRow> load_jobs();

  // Idempotent: a record already stored for (job, index) is kept.
  void insert_attempt(const std::string& job, std::int64_t index, const std::string& record_json);
  std::vector<std::int64_t> attempt_indices(const std::string& job);
  // Records with index in [offset, offset + limit), in index order: (index, record JSON).
  std::vector<std::pair<std::int64_t, std::string>> attempts(const std::string& job,
                                                             std::int64_t offset,
                                                             std::int64_t limit);

  // Moves the write-ahead log into the database file and truncates it (frees the disk space
  // the log held). False when SQLite could not finish it (the disk is still full, or a reader
  // holds an old snapshot); harmless either way.
  bool checkpoint();

 private:
  void exec(const char* sql);
  sqlite3* db_ = nullptr;
  std::mutex mutex_;
};

}  // namespace graspd::server
