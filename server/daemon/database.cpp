// database.cpp — SQLite persistence for objects, jobs and attempt records (see database.h).
#include "server/daemon/database.h"

#include "server/daemon/ids.h"

#include <sqlite3.h>

#include <stdexcept>

namespace graspd::server {
namespace {

// SQLite's verdict on a failed call as the exception callers act on: the disk refusing a write
// is StorageError (the server pauses and retries); anything else is a plain runtime_error.
[[noreturn]] void throw_failure(sqlite3* db, const std::string& message) {
  switch (sqlite3_errcode(db) & 0xff) {
    case SQLITE_FULL:
    case SQLITE_IOERR:
    case SQLITE_READONLY:
    case SQLITE_CANTOPEN:
      throw StorageError(message);
    default:
      throw std::runtime_error(message);
  }
}

// A prepared statement that finalises itself; bind() takes 1-based positions.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK) fail("prepare");
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int i, const std::string& text) {
    sqlite3_bind_text(stmt_, i, text.data(), static_cast<int>(text.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Statement& bind(int i, std::int64_t v) {
    sqlite3_bind_int64(stmt_, i, v);
    return *this;
  }
  Statement& bind(int i, double v) {
    sqlite3_bind_double(stmt_, i, v);
    return *this;
  }
  // true while rows come; false when done.
  bool step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    fail("step");
  }
  void run() {
    while (step()) {
    }
  }
  std::string text(int col) const {
    const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, col));
    return p ? std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, col))) : "";
  }
  std::int64_t integer(int col) const { return sqlite3_column_int64(stmt_, col); }
  double real(int col) const { return sqlite3_column_double(stmt_, col); }

 private:
  [[noreturn]] void fail(const char* what) const {
    throw_failure(db_, std::string("database ") + what + ": " + sqlite3_errmsg(db_));
  }
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

}  // namespace

Database::Database(const std::string& path) {
  if (sqlite3_open_v2(
          path.c_str(), &db_,
          SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX | SQLITE_OPEN_NOFOLLOW,
          nullptr) != SQLITE_OK) {
    const std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    throw std::runtime_error("cannot open database '" + path + "': " + message);
  }
  sqlite3_busy_timeout(db_, 5000);
  // WAL with synchronous=NORMAL: a committed record survives a process crash (kill -9); only
  // a power loss can take the last transactions.
  exec("PRAGMA journal_mode=WAL");
  exec("PRAGMA synchronous=NORMAL");
  exec("PRAGMA foreign_keys=ON");
  // SQLite's default lets the log grow to 1000 pages (~4 MB) and never shrinks it: on a small
  // disk the log alone filled it after ~116 attempts.
  exec("PRAGMA wal_autocheckpoint=256");
  exec("PRAGMA journal_size_limit=1048576");
  exec(R"(CREATE TABLE IF NOT EXISTS objects (
            id TEXT PRIMARY KEY, seq INTEGER NOT NULL, spec TEXT NOT NULL, created_at REAL NOT NULL);
          CREATE TABLE IF NOT EXISTS jobs (
            id TEXT PRIMARY KEY, seq INTEGER NOT NULL, kind TEXT NOT NULL, state TEXT NOT NULL,
            client_key TEXT, params TEXT NOT NULL, total INTEGER NOT NULL, error TEXT NOT NULL,
            created_at REAL NOT NULL, started_at REAL NOT NULL, finished_at REAL NOT NULL);
          CREATE UNIQUE INDEX IF NOT EXISTS jobs_client_key ON jobs(client_key)
            WHERE client_key IS NOT NULL;
          CREATE TABLE IF NOT EXISTS attempts (
            job_id TEXT NOT NULL REFERENCES jobs(id), idx INTEGER NOT NULL, record TEXT NOT NULL,
            PRIMARY KEY (job_id, idx)) WITHOUT ROWID;
          -- The highest id number ever given, so that deleting the newest object cannot make
          -- its id come back after a restart (a client_key retry would then name another
          -- object). Kept by a trigger: atomic with the insert.
          CREATE TABLE IF NOT EXISTS high_water (name TEXT PRIMARY KEY, seq INTEGER NOT NULL);
          CREATE TRIGGER IF NOT EXISTS objects_high_water AFTER INSERT ON objects BEGIN
            INSERT INTO high_water (name, seq) VALUES ('objects', NEW.seq)
              ON CONFLICT (name) DO UPDATE SET seq = MAX(seq, excluded.seq);
          END;)");
}

Database::~Database() {
  sqlite3_close(db_);
}

void Database::exec(const char* sql) {
  char* error = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &error) != SQLITE_OK) {
    const std::string message = error ? error : "unknown error";
    sqlite3_free(error);
    throw_failure(db_, std::string("database: ") + message);
  }
}

