// database.h — the server's persistent store: one SQLite file (WAL mode) in the data directory
// holding objects (their submit specification, from which they are rebuilt), jobs and every
// finished attempt record. A record is committed the moment its attempt finishes, so a crash
// loses at most attempts that were still running.
//
// Thread safety: every method may be called from any thread (one connection, serialised by a
// mutex; each call is one short transaction). Throws std::runtime_error on SQLite failures.
#pragma once

#include <cstdint>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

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
  std::string state;
  std::string client_key;  // "" when none
  nlohmann::json params;
  std::int64_t total = -1;  // -1 until planned
  std::string error;
  double created_at = 0.0, started_at = 0.0, finished_at = 0.0;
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

 private:
  void exec(const char* sql);
  sqlite3* db_ = nullptr;
  std::mutex mutex_;
};

}  // namespace graspd::server
