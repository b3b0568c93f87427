// sweep_job.cpp — see sweep_job.h.
#include "server/daemon/sweep_job.h"

#include <Eigen/Geometry>
#include <cmath>
#include <optional>

#include "physics/sweeps/paper_sweeps.h"
#include "server/common/grasp_record_json.h"
#include "server/common/param_json.h"
#include "server/daemon/service_error.h"

namespace graspd::server {
namespace {

using nlohmann::json;

double number(const json& v, const std::string& what) {
  if (!v.is_number()) refuse_params(what + " must be a number");
  return v.get<double>();
}

// Overrides by the parameter table: numbers for real fields, integers for integer fields,
// booleans for flags, a name for the success model; each in its documented range.
void apply_physics(const json& overrides, PhysicsParams& p) {
  if (!overrides.is_object()) refuse_params("'physics' must be an object of parameter overrides");
  try {
    apply_overrides(physics_fields(), overrides, p);
  } catch (const std::invalid_argument& e) {
    refuse_params(std::string("physics.") + e.what());
  }
}

Eigen::Matrix3f rpy(const json& pose, const std::string& what) {
  if (!pose.is_array() || pose.size() != 3)
    refuse_params(what + " must be [roll, pitch, yaw] in radians");
  return rpy_rotation(number(pose[0], what), number(pose[1], what), number(pose[2], what));
}

}  // namespace

std::optional<SmoothingParams> smoothing_of(const json& params) {
  if (!params.contains("smoothing")) return std::nullopt;
  const json& p = params["smoothing"];
  if (!p.is_object() || !p.contains("sigma_m"))
    refuse_params(
        "'smoothing' must be {sigma_m, radius_m} in metres (radius_m defaults to 2 sigma_m)");
  for (const auto& [key, _] : p.items())
    if (key != "sigma_m" && key != "radius_m") refuse_params("smoothing." + key + " is not known");
  const double sigma = number(p["sigma_m"], "smoothing.sigma_m");
  const double radius =
      p.contains("radius_m") ? number(p["radius_m"], "smoothing.radius_m") : 2.0 * sigma;
  if (!(sigma > 0.0 && sigma <= 0.1) || !(radius > 0.0 && radius <= 0.2))
    refuse_params("smoothing.sigma_m must be in (0, 0.1] and radius_m in (0, 0.2] metres");
  return SmoothingParams{static_cast<float>(sigma), static_cast<float>(radius)};
}

namespace {

// Applies seed, noise, smoothing and physics overrides to every part.
void configure(std::vector<PaperSweep>& parts, const json& params) {
  for (PaperSweep& part : parts) {
    SweepConfig& config = part.config;
    config.seed = params.value("seed", std::uint64_t{1});
    config.camera.noise.enabled = params.value("noise", false);
    config.camera.noise.seed = config.seed;
    if (params.contains("physics")) apply_physics(params["physics"], config.physics);
    config.smoothing = smoothing_of(params);
  }
}

// The planned size from the parameters alone (label sampling's point count is emergent: its
// attempts are bounded by the poses), refused before any planning starts.
void check_size(const std::vector<PaperSweep>& parts, const Limits& limits) {
  std::size_t poses = 0, attempts = 0;
  for (const PaperSweep& part : parts)
    for (const SweepObject& object : part.config.objects) {
      poses += object.start_orientations.size();
      if (part.config.sampler == GraspSampler::kmeans)
        for (const int points : object.points_per_pose)
          attempts += static_cast<std::size_t>(points) * part.config.angles_deg.size();
    }
  if (poses > limits.max_poses_per_job)
    throw ServiceError(Refusal::limit_exceeded,
                       "the sweep has " + std::to_string(poses) + " start poses; the limit is " +
                           std::to_string(limits.max_poses_per_job) + " (--max-job-poses)");
  if (attempts > limits.max_attempts_per_job)
    throw ServiceError(Refusal::limit_exceeded,
                       "the sweep would plan " + std::to_string(attempts) +
                           " attempts (objects × poses × points × angles); the limit is " +
                           std::to_string(limits.max_attempts_per_job) +
                           " (--max-job-attempts): split it into several jobs");
}

}  // namespace

std::size_t SweepWork::plan() {
  if (paper && parts.empty()) {
    try {
      parts = paper_sweeps(*paper);
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string("the stock objects cannot be loaded: ") + e.what());
    }
    configure(parts, params);
  }
  // Every pose of every part is one piece of planning; they run on all workers.
  std::vector<std::vector<PoseSlot>> slots;
  std::vector<std::pair<std::size_t, std::size_t>> pieces;  // (part, slot)
  for (std::size_t part = 0; part < parts.size(); ++part) {
    slots.push_back(pose_slots(parts[part].config));
    for (std::size_t slot = 0; slot < slots.back().size(); ++slot) pieces.emplace_back(part, slot);
  }
  std::vector<PosePlan> planned(pieces.size());
  pool->run_shared(
      pieces.size(),
      [&](std::size_t i) {
        if (stop_requested) return;  // cancelled or shutting down: the rest is skipped
        const auto [part, slot] = pieces[i];
        planned[i] = plan_pose(parts[part].config, slots[part], slot, /*threads=*/1);
      },
      /*interactive=*/false);
  if (stop_requested) throw std::runtime_error("planning stopped");
  plans.clear();
  index.clear();
  std::size_t next = 0;
  for (std::size_t part = 0; part < parts.size(); ++part) {
    std::vector<PosePlan> poses(
        std::make_move_iterator(planned.begin() + static_cast<std::ptrdiff_t>(next)),
        std::make_move_iterator(planned.begin() +
                                static_cast<std::ptrdiff_t>(next + slots[part].size())));
    next += slots[part].size();
    plans.push_back(assemble_plan(parts[part].config, std::move(poses)));
    for (std::size_t a = 0; a < plans.back().attempts.size(); ++a) index.emplace_back(part, a);
  }
  return index.size();
}

