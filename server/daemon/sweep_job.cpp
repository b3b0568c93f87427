// sweep_job.cpp — see sweep_job.h.
#include "daemon/sweep_job.h"

#include <Eigen/Geometry>
#include <cmath>

#include "common/grasp_record_json.h"
#include "proto/jsonrpc.h"
#include "sweeps/sweep.h"

namespace graspd::server {
namespace {

using nlohmann::json;
using proto::ErrorCode;
using proto::RpcError;

[[noreturn]] void bad(const std::string& message) {
  throw RpcError(ErrorCode::invalid_params, message);
}

double number(const json& v, const std::string& what) {
  if (!v.is_number()) bad(what + " must be a number");
  return v.get<double>();
}

// The physics parameters a client may override, with their allowed ranges.
void apply_physics(const json& overrides, PhysicsParams& p) {
  struct Field {
    const char* name;
    double* value;
    double min, max;
  };
  const Field fields[] = {
      {"time_step_s", &p.time_step_s, 1e-4, 0.02},
      {"gravity_mps2", &p.gravity_mps2, 0.0, 100.0},
      {"max_opening_m", &p.max_opening_m, 0.01, 0.5},
      {"finger_length_m", &p.finger_length_m, 0.01, 0.3},
      {"finger_mass_kg", &p.finger_mass_kg, 0.001, 5.0},
      {"finger_force_n", &p.finger_force_n, 0.1, 1000.0},
      {"finger_speed_mps", &p.finger_speed_mps, 0.001, 2.0},
      {"finger_friction", &p.finger_friction, 0.0, 10.0},
      {"grasp_depth_m", &p.grasp_depth_m, 0.001, 0.3},
      {"lift_height_m", &p.lift_height_m, 0.0, 1.0},
      {"shake_amplitude_deg", &p.shake_amplitude_deg, 0.0, 90.0},
      {"shake_frequency_hz", &p.shake_frequency_hz, 0.0, 20.0},
      {"shake_time_s", &p.shake_time_s, 0.0, 10.0},
      {"hold_time_s", &p.hold_time_s, 0.0, 10.0},
      {"support_friction", &p.support_friction, 0.0, 10.0},
  };
  for (const auto& [key, value] : overrides.items()) {
    if (key == "solver_iterations") {
      if (!value.is_number_integer() || value.get<int>() < 1 || value.get<int>() > 1000)
        bad("physics.solver_iterations must be an integer in 1…1000");
      p.solver_iterations = value.get<int>();
      continue;
    }
    const auto* field = std::find_if(std::begin(fields), std::end(fields),
                                     [&](const Field& f) { return key == f.name; });
    if (field == std::end(fields)) {
      std::string known = "solver_iterations";
      for (const Field& f : fields) known += std::string(", ") + f.name;
      bad("physics." + key + " is not an adjustable parameter (known: " + known + ")");
    }
    const double v = number(value, "physics." + key);
    if (v < field->min || v > field->max)
      bad("physics." + key + " must be in " + std::to_string(field->min) + "…" +
          std::to_string(field->max));
    *field->value = v;
  }
}

Eigen::Matrix3f rpy(const json& pose, const std::string& what) {
  if (!pose.is_array() || pose.size() != 3) bad(what + " must be [roll, pitch, yaw] in radians");
  const double r = number(pose[0], what), p = number(pose[1], what), y = number(pose[2], what);
  return (Eigen::AngleAxisd(y, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()))
      .toRotationMatrix()
      .cast<float>();
}

// Applies seed, noise and physics overrides to every part.
void configure(std::vector<PaperSweep>& parts, const json& params) {
  for (PaperSweep& part : parts) {
    SweepConfig& config = part.config;
    config.seed = params.value("seed", std::uint64_t{1});
    config.camera.noise.enabled = params.value("noise", false);
    config.camera.noise.seed = config.seed;
    if (params.contains("physics")) apply_physics(params["physics"], config.physics);
  }
}

class SweepJob : public JobWork {
 public:
  json params;
  TaskPool* pool = nullptr;
  std::string objects_dir, cache_dir;
  bool paper = false;  // the parts are loaded when planning: loading the stock objects is slow
  std::vector<PaperSweep> parts;
  std::vector<std::shared_ptr<const StoredObject>> held;  // keeps meshes and bodies alive
  std::vector<SweepPlan> plans;
  std::vector<std::pair<std::size_t, std::size_t>> index;  // task → (part, attempt)

