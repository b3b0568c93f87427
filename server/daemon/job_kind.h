// job_kind.h — the kinds of job the server runs: a grasp sweep (sweep_job.h) and the paper's
// experiment (experiment_job.h). Stored and sent by name ("sweep", "experiment"); the names are
// those of the methods that start them (sweep.start, experiment.start).
#pragma once

#include <optional>
#include <string_view>

namespace graspd::server {

enum class JobKind { sweep, experiment };

inline const char* to_string(JobKind kind) {
  return kind == JobKind::sweep ? "sweep" : "experiment";
}

// The kind named `name`, or nullopt for any other text (a store written by another version).
inline std::optional<JobKind> parse_job_kind(std::string_view name) {
  for (const JobKind k : {JobKind::sweep, JobKind::experiment})
    if (name == to_string(k)) return k;
  return std::nullopt;
}

}  // namespace graspd::server
