// job_manager.h — long work as jobs: queued → running → succeeded | failed |
// cancelled, never backwards, every state and every finished task persisted.
//
// A job is planned once (one batch task) and then split into small tasks (one grasp attempt
// each) fed to the worker pool's batch queue, never more at a time than there are workers, in
// round-robin over the unfinished jobs. A task's record is committed as soon as it finishes;
// a job found unfinished at start-up is planned again (planning is deterministic) and runs
// only the tasks without a record, so its results equal an uninterrupted run's. Its stored
// records are first checked against the new plan (JobWork::check_stored): a graspd restarted
// as another build, whose plan or physics differ, fails the job, keeping its records, rather
// than finishing it with records of two builds. A cancel is
// persisted at once (a restart does not resume the job); planning stops at its next pose, and
// attempts already running finish and are recorded. Subscribed connections are sent a progress
// line (at most every 100 ms per job, and on every state change), made by the ProgressEncoder
// the handlers set: the manager answers in domain terms (JobStatus, JobRecords, ServiceError)
// and knows nothing of the wire.
//
// When the disk refuses a write (Database::StorageError) nothing is lost and nothing stops:
// the finished record stays in memory, no new task starts, job.status says "paused" with the
// reason, and a retry thread tries the store every second; once a write succeeds the held
// records and job rows are stored and the jobs go on. A crash while paused loses only the held
// records, and their attempts run again on restart (planning is deterministic). A task whose own
// files meet a full disk (an experiment's report) throws ServiceError(storage_error): the jobs
// pause the same way, the retry thread runs that task again every second (its work keeps what
// it computed), and the pause ends once it succeeds.
//
// A cancel or a shutdown sets the work's stop_requested; a task that then throws Cancelled
// (core/common/cancellation.h) records nothing: after a cancel the job stays cancelled, after a
// shutdown the task runs again when the job resumes.
//
// Thread safety: every public method may be called from any thread.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "server/daemon/connection.h"
#include "server/daemon/database.h"
#include "server/daemon/job_kind.h"
#include "server/daemon/task_pool.h"

namespace graspd::server {

// The work of one job kind. plan() and run() are called on workers; run() concurrently for
// distinct indices. Both may throw: the job then fails with the exception's message. plan()
// should return (or throw) soon after stop_requested is set: a cancel or a shutdown.
class JobWork {
 public:
  virtual ~JobWork() = default;
  std::atomic<bool> stop_requested{false};
  // How far the running task has come, 0…1, for a job whose one task is long (the benchmark's):
  // set by the task as it goes, shown by job.status as task_progress.
  std::atomic<double> task_progress{0.0};
  virtual std::size_t plan() = 0;                     // returns the number of tasks
  virtual nlohmann::json run(std::size_t index) = 0;  // one task's record
  [[nodiscard]] virtual std::vector<std::string> objects() const = 0;  // ids it uses
  // A task that starts only once every other task has its record (an experiment's learning).
  [[nodiscard]] virtual bool runs_last(std::size_t /*index*/) const { return false; }
  // With wants_records(), recorded() sees every stored record: those a resumed job already had
  // (once planned, on the planning worker) and each new one as it is committed, always before a
  // runs_last task starts; so recorded() must be safe to call from any thread.
  [[nodiscard]] virtual bool wants_records() const { return false; }
  // A resumed job's stored record of task `index`, once planned again: throws (a
  // std::exception) naming the difference when the record is not this plan's (it was made by a
  // graspd of other defaults, or whose plan differs), and the job then fails instead of mixing
  // two builds' records. Called for every stored record, on the planning worker after plan(),
  // before recorded() is given it.
  virtual void check_stored(std::size_t /*index*/, const nlohmann::json& /*record*/) const {}
  virtual void recorded(std::size_t /*index*/, const nlohmann::json& /*record*/) {}
  // The job's id, given once it has one (at submit, and when a stored job is resumed).
  virtual void bind(const std::string& /*job*/) {}
  // Checks that only a new job must pass (an experiment's report name is not taken yet); called
  // by submit, not when a stored job resumes. Throws ServiceError.
  virtual void admit() const {}
  // Names of what the job will own (an experiment's report folder): no two unfinished jobs
  // may claim the same name; submit refuses the second with a conflict naming the holder.
  [[nodiscard]] virtual std::vector<std::string> claims() const { return {}; }
};

// Creates the work for (kind, params); throws ServiceError (invalid_params, not_found,
// limit_exceeded) for params that cannot work: an unknown kind, an unknown or unsuitable object.
// Cheap: the expensive part is plan().
using JobFactory =
    std::function<std::unique_ptr<JobWork>(JobKind kind, const nlohmann::json& params)>;

struct JobSubmission {
  std::string job;
  JobState state = JobState::queued;
  bool created = true;  // false when a client key matched an earlier identical submit
};

// A job as the manager knows it now (the handlers give it its wire form).
struct JobStatus {
  std::string job;
  JobKind kind = JobKind::sweep;
  std::string name;  // the parameters' "name", "" when there is none
  JobState state = JobState::queued;
  std::optional<std::int64_t> total;  // tasks, once planned
  std::size_t done = 0;               // tasks with a stored record
  struct Outcomes {
    std::size_t success = 0, failed = 0, unfeasible = 0;  // stored records by their "outcome"
  } outcomes;
  double created_at_s = 0.0;  // unix time
  std::optional<double> started_at_s, finished_at_s;
  std::string error;       // why it failed or could not resume; ""
  std::string client_key;  // "" when the submit gave none
  std::string paused;      // why it waits for the store; "" while the store takes writes
  std::optional<double> task_progress;  // a running job's running task, 0…1, when it says
  bool cancel_requested = false;
};

// One page of a job's stored records, in task order.
struct JobRecords {
  JobStatus status;
  std::int64_t offset = 0, limit = 0;
  std::vector<std::pair<std::int64_t, nlohmann::json>> records;  // (task index, record)
};

// The line a job's subscribers are sent when it progresses (the handlers make it: the
// protocol's job.progress notification).
using ProgressEncoder = std::function<std::string(const JobStatus&)>;

class JobManager {
 public:
  JobManager(Database& database, TaskPool& pool, JobFactory factory, std::size_t max_queued_jobs);
  ~JobManager();

