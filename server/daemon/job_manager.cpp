// job_manager.cpp — job states, scheduling over the worker pool, persistence and resumption
// (see job_manager.h); the pause while the store refuses writes is job_storage_pause.cpp.
#include "server/daemon/job_manager.h"

#include <algorithm>

#include "core/common/cancellation.h"
#include "server/daemon/ids.h"
#include "server/daemon/job_manager_job.h"
#include "server/daemon/service_error.h"

namespace graspd::server {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr auto kProgressInterval = std::chrono::milliseconds(100);

}  // namespace

JobManager::JobManager(Database& database, TaskPool& pool, JobFactory factory,
                       std::size_t max_queued_jobs)
    : database_(database),
      pool_(pool),
      factory_(std::move(factory)),
      max_queued_jobs_(max_queued_jobs) {
  next_sequence_ = database_.max_sequence("jobs") + 1;
  retry_thread_ = std::thread([this] { retry_storage(); });
}

JobManager::~JobManager() {
  stop();
  {
    std::lock_guard lock(mutex_);
    retry_exit_ = true;
  }
  storage_wake_.notify_all();
  retry_thread_.join();
}

std::vector<std::string> JobManager::restore() {
  std::vector<std::string> log;
  std::lock_guard lock(mutex_);
  for (StoredJobRow& row : database_.load_jobs()) {
    auto job = std::make_unique<Job>();
    job->row = std::move(row);
    const std::optional<JobKind> kind = parse_job_kind(job->row.kind);
    if (!kind)  // as for an unknown state: a store this graspd did not write
      throw std::runtime_error("the store holds " + job->row.id + " of unknown kind '" +
                               job->row.kind + "'");
    job->kind = *kind;
    if (job->row.total >= 0) job->total = static_cast<std::size_t>(job->row.total);
    for (const auto& [index, text] : database_.attempts(job->row.id, 0, INT64_MAX)) {
      job->count_outcome(json::parse(text));
      ++job->done;
    }
    if (!job->finished()) {
      try {
        job->work = factory_(job->kind, job->row.params);
        job->work->bind(job->row.id);
        job->objects = job->work->objects();
        log.push_back("resuming " + job->row.id + " (" + to_string(job->row.state) + ", " +
                      std::to_string(job->done) + " tasks already recorded)");
      } catch (const std::exception& e) {
        finish(*job, JobState::failed, std::string("cannot resume after restart: ") + e.what());
        log.push_back(job->row.id + " failed on resume: " + job->row.error);
      }
    }
    jobs_[id_number(job->row.id, "job-")] = std::move(job);
  }
  pump();
  return log;
}

JobSubmission JobManager::submit(JobKind kind, const json& params, const std::string& client_key) {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) throw ServiceError(Refusal::shutting_down, "the server is shutting down");
    if (!client_key.empty())
      for (const auto& [_, job] : jobs_)
        if (job->row.client_key == client_key) {
          if (job->kind != kind || job->row.params != params)
            throw ServiceError(Refusal::conflict,
                               "client_key '" + client_key + "' was used by " + job->row.id +
                                   " with different parameters",
                               {{"job", job->row.id}});
          return {job->row.id, job->row.state, false};
        }
    const auto [queued, running] = counts_locked();
    if (queued + running >= max_queued_jobs_)
      throw ServiceError(Refusal::limit_exceeded, std::to_string(queued + running) +
                                                      " jobs are queued or running, the limit; "
                                                      "wait or cancel some");
  }
  std::unique_ptr<JobWork> work = factory_(kind, params);  // may throw ServiceError
  work->admit();
  std::lock_guard lock(mutex_);
  for (const std::string& claim : work->claims())
    for (const auto& [_, other] : jobs_) {
      if (other->finished() || !other->work) continue;
      const std::vector<std::string> held = other->work->claims();
      if (std::find(held.begin(), held.end(), claim) != held.end())
        throw ServiceError(Refusal::conflict,
                           "'" + claim + "' belongs to " + other->row.id + ", which is " +
                               to_string(other->row.state) + "; choose another name",
                           {{"job", other->row.id}, {"path", claim}});
    }
  auto job = std::make_unique<Job>();
  job->row.id = "job-" + std::to_string(next_sequence_++);
  work->bind(job->row.id);
  job->kind = kind;
  job->row.kind = to_string(kind);
  job->row.state = JobState::queued;
  job->row.client_key = client_key;
  job->row.params = params;
  job->row.created_at = unix_time_s();
  job->objects = work->objects();
  job->work = std::move(work);
  database_.insert_job(job->row);
  const JobSubmission out{job->row.id, job->row.state, true};
  jobs_[id_number(job->row.id, "job-")] = std::move(job);
  pump();
  return out;
}

