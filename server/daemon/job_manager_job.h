// job_manager_job.h — what JobManager knows of one job (private to job_manager*.cpp): its
// stored row, its work, which tasks are done, held or blocked, and its subscribers. Guarded by
// JobManager's mutex.
#pragma once

#include <chrono>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "server/daemon/job_manager.h"

namespace graspd::server {

struct JobManager::Job {
  StoredJobRow row;  // its kind by name, as stored
  JobKind kind = JobKind::sweep;
  std::unique_ptr<JobWork> work;  // null for finished jobs loaded from the database
  std::vector<std::string> objects;
  bool planning = false, planned = false;
  std::size_t total = 0;
  std::vector<bool> done_mask;
  std::size_t done = 0, next = 0, in_flight = 0;
  JobStatus::Outcomes outcomes;
  bool cancel_requested = false;
  std::map<std::size_t, std::string> held;  // finished records the store refused, by index
  std::map<std::size_t, bool> blocked;      // tasks a full disk refused → running again now
  std::vector<std::weak_ptr<Connection>> subscribers;
  std::chrono::steady_clock::time_point last_notified{};

  [[nodiscard]] bool finished() const { return is_finished(row.state); }
  void count_outcome(const nlohmann::json& record) {
    const std::string outcome = record.value("outcome", "");
    outcomes.success += outcome == "success";
    outcomes.failed += outcome == "failed";
    outcomes.unfeasible += outcome == "unfeasible";
  }
};

}  // namespace graspd::server