  // Loads every job; resumes unfinished ones. Returns log lines about what was resumed.
  std::vector<std::string> restore();

  // Throws ServiceError (limit_exceeded, conflict, shutting_down), or what the factory throws.
  JobSubmission submit(JobKind kind, const nlohmann::json& params, const std::string& client_key);

  // Each throws ServiceError(not_found) for an unknown id.
  JobStatus status(const std::string& job) const;
  JobStatus cancel(const std::string& job);  // the status after the cancel
  JobRecords results(const std::string& job, std::int64_t offset, std::int64_t limit) const;
  JobStatus subscribe(const std::string& job, const std::shared_ptr<Connection>& connection);
  void unsubscribe(const std::string& job, std::uint64_t connection_id);
  // Every job, or those in `state`, oldest first.
  std::vector<JobStatus> list(std::optional<JobState> state = std::nullopt) const;

  // Subscribers are sent nothing until this is set.
  void set_progress_encoder(ProgressEncoder encoder);

  // The id of an unfinished job using `object`, or "".
  std::string job_using(const std::string& object) const;
  std::array<std::size_t, 2> queued_and_running() const;

  // Called (under the manager's lock: keep it quick) with a line per state change, for the log.
  void set_event_log(std::function<void(const std::string&)> log) { event_log_ = std::move(log); }

  // "" while the store takes writes; else why it does not (jobs are paused meanwhile).
  std::string storage_problem() const;

  // No new tasks after this; running ones finish and are recorded (TaskPool::stop waits).
  void stop();

 private:
  struct Job;
  void pump();  // called with mutex_ held
  void start_plan(Job& job);
  void start_task(Job& job, std::size_t index);
  // `mismatch`: take_stored_records's answer, the job's error when not "".
  void on_planned(const std::string& id, std::size_t total, const std::string& error,
                  const std::string& mismatch);
  // Without mutex_, on the planning worker, in one reading of the store: checks each stored
  // record of job `id` against `work`'s plan of `total` tasks (check_stored) and hands it to
  // recorded() when the work wants records. Returns why they are not that plan's, or "".
  std::string take_stored_records(const std::string& id, JobWork& work, std::size_t total);
  // How a task ended besides its record: failed (`error`), stopped (it threw Cancelled), or
  // refused by a full disk (retried once the disk takes writes again).
  enum class TaskEnd { finished, failed, stopped, storage };
  void on_task_done(const std::string& id, std::size_t index, const nlohmann::json& record,
                    TaskEnd end, const std::string& error);
  void retry_blocked_tasks_locked();  // mutex_ held: restarts tasks a full disk refused
  bool any_blocked_locked();          // mutex_ held: such tasks wait (finished jobs' dropped)
  void storage_recovered_locked();    // mutex_ held: ends the pause once nothing waits
  void finish(Job& job, JobState state, const std::string& error);  // mutex_ held
  void settle(Job& job);         // mutex_ held: finish or notify after a task's result
  void persist(const Job& job);  // mutex_ held; on a storage error the row is kept for later
  void storage_failed(const std::string& why);  // mutex_ held
  void retry_storage();                         // the retry thread's loop
  void store_held_locked();  // mutex_ held; throws (keeping the rest) when the store refuses
  JobStatus status_of(const Job& job) const;
  void notify(Job& job, bool force);  // mutex_ held; sends outside via queue
  void flush_notifications();
  Job& find(const std::string& id) const;  // mutex_ held; throws not_found
  std::array<std::size_t, 2> counts_locked() const;

  Database& database_;
  TaskPool& pool_;
  JobFactory factory_;
  std::size_t max_queued_jobs_;
  mutable std::mutex mutex_;
  std::map<std::int64_t, std::unique_ptr<Job>> jobs_;  // by id number
  std::int64_t next_sequence_ = 1;
  std::size_t in_flight_ = 0;
  std::int64_t round_robin_ = 0;
  bool stopping_ = false;
  std::vector<std::pair<std::weak_ptr<Connection>, std::string>> outbox_;  // guarded by mutex_
  std::function<void(const std::string&)> event_log_;
  ProgressEncoder progress_encoder_;    // guarded by mutex_
  std::string storage_problem_;         // guarded by mutex_; "" when the store takes writes
  std::set<std::string> unsaved_rows_;  // jobs whose row could not be persisted
  std::condition_variable storage_wake_;
  bool retry_exit_ = false;
  std::thread retry_thread_;  // last: started after everything it uses
};

}  // namespace graspd::server
