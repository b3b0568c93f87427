// job_kind.h — the kinds of job the server runs: a grasp sweep (sweep_job.h), the paper's
// experiment (experiment_job.h) and the closed-loop benchmark (benchmark_job.h). Stored and sent
// by name ("sweep", "experiment", "benchmark"); the names are those of the methods that start
// them (sweep.start, experiment.start, benchmark.start).
#pragma once

#include <optional>
#include <string_view>

namespace graspd::server {

enum class JobKind { sweep, experiment, benchmark };

inline const char* to_string(JobKind kind) {
  switch (kind) {
    case JobKind::sweep:
      return "sweep";
    case JobKind::experiment:
      return "experiment";
    case JobKind::benchmark:
      return "benchmark";
  }
  return "?";
}

// The kind named `name`, or nullopt for any other text (a store written by another version).
inline std::optional<JobKind> parse_job_kind(std::string_view name) {
  for (const JobKind k : {JobKind::sweep, JobKind::experiment, JobKind::benchmark})
    if (name == to_string(k)) return k;
  return std::nullopt;
}

}  // namespace graspd::server