json SweepWork::run(std::size_t task) {
  const auto [part, attempt] = index.at(task);
  const SweepPlan& plan = plans[part];
  const GraspRecord record = run_grasp_attempt(plan.attempts[attempt], plan.physics);
  const PlannedPose& pose = plan.poses[plan.attempt_pose[attempt]];
  const SweepConfig& config = parts[part].config;
  return to_json(record,
                 {task, pose.pose_index, pose.pose_name, parts[part].angle_set_name, config.seed,
                  config.camera.noise.enabled, config.object_set, to_string(config.sampler)});
}

std::vector<std::string> SweepWork::objects() const {
  std::vector<std::string> ids;
  for (const auto& object : held) ids.push_back(object->id);
  return ids;
}

std::unique_ptr<SweepWork> make_sweep_job(const json& params, const ObjectRegistry& registry,
                                          TaskPool& pool, const Limits& limits) {
  auto job = std::make_unique<SweepWork>();
  job->pool = &pool;
  job->params = params;
  const bool paper = params.value("paper", false);
  if (paper == params.contains("objects")) refuse_params("give either 'objects' or 'paper': true");
  if (paper && params.contains("angles_deg"))
    refuse_params(
        "'angles_deg' cannot be combined with 'paper': the paper uses its 4- and 5-angle sets");
  if (!paper && (params.contains("object_set") || params.contains("scaled")))
    refuse_params("'object_set' and 'scaled' go with 'paper': true");
  if (paper) {
    PaperSweepOptions options;
    try {
      options.object_set = parse_object_set(params.value("object_set", "schulz2017"));
    } catch (const std::invalid_argument& e) {
      refuse_params(e.what());
    }
    options.scaled = params.value("scaled", false);
    options.objects_dir = registry.context().objects_dir;
    options.cache_dir = registry.context().cache_dir;
    job->paper = options;
    std::vector<PaperSweep> probe(1);
    configure(probe, params);  // the overrides are checked now, applied in plan()
    return job;                // its size is fixed by the paper's objects: at most 10 poses
  } else {
    PaperSweep part;
    part.angle_set_name = "custom";
    if (params.contains("angles_deg")) {
      part.config.angles_deg.clear();
      for (const json& a : params["angles_deg"])  // in ±360: the method table's rule
        part.config.angles_deg.push_back(a.get<double>());
    } else {
      part.angle_set_name = "4";
    }
    const json& entries = params["objects"];
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const json& entry = entries[i];
      const std::string where = "objects[" + std::to_string(i) + "]";
      for (const auto& [key, _] : entry.items())
        if (key != "object" && key != "poses" && key != "points_per_pose")
          refuse_params(where + "." + key + " is not known (object, poses, points_per_pose)");
      if (!entry.contains("object") || !entry["object"].is_string())
        refuse_params(where + ".object must be an object id");
      auto object = registry.get(entry["object"].get<std::string>());
      if (!object->is_mesh())
        refuse_params(where + ": '" + object->id +
                      "' is a cloud; sweeps need a mesh object (model, mesh, primitive)");
      std::vector<Eigen::Matrix3f> poses;
      if (entry.contains("poses")) {
        if (!entry["poses"].is_array() || entry["poses"].empty() || entry["poses"].size() > 64)
          refuse_params(where + ".poses must be a list of 1…64 [roll, pitch, yaw]");
        for (std::size_t k = 0; k < entry["poses"].size(); ++k)
          poses.push_back(rpy(entry["poses"][k], where + ".poses[" + std::to_string(k) + "]"));
      } else {
        poses.push_back(Eigen::Matrix3f::Identity());
      }
      const json points = entry.value("points_per_pose", json(5));
      if (!points.is_number_integer() || points.get<std::int64_t>() < 1 ||
          points.get<std::int64_t>() > 1000)
        refuse_params(where + ".points_per_pose must be an integer in 1…1000");
      SweepObject sweep_object{object->simulated,
                               *object->mesh,
                               poses,
                               std::vector<int>(poses.size(), points.get<int>()),
                               {}};
      part.config.objects.push_back(std::move(sweep_object));
      job->held.push_back(std::move(object));
    }
    job->parts.push_back(std::move(part));
  }
  configure(job->parts, params);
  check_size(job->parts, limits);
  return job;
}

}  // namespace graspd::server