void JobManager::pump() {
  // While the store refuses writes, finished records pile up in memory: start nothing new.
  if (stopping_ || jobs_.empty() || !storage_problem_.empty()) return;
  const auto workers = static_cast<std::size_t>(pool_.workers());
  bool progressed = true;
  while (in_flight_ < workers && progressed) {
    progressed = false;
    // Round-robin: start after the job served last.
    auto it = jobs_.upper_bound(round_robin_);
    for (std::size_t visited = 0; visited < jobs_.size() && in_flight_ < workers; ++visited, ++it) {
      if (it == jobs_.end()) it = jobs_.begin();
      Job& job = *it->second;
      if (job.finished() || job.cancel_requested || !job.work) continue;
      if (!job.planned) {
        if (job.planning) continue;
        start_plan(job);
      } else {
        while (job.next < job.total && job.done_mask[job.next]) ++job.next;
        if (job.next >= job.total) continue;
        if (job.work->runs_last(job.next) && job.done + 1 < job.total) continue;
        start_task(job, job.next++);
      }
      round_robin_ = it->first;
      progressed = true;
    }
  }
}

void JobManager::start_plan(Job& job) {
  job.planning = true;
  ++job.in_flight;
  ++in_flight_;
  if (job.row.state == JobState::queued) {
    job.row.state = JobState::running;
    job.row.started_at = unix_time_s();
    persist(job);
    if (event_log_) event_log_(job.row.id + " running");
    notify(job, true);
  }
  JobWork* work = job.work.get();
  pool_.submit_batch([this, id = job.row.id, work] {
    std::size_t total = 0;
    std::string error, mismatch;
    try {
      total = work->plan();
      // Here, off the manager's lock: no task of the job runs before it is planned, so its
      // stored records cannot change meanwhile, and a large job's reading blocks nothing else.
      if (!work->stop_requested) mismatch = take_stored_records(id, *work, total);
    } catch (const std::exception& e) {
      error = e.what();
    }
    on_planned(id, total, error, mismatch);
  });
}

void JobManager::start_task(Job& job, std::size_t index) {
  ++job.in_flight;
  ++in_flight_;
  JobWork* work = job.work.get();
  pool_.submit_batch([this, id = job.row.id, work, index] {
    json record;
    std::string error;
    TaskEnd end = TaskEnd::finished;
    try {
      record = work->run(index);
    } catch (const Cancelled&) {
      end = TaskEnd::stopped;
    } catch (const ServiceError& e) {
      end = e.refusal() == Refusal::storage_error ? TaskEnd::storage : TaskEnd::failed;
      error = e.what();
    } catch (const std::exception& e) {
      end = TaskEnd::failed;
      error = e.what();
    }
    on_task_done(id, index, record, end, error);
  });
}

void JobManager::on_planned(const std::string& id, std::size_t total, const std::string& error,
                            const std::string& mismatch) {
  {
    std::lock_guard lock(mutex_);
    Job& job = find(id);
    --job.in_flight;
    --in_flight_;
    job.planning = false;
    if (job.finished() || stopping_) {
      // Cancelled while planning, or planning cut short by a shutdown (planned again on the
      // next start): nothing to record.
    } else if (!error.empty()) {
      finish(job, JobState::failed, "planning failed: " + error);
    } else {
      job.planned = true;
      job.total = total;
      job.row.total = static_cast<std::int64_t>(total);
      job.done_mask.assign(total, false);
      job.done = 0;
      for (const std::int64_t index : database_.attempt_indices(id))
        if (index >= 0 && static_cast<std::size_t>(index) < total) {
          job.done_mask[static_cast<std::size_t>(index)] = true;
          ++job.done;
        }
      persist(job);
      if (!mismatch.empty())
        finish(job, JobState::failed, mismatch);
      else if (job.cancel_requested)
        finish(job, JobState::cancelled, "");
      else if (job.done == job.total)
        finish(job, JobState::succeeded, "");
      else
        notify(job, true);
    }
    pump();
  }
  flush_notifications();
}