std::int64_t Database::max_sequence(const std::string& table) {
  std::lock_guard lock(mutex_);
  const std::string sql = "SELECT MAX(COALESCE((SELECT MAX(seq) FROM " + table +
                          "), 0), COALESCE((SELECT seq FROM high_water WHERE name = '" + table +
                          "'), 0))";
  Statement s(db_, sql.c_str());
  return s.step() ? s.integer(0) : 0;
}

void Database::insert_object(const StoredObjectRow& row) {
  std::lock_guard lock(mutex_);
  Statement(db_, "INSERT INTO objects (id, seq, spec, created_at) VALUES (?, ?, ?, ?)")
      .bind(1, row.id)
      .bind(2, id_number(row.id, "obj-"))
      .bind(3, row.spec.dump())
      .bind(4, row.created_at)
      .run();
}

void Database::delete_object(const std::string& id) {
  std::lock_guard lock(mutex_);
  Statement(db_, "DELETE FROM objects WHERE id = ?").bind(1, id).run();
}

std::vector<StoredObjectRow> Database::load_objects() {
  std::lock_guard lock(mutex_);
  Statement s(db_, "SELECT id, spec, created_at FROM objects ORDER BY seq");
  std::vector<StoredObjectRow> rows;
  while (s.step()) rows.push_back({s.text(0), nlohmann::json::parse(s.text(1)), s.real(2)});
  return rows;
}

void Database::insert_job(const StoredJobRow& row) {
  std::lock_guard lock(mutex_);
  Statement s(db_,
              "INSERT INTO jobs (id, seq, kind, state, client_key, params, total, error, "
              "created_at, started_at, finished_at) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  s.bind(1, row.id)
      .bind(2, id_number(row.id, "job-"))
      .bind(3, row.kind)
      .bind(4, to_string(row.state));
  if (!row.client_key.empty()) s.bind(5, row.client_key);  // unbound stays NULL
  s.bind(6, row.params.dump()).bind(7, row.total).bind(8, row.error);
  s.bind(9, row.created_at).bind(10, row.started_at).bind(11, row.finished_at).run();
}

void Database::update_job(const StoredJobRow& row) {
  std::lock_guard lock(mutex_);
  Statement(db_,
            "UPDATE jobs SET state = ?, total = ?, error = ?, started_at = ?, finished_at = ? "
            "WHERE id = ?")
      .bind(1, to_string(row.state))
      .bind(2, row.total)
      .bind(3, row.error)
      .bind(4, row.started_at)
      .bind(5, row.finished_at)
      .bind(6, row.id)
      .run();
}

std::vector<StoredJobRow> Database::load_jobs() {
  std::lock_guard lock(mutex_);
  Statement s(db_,
              "SELECT id, kind, state, COALESCE(client_key, ''), params, total, error, created_at, "
              "started_at, finished_at FROM jobs ORDER BY seq");
  std::vector<StoredJobRow> rows;
  while (s.step()) {
    const auto state = parse_job_state(s.text(2));
    if (!state)
      throw std::runtime_error("the store holds job " + s.text(0) + " in an unknown state '" +
                               s.text(2) + "'");
    rows.push_back({s.text(0), s.text(1), *state, s.text(3), nlohmann::json::parse(s.text(4)),
                    s.integer(5), s.text(6), s.real(7), s.real(8), s.real(9)});
  }
  return rows;
}

void Database::insert_attempt(const std::string& job, std::int64_t index,
                              const std::string& record_json) {
  std::lock_guard lock(mutex_);
  Statement(db_, "INSERT OR IGNORE INTO attempts (job_id, idx, record) VALUES (?, ?, ?)")
      .bind(1, job)
      .bind(2, index)
      .bind(3, record_json)
      .run();
}

std::vector<std::int64_t> Database::attempt_indices(const std::string& job) {
  std::lock_guard lock(mutex_);
  Statement s(db_, "SELECT idx FROM attempts WHERE job_id = ? ORDER BY idx");
  s.bind(1, job);
  std::vector<std::int64_t> out;
  while (s.step()) out.push_back(s.integer(0));
  return out;
}

std::vector<std::pair<std::int64_t, std::string>> Database::attempts(const std::string& job,
                                                                     std::int64_t offset,
                                                                     std::int64_t limit) {
  std::lock_guard lock(mutex_);
  Statement s(
      db_, "SELECT idx, record FROM attempts WHERE job_id = ? AND idx >= ? ORDER BY idx LIMIT ?");
  s.bind(1, job).bind(2, offset).bind(3, limit);
  std::vector<std::pair<std::int64_t, std::string>> out;
  while (s.step()) out.emplace_back(s.integer(0), s.text(1));
  return out;
}

bool Database::checkpoint() {
  std::lock_guard lock(mutex_);
  return sqlite3_wal_checkpoint_v2(db_, nullptr, SQLITE_CHECKPOINT_TRUNCATE, nullptr, nullptr) ==
         SQLITE_OK;
}

}  // namespace graspd::server
