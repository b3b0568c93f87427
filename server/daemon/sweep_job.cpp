// sweep_job.cpp — see sweep_job.h.
#include "server/daemon/sweep_job.h"

#include <Eigen/Geometry>
#include <cmath>
#include <optional>

#include <spdlog/spdlog.h>

#include "core/geometry/rotations.h"
#include "physics/sweeps/paper_sweeps.h"
#include "server/daemon/service_error.h"
#include "server/experiment/experiment_setup.h"
#include "server/experiment/grasp_record_json.h"
#include "server/experiment/records_file.h"

namespace graspd::server {
namespace {

using nlohmann::json;

// The request's seed, noise, smoothing and physics overrides on every part (its refusals as
// the service's).
void configure(std::vector<PaperSweep>& parts, const proto::SweepRequest& request) {
  try {
    configure_sweeps(parts, request);
  } catch (const std::invalid_argument& e) {
    refuse_params(e.what());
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
      std::vector<std::string> notes;
      parts = paper_sweeps(*paper, &notes);
      for (const std::string& note : notes) spdlog::info("{}", note);
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string("the stock objects cannot be loaded: ") + e.what());
    }
    configure(parts, request);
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
  plan_physics.clear();
  index.clear();
  std::size_t next = 0;
  for (std::size_t part = 0; part < parts.size(); ++part) {
    std::vector<PosePlan> poses(
        std::make_move_iterator(planned.begin() + static_cast<std::ptrdiff_t>(next)),
        std::make_move_iterator(planned.begin() +
                                static_cast<std::ptrdiff_t>(next + slots[part].size())));
    next += slots[part].size();
    plans.push_back(assemble_plan(parts[part].config, std::move(poses)));
    plan_physics.push_back(physics_json(plans.back().physics));
    for (std::size_t a = 0; a < plans.back().attempts.size(); ++a) index.emplace_back(part, a);
  }
  return index.size();
}

json SweepWork::run(std::size_t task) {
  const auto [part, attempt] = index.at(task);
  const SweepPlan& plan = plans[part];
  const GraspRecord record = run_grasp_attempt(plan.attempts[attempt], plan.physics);
  return to_json(record, sweep_record_context(parts[part].config, parts[part].angle_set,
                                              plan.poses[plan.attempt_pose[attempt]], task));
}

void SweepWork::check_stored(std::size_t task, const json& record) const {
  if (task >= index.size())
    throw std::runtime_error("the plan has no task " + std::to_string(task));
  const auto [part, in_part] = index[task];
  try {
    planned_record_from_json(record, {&parts[part].config, parts[part].angle_set, &plans[part]},
                             in_part, task, &plan_physics[part]);
  } catch (const RecordMismatch& e) {
    if (e.stated_physics.empty()) throw;
    throw std::runtime_error(std::string(e.what()) + "; \"physics\": " + e.stated_physics.dump() +
                             " in the request plans as they were run");
  }
}

std::vector<std::string> SweepWork::objects() const {
  std::vector<std::string> ids;
  for (const auto& object : held) ids.push_back(object->id);
  return ids;
}

std::unique_ptr<SweepWork> make_sweep_job(const proto::SweepRequest& request,
                                          const ObjectRegistry& registry, TaskPool& pool,
                                          const Limits& limits) {
  auto job = std::make_unique<SweepWork>();
  job->pool = &pool;
  job->request = request;
  if (request.paper == !request.objects.empty())
    refuse_params("give either 'objects' or 'paper': true");
  if (request.paper && !request.angles_deg.empty())
    refuse_params(
        "'angles_deg' cannot be combined with 'paper': the paper uses its 4- and 5-angle sets");
  if (!request.paper && (request.object_set != proto::SweepRequest{}.object_set || request.scaled ||
                         !request.paper_objects.empty()))
    refuse_params("'object_set', 'scaled' and 'paper_objects' go with 'paper': true");
  if (request.paper) {
    try {
      job->paper = paper_sweep_options(request, registry.context().objects_dir,
                                       registry.context().cache_dir, /*confined=*/true);
    } catch (const std::invalid_argument& e) {
      refuse_params(e.what());
    }
    std::vector<PaperSweep> probe(1);
    configure(probe, request);  // the overrides are checked now, applied in plan()
    return job;                 // its size is fixed by the paper's objects: at most 10 poses
  }
  PaperSweep part;
  part.angle_set = request.angles_deg.empty() ? AngleSet::four : AngleSet::custom;
  if (!request.angles_deg.empty()) part.config.angles_deg = request.angles_deg;
  for (std::size_t i = 0; i < request.objects.size(); ++i) {
    const proto::SweepObjectRequest& entry = request.objects[i];
    auto object = registry.get(entry.object);
    if (!object->is_mesh())
      refuse_params("objects[" + std::to_string(i) + "]: '" + object->id +
                    "' is a cloud; sweeps need a mesh object (model, mesh, primitive)");
    std::vector<Eigen::Matrix3f> poses;
    for (const auto& [roll, pitch, yaw] : entry.poses_rpy)
      poses.push_back(rpy_rotation(roll, pitch, yaw));
    if (poses.empty()) poses.push_back(Eigen::Matrix3f::Identity());
    SweepObject sweep_object{object->simulated,
                             *object->mesh,
                             poses,
                             std::vector<int>(poses.size(), entry.points_per_pose),
                             {}};
    part.config.objects.push_back(std::move(sweep_object));
    job->held.push_back(std::move(object));
  }
  job->parts.push_back(std::move(part));
  configure(job->parts, request);
  check_size(job->parts, limits);
  return job;
}

std::unique_ptr<SweepWork> make_sweep_job(const json& params, const ObjectRegistry& registry,
                                          TaskPool& pool, const Limits& limits) {
  proto::SweepRequest request;
  try {
    request = proto::request_from_json(proto::sweep_request_table(), params);
  } catch (const std::invalid_argument& e) {
    refuse_params(e.what());
  } catch (const json::exception& e) {
    refuse_params(std::string("a sweep parameter has the wrong type: ") + e.what());
  }
  return make_sweep_job(request, registry, pool, limits);
}

}  // namespace graspd::server