std::string JobManager::take_stored_records(const std::string& id, JobWork& work,
                                            std::size_t total) {
  constexpr std::int64_t kPage = 4096;  // records parsed at a time
  std::string why;
  for (std::int64_t offset = 0; why.empty();) {
    const auto page = database_.attempts(id, offset, kPage);
    for (const auto& [index, text] : page) {
      if (index < 0 || static_cast<std::size_t>(index) >= total) {
        why = "stored record " + std::to_string(index) + " is beyond this graspd's plan of " +
              std::to_string(total) + " tasks";
        break;
      }
      try {
        const json record = json::parse(text);
        work.check_stored(static_cast<std::size_t>(index), record);
        if (work.wants_records()) work.recorded(static_cast<std::size_t>(index), record);
      } catch (const std::exception& e) {
        why = "stored record " + std::to_string(index) + " is not this graspd's plan: " + e.what();
        break;
      }
    }
    if (page.size() < static_cast<std::size_t>(kPage)) break;
    offset = page.back().first + 1;
  }
  if (why.empty()) return "";
  return "cannot resume after restart: " + why +
         ". The job's records are kept (job.results); submit it again, without its client_key "
         "or with a new one, to run it with this build";
}

void JobManager::on_task_done(const std::string& id, std::size_t index, const json& record,
                              TaskEnd end, const std::string& error) {
  // Committed before anything else: a finished attempt survives any crash after this line.
  std::string refused;
  if (end == TaskEnd::finished) {
    try {
      database_.insert_attempt(id, static_cast<std::int64_t>(index), record.dump());
    } catch (const std::exception& e) {  // StorageError, or any other failure to store it
      refused = e.what();
    }
  }
  {
    std::lock_guard lock(mutex_);
    Job& job = find(id);
    --job.in_flight;
    --in_flight_;
    const bool was_blocked = job.blocked.erase(index) > 0;
    if (end == TaskEnd::stopped) {
      // Cancelled (the job has ended) or shutting down (it runs again on resume): nothing to
      // record. Anything else that stops a task is a failure.
      if (!job.finished() && !stopping_)
        finish(job, JobState::failed, "task " + std::to_string(index) + " stopped unasked");
    } else if (end == TaskEnd::storage) {
      if (!job.finished()) {
        job.blocked[index] = false;
        job.next = std::min(job.next, index);
        storage_failed(error);
      }
    } else if (end == TaskEnd::failed) {
      if (!job.finished())
        finish(job, JobState::failed, "task " + std::to_string(index) + ": " + error);
    } else if (!refused.empty()) {
      job.held[index] = record.dump();
      storage_failed(refused);
    } else if (!job.done_mask[index]) {
      job.done_mask[index] = true;
      ++job.done;
      job.count_outcome(record);
      if (job.work->wants_records()) job.work->recorded(index, record);
    }
    if (was_blocked && end != TaskEnd::storage) storage_recovered_locked();
    settle(job);
    pump();
  }
  flush_notifications();
}

void JobManager::settle(Job& job) {
  if (job.finished()) return;
  if (job.cancel_requested && job.in_flight == 0)
    finish(job, JobState::cancelled, "");
  else if (job.done == job.total && job.held.empty())
    finish(job, JobState::succeeded, "");
  else
    notify(job, false);
}

void JobManager::finish(Job& job, JobState state, const std::string& error) {
  job.row.state = state;
  job.row.error = error;
  job.row.finished_at = unix_time_s();
  persist(job);
  if (event_log_)
    event_log_(job.row.id + " " + to_string(state) + " after " + std::to_string(job.done) + " of " +
               (job.planned ? std::to_string(job.total) : std::string("?")) + " tasks" +
               (error.empty() ? "" : ": " + error));
  notify(job, true);
}

void JobManager::persist(const Job& job) {
  try {
    database_.update_job(job.row);
  } catch (const std::exception& e) {  // kept in memory; the retry thread stores it later
    unsaved_rows_.insert(job.row.id);
    storage_failed(e.what());
  }
}

JobStatus JobManager::status_of(const Job& job) const {
  JobStatus out;
  out.job = job.row.id;
  out.kind = job.kind;
  out.name = job.row.params.value("name", "");
  out.state = job.row.state;
  if (job.row.total >= 0) out.total = job.row.total;
  out.done = job.done;
  out.outcomes = job.outcomes;
  out.created_at_s = job.row.created_at;
  if (job.row.started_at > 0) out.started_at_s = job.row.started_at;
  if (job.row.finished_at > 0) out.finished_at_s = job.row.finished_at;
  out.error = job.row.error;
  out.client_key = job.row.client_key;
  if (!storage_problem_.empty() && !job.finished())
    out.paused = "the store refuses writes: " + storage_problem_ + " (retrying every second)";
  out.cancel_requested = job.cancel_requested;
  if (job.work && job.row.state == JobState::running)
    if (const double f = job.work->task_progress.load(); f > 0.0) out.task_progress = f;
  return out;
}