  std::size_t plan() override {
    if (paper) {
      parts = paper_sweeps(objects_dir, cache_dir);
      configure(parts, params);
    }
    // Every pose of every part is one piece of planning; they run on all workers.
    std::vector<std::vector<PoseSlot>> slots;
    std::vector<std::pair<std::size_t, std::size_t>> pieces;  // (part, slot)
    for (std::size_t part = 0; part < parts.size(); ++part) {
      slots.push_back(pose_slots(parts[part].config));
      for (std::size_t slot = 0; slot < slots.back().size(); ++slot)
        pieces.emplace_back(part, slot);
    }
    std::vector<PosePlan> planned(pieces.size());
    pool->run_shared(
        pieces.size(),
        [&](std::size_t i) {
          const auto [part, slot] = pieces[i];
          planned[i] = plan_pose(parts[part].config, slots[part], slot, /*threads=*/1);
        },
        /*interactive=*/false);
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

  json run(std::size_t task) override {
    const auto [part, attempt] = index.at(task);
    const SweepPlan& plan = plans[part];
    const GraspRecord record = run_grasp_attempt(plan.attempts[attempt], plan.physics);
    return to_json(record, plan.poses[plan.attempt_pose[attempt]].pose_index,
                   parts[part].angle_set_name);
  }

  [[nodiscard]] std::vector<std::string> objects() const override {
    std::vector<std::string> ids;
    for (const auto& object : held) ids.push_back(object->id);
    return ids;
  }
};

}  // namespace

std::unique_ptr<JobWork> make_sweep_job(const json& params, const ObjectRegistry& registry,
                                        TaskPool& pool) {
  auto job = std::make_unique<SweepJob>();
  job->pool = &pool;
  const bool paper = params.value("paper", false);
  if (paper == params.contains("objects")) bad("give either 'objects' or 'paper': true");
  if (paper) {
    try {
      job->parts = paper_sweeps(registry.context().objects_dir, registry.context().cache_dir);
    } catch (const std::exception& e) {
      throw RpcError(ErrorCode::internal_error,
                     std::string("the stock objects cannot be loaded: ") + e.what());
    }
  } else {
    PaperSweep part;
    part.angle_set_name = "custom";
    if (params.contains("angles_deg")) {
      part.config.angles_deg.clear();
      for (const json& a : params["angles_deg"]) {
        if (std::abs(a.get<double>()) > 360.0) bad("'angles_deg' entries must be in -360…360");
        part.config.angles_deg.push_back(a.get<double>());
      }
    } else {
      part.angle_set_name = "4";
    }
    const json& entries = params["objects"];
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const json& entry = entries[i];
      const std::string where = "objects[" + std::to_string(i) + "]";
      for (const auto& [key, _] : entry.items())
        if (key != "object" && key != "poses" && key != "points_per_pose")
          bad(where + "." + key + " is not known (object, poses, points_per_pose)");
      if (!entry.contains("object") || !entry["object"].is_string())
        bad(where + ".object must be an object id");
      auto object = registry.get(entry["object"].get<std::string>());
      if (!object->is_mesh())
        bad(where + ": '" + object->id +
            "' is a cloud; sweeps need a mesh object (model, mesh, primitive)");
      std::vector<Eigen::Matrix3f> poses;
      if (entry.contains("poses")) {
        if (!entry["poses"].is_array() || entry["poses"].empty() || entry["poses"].size() > 64)
          bad(where + ".poses must be a list of 1…64 [roll, pitch, yaw]");
        for (std::size_t k = 0; k < entry["poses"].size(); ++k)
          poses.push_back(rpy(entry["poses"][k], where + ".poses[" + std::to_string(k) + "]"));
      } else {
        poses.push_back(Eigen::Matrix3f::Identity());
      }
      const json points = entry.value("points_per_pose", json(5));
      if (!points.is_number_integer() || points.get<std::int64_t>() < 1 ||
          points.get<std::int64_t>() > 1000)
        bad(where + ".points_per_pose must be an integer in 1…1000");
      SweepObject sweep_object{object->simulated, *object->mesh, poses,
                               std::vector<int>(poses.size(), points.get<int>())};
      part.config.objects.push_back(std::move(sweep_object));
      job->held.push_back(std::move(object));
    }
    job->parts.push_back(std::move(part));
  }
  configure(job->parts, params);
  return job;
}

}  // namespace graspd::server
