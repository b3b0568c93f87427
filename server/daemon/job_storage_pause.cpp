// job_storage_pause.cpp — JobManager while the store refuses writes (a full disk, a
// read-only or failing data directory): finished records are held in memory, no task starts,
// and a retry thread tries the store every second, storing what is held and running again the
// tasks whose own files the disk refused, until every write succeeds and the jobs go on
// (job_manager.h says what the pause promises).
#include <nlohmann/json.hpp>

#include "server/daemon/job_manager.h"
#include "server/daemon/job_manager_job.h"

namespace graspd::server {

using nlohmann::json;

bool JobManager::any_blocked_locked() {
  bool any = false;
  for (auto& [_, job] : jobs_) {
    if (job->finished()) job->blocked.clear();  // a cancel ended it: nothing to retry
    any = any || !job->blocked.empty();
  }
  return any;
}

void JobManager::storage_recovered_locked() {
  if (storage_problem_.empty() || any_blocked_locked()) return;
  for (const auto& [_, job] : jobs_)
    if (!job->held.empty() || !unsaved_rows_.empty()) return;  // the retry thread ends it
  if (event_log_) event_log_("the store takes writes again; jobs go on");
  storage_problem_.clear();
  for (auto& [_, job] : jobs_) settle(*job);
}

void JobManager::retry_blocked_tasks_locked() {
  for (auto& [_, job] : jobs_)
    for (auto& [index, running] : job->blocked)
      if (!running && job->work && !job->cancel_requested) {
        running = true;
        start_task(*job, index);
      }
}

void JobManager::storage_failed(const std::string& why) {
  if (storage_problem_.empty() && event_log_)
    event_log_("the store refuses writes (" + why + "); jobs paused, retrying every second");
  storage_problem_ = why;
  storage_wake_.notify_all();
}

std::string JobManager::storage_problem() const {
  std::lock_guard lock(mutex_);
  return storage_problem_;
}

void JobManager::store_held_locked() {
  for (auto& [_, job] : jobs_) {
    while (!job->held.empty()) {
      const auto it = job->held.begin();
      database_.insert_attempt(job->row.id, static_cast<std::int64_t>(it->first), it->second);
      if (!job->done_mask[it->first]) {
        job->done_mask[it->first] = true;
        ++job->done;
        const json record = json::parse(it->second);
        job->count_outcome(record);
        if (job->work && job->work->wants_records()) job->work->recorded(it->first, record);
      }
      job->held.erase(it);
    }
  }
  while (!unsaved_rows_.empty()) {
    database_.update_job(find(*unsaved_rows_.begin()).row);
    unsaved_rows_.erase(unsaved_rows_.begin());
  }
}

void JobManager::retry_storage() {
  std::unique_lock lock(mutex_);
  while (!retry_exit_) {
    if (storage_problem_.empty()) {
      storage_wake_.wait(lock);
      continue;
    }
    storage_wake_.wait_for(lock, std::chrono::seconds(1));
    if (retry_exit_ || storage_problem_.empty()) continue;
    database_.checkpoint();  // frees the log's pages when it can
    try {
      store_held_locked();
    } catch (const std::exception& e) {
      storage_problem_ = e.what();
      continue;
    }
    // The store takes writes; tasks whose own files the disk refused must succeed too before
    // the pause ends (on_task_done ends it then).
    if (any_blocked_locked()) {
      retry_blocked_tasks_locked();
      continue;
    }
    if (event_log_) event_log_("the store takes writes again; jobs go on");
    storage_problem_.clear();
    for (auto& [_, job] : jobs_) settle(*job);
    pump();
    lock.unlock();
    flush_notifications();
    lock.lock();
  }
}

}  // namespace graspd::server