void JobManager::set_progress_encoder(ProgressEncoder encoder) {
  std::lock_guard lock(mutex_);
  progress_encoder_ = std::move(encoder);
}

void JobManager::notify(Job& job, bool force) {
  const auto now = Clock::now();
  if (job.subscribers.empty() || !progress_encoder_ ||
      (!force && now - job.last_notified < kProgressInterval))
    return;
  job.last_notified = now;
  const std::string line = progress_encoder_(status_of(job));
  std::erase_if(job.subscribers, [](const std::weak_ptr<Connection>& c) { return c.expired(); });
  for (const auto& subscriber : job.subscribers) outbox_.emplace_back(subscriber, line);
}

void JobManager::flush_notifications() {
  std::vector<std::pair<std::weak_ptr<Connection>, std::string>> out;
  {
    std::lock_guard lock(mutex_);
    out.swap(outbox_);
  }
  for (auto& [connection, line] : out)
    if (auto c = connection.lock()) c->send(std::move(line));
}

JobManager::Job& JobManager::find(const std::string& id) const {
  const auto it = jobs_.find(id_number(id, "job-"));
  if (it == jobs_.end())
    throw ServiceError(Refusal::not_found, "no job '" + id + "'", {{"job", id}});
  return *it->second;
}

JobStatus JobManager::status(const std::string& id) const {
  std::lock_guard lock(mutex_);
  return status_of(find(id));
}

JobStatus JobManager::cancel(const std::string& id) {
  JobStatus out;
  {
    std::lock_guard lock(mutex_);
    Job& job = find(id);
    if (!job.finished() && !job.cancel_requested) {
      // Persisted at once, so a restart cannot resume it; planning stops at its next pose and
      // attempts already running finish and are recorded.
      job.cancel_requested = true;
      if (job.work) job.work->stop_requested = true;
      finish(job, JobState::cancelled, "");
    }
    out = status_of(job);  // cancel_requested false: it had ended already
  }
  flush_notifications();
  return out;
}

JobRecords JobManager::results(const std::string& id, std::int64_t offset,
                               std::int64_t limit) const {
  JobRecords out;
  {
    std::lock_guard lock(mutex_);
    out.status = status_of(find(id));
  }
  out.offset = offset;
  out.limit = limit;
  for (const auto& [index, text] : database_.attempts(id, offset, limit))
    out.records.emplace_back(index, json::parse(text));
  return out;
}

JobStatus JobManager::subscribe(const std::string& id,
                                const std::shared_ptr<Connection>& connection) {
  std::lock_guard lock(mutex_);
  Job& job = find(id);
  const bool present = std::any_of(job.subscribers.begin(), job.subscribers.end(),
                                   [&](const auto& c) { return c.lock() == connection; });
  if (connection && !present) job.subscribers.push_back(connection);
  return status_of(job);
}

void JobManager::unsubscribe(const std::string& id, std::uint64_t connection_id) {
  std::lock_guard lock(mutex_);
  Job& job = find(id);
  std::erase_if(job.subscribers, [&](const std::weak_ptr<Connection>& c) {
    const auto locked = c.lock();
    return !locked || locked->id() == connection_id;
  });
}

std::vector<JobStatus> JobManager::list(std::optional<JobState> state) const {
  std::lock_guard lock(mutex_);
  std::vector<JobStatus> out;
  for (const auto& [_, job] : jobs_)
    if (!state || job->row.state == *state) out.push_back(status_of(*job));
  return out;
}

std::string JobManager::job_using(const std::string& object) const {
  std::lock_guard lock(mutex_);
  for (const auto& [_, job] : jobs_)
    if (!job->finished() &&
        std::find(job->objects.begin(), job->objects.end(), object) != job->objects.end())
      return job->row.id;
  return "";
}

std::array<std::size_t, 2> JobManager::queued_and_running() const {
  std::lock_guard lock(mutex_);
  return counts_locked();
}

std::array<std::size_t, 2> JobManager::counts_locked() const {
  std::size_t queued = 0, running = 0;
  for (const auto& [_, job] : jobs_) {
    queued += job->row.state == JobState::queued;
    running += job->row.state == JobState::running;
  }
  return {queued, running};
}

void JobManager::stop() {
  std::lock_guard lock(mutex_);
  stopping_ = true;
  // Planning ends at its next pose, an experiment's learning at its next training; attempts
  // already running finish and are recorded.
  for (auto& [_, job] : jobs_)
    if (job->work) job->work->stop_requested = true;
}

}  // namespace graspd::server
