// job_state.h — the states a job goes through: queued → running → succeeded, failed or
// cancelled, never backwards. Stored and sent by name ("queued", …).
#pragma once

#include <optional>
#include <string_view>

namespace graspd::server {

enum class JobState { queued, running, succeeded, failed, cancelled };

inline const char* to_string(JobState state) {
  switch (state) {
    case JobState::queued:
      return "queued";
    case JobState::running:
      return "running";
    case JobState::succeeded:
      return "succeeded";
    case JobState::failed:
      return "failed";
    case JobState::cancelled:
      return "cancelled";
  }
  return "failed";
}

// The state named `name`, or nullopt for any other text.
inline std::optional<JobState> parse_job_state(std::string_view name) {
  for (const JobState s : {JobState::queued, JobState::running, JobState::succeeded,
                           JobState::failed, JobState::cancelled})
    if (name == to_string(s)) return s;
  return std::nullopt;
}

inline bool is_finished(JobState state) {
  return state == JobState::succeeded || state == JobState::failed || state == JobState::cancelled;
}

}  // namespace graspd::server
