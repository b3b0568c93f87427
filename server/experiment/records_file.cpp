// records_file.cpp — see records_file.h.
#include "server/experiment/records_file.h"

#include <optional>
#include <stdexcept>

#include "core/common/fnv1a.h"
#include "core/common/param_table.h"
#include "physics/simulation/physics_params.h"

namespace graspd {
namespace {

using nlohmann::json;

std::string number_text(double v) {
  return json(v).dump();
}

std::string vector_text(const Eigen::Vector3f& v) {
  return json::array({v.x(), v.y(), v.z()}).dump();
}

// A stated physics value as its flag takes it: a choice's name, true/false, a number, or
// components joined by commas. From the JSON, not value_text: its 10 significant digits would
// not restate 1/240 s exactly, and the flag must plan as the record was run, bit for bit.
std::string flag_value_text(const json& value) {
  if (value.is_string()) return value.get<std::string>();
  if (!value.is_array()) return value.dump();
  std::string text;
  for (const json& component : value) {
    if (!text.empty()) text += ',';
    text += component.dump();
  }
  return text;
}

// The flags that plan as `stated` (parameter → value) says: " --solver-iterations 50 …".
std::string physics_flags(const json& stated) {
  std::string flags;
  for (const auto& [name, value] : stated.items()) {
    const PhysicsField* field = find_physics_field(name);
    if (field == nullptr) continue;
    flags += ' ';
    flags += flag_name(*field);
    flags += ' ';
    flags += flag_value_text(value);
  }
  return flags;
}

// Every physics parameter whose value in a record differs from the plan's, or nullopt when they
// agree. All of them at once: records of other defaults differ in several (finger_rotation_locked
// and solver_iterations changed together), and a user fixing them one error at a time would run
// the planning again for each. A parameter a record lacks is from a graspd before it, whose
// physics no override restates: then no overrides are offered.
std::optional<RecordMismatch> physics_mismatch(const json& found, const json& expected) {
  std::string differences;
  json stated = json::object();
  bool missing = false;
  for (const auto& [name, value] : expected.items()) {
    const bool has = found.contains(name);
    if (has && found[name] == value) continue;
    if (!differences.empty()) differences += ", ";
    differences += name;
    differences += " is ";
    differences += has ? found[name].dump() : std::string("missing");
    differences += " (the plan's ";
    differences += value.dump();
    differences += ')';
    if (has)
      stated[name] = found[name];
    else
      missing = true;
  }
  if (differences.empty()) return std::nullopt;
  RecordMismatch mismatch("physics " + differences +
                          (missing ? ": records of a graspd from before a parameter, whose "
                                     "physics no override restates"
                                   : ": records run with other physics"));
  if (!missing) mismatch.stated_physics = std::move(stated);
  return mismatch;
}

// Throws RecordMismatch at the first field of `j` (read as `record`) that is not attempt
// `in_set` of `set`, number `in_run` of the run: the physics first, every parameter at once.
void check_against_plan(const json& j, const GraspRecord& record, const PlannedSet& set,
                        std::size_t in_set, std::size_t in_run, const json& plan_physics) {
  const GraspInput& planned = set.plan->attempts[in_set];
  const RecordContext context = sweep_record_context(
      *set.config, set.angle_set, set.plan->poses[set.plan->attempt_pose[in_set]], in_run);
  const auto differ = [&](const std::string& field, const std::string& found,
                          const std::string& expected) {
    return RecordMismatch(field + " is " + found + ", the plan's " + expected +
                          ": records of another configuration, object file or graspd build");
  };
  const std::string found_attempt = j.value("attempt", json()).dump();
  if (found_attempt != json(in_run).dump())
    throw differ("the attempt number", found_attempt, std::to_string(in_run));
  // Before the plan's fields: the physics settles the poses the points are planned on, so
  // records of other physics differ in their points too, and the physics says why.
  if (std::optional<RecordMismatch> mismatch =
          physics_mismatch(j.value("physics", json::object()), plan_physics))
    throw std::move(*mismatch);
  if (record.object != planned.object->name)
    throw differ("the object", record.object, planned.object->name);
  if (j.value("angle_set", "") != to_string(context.angle_set))
    throw differ("the angle set", j.value("angle_set", ""), to_string(context.angle_set));
  if (record.point != planned.point)
    throw differ("the point", vector_text(record.point), vector_text(planned.point));
  if (record.normal != planned.normal)
    throw differ("the normal", vector_text(record.normal), vector_text(planned.normal));
  if (record.roll_deg != planned.roll_deg)
    throw differ("the roll", number_text(record.roll_deg), number_text(planned.roll_deg));
  if (j.value("seed", json()).dump() != json(context.seed).dump())
    throw differ("the seed", j.value("seed", json()).dump(), json(context.seed).dump());
  if (j.value("noise", json()) != json(context.noise))
    throw differ("noise", j.value("noise", json()).dump(), json(context.noise).dump());
  if (j.value("graspd_version", "") != GRASPD_VERSION)
    throw differ("the graspd version", j.value("graspd_version", ""), GRASPD_VERSION);
}

}  // namespace

RecordsWriter::RecordsWriter(const std::string& path, SweepShard shard)
    : path_(path), shard_(shard), next_(shard.index), digest_(kFnv1aOffset) {
  file_.open(path, std::ios::binary | std::ios::trunc);
  if (!file_) throw std::runtime_error("cannot open '" + path + "' for writing");
}

void RecordsWriter::add(std::size_t attempt, const std::string& json_line) {
  pending_[attempt] = json_line + '\n';
  for (auto it = pending_.find(next_); it != pending_.end(); it = pending_.find(next_)) {
    file_ << it->second;
    digest_ = fnv1a(it->second, digest_);
    ++written_;
    pending_.erase(it);
    next_ += shard_.count;
  }
}

void RecordsWriter::finish() {
  file_.close();
  if (!file_) throw std::runtime_error("writing '" + path_ + "' failed");
  if (!pending_.empty())
    throw std::runtime_error("'" + path_ + "': attempt " + std::to_string(next_) +
                             " never finished, so " + std::to_string(pending_.size()) +
                             " later records were not written");
}

GraspRecord planned_record_from_json(const json& j, const PlannedSet& set, std::size_t in_set,
                                     std::size_t in_run, const json* plan_physics) {
  if (in_set >= set.plan->attempts.size())
    throw RecordMismatch("the plan has no attempt " + std::to_string(in_run));
  try {
    GraspRecord record = record_from_json(j);
    check_against_plan(j, record, set, in_set, in_run,
                       plan_physics ? *plan_physics : physics_json(set.plan->physics));
    record.physics = set.plan->physics;
    return record;
  } catch (const RecordMismatch&) {
    throw;
  } catch (const std::exception& e) {  // a field missing or of the wrong type
    throw RecordMismatch(std::string("not a grasp record: ") + e.what());
  }
}

std::vector<std::vector<GraspRecord>> read_planned_records(const std::string& path,
                                                           const std::vector<PlannedSet>& sets) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read records '" + path + "'");
  std::vector<std::vector<GraspRecord>> out;
  std::size_t attempt = 0;
  std::string line;
  const auto fail = [&](const std::string& why) {
    return std::runtime_error("records '" + path + "' line " + std::to_string(attempt + 1) + ": " +
                              why);
  };
  for (const PlannedSet& set : sets) {
    const json plan_physics = physics_json(set.plan->physics);
    out.emplace_back();
    for (std::size_t i = 0; i < set.plan->attempts.size(); ++i, ++attempt) {
      if (!std::getline(in, line))
        throw fail("the file ends after " + std::to_string(attempt) +
                   " records, but the run has more attempts (a shard's or a cut-off file?)");
      try {
        out.back().push_back(
            planned_record_from_json(json::parse(line), set, i, attempt, &plan_physics));
      } catch (const json::exception& e) {
        throw fail(std::string("not a grasp record: ") + e.what());
      } catch (const RecordMismatch& e) {
        const std::string flags = physics_flags(e.stated_physics);
        throw fail(e.what() +
                   (flags.empty() ? "" : "; to learn from them, plan as they were run:" + flags));
      }
    }
  }
  if (std::getline(in, line))
    throw fail("the run has " + std::to_string(attempt) + " attempts, the file has more records");
  return out;
}

}  // namespace graspd
