// sweep.cpp — planning (settle, sense, sample) and the parallel attempt loop.
#include "physics/sweeps/sweep.h"

#include <Eigen/Geometry>
#include <exception>
#include <mutex>
#include <stdexcept>

#include "core/common/parallel.h"
#include "physics/objects/object_library.h"
#include "physics/objects/primitives.h"

namespace graspd {

std::vector<double> angle_set(int count) {
  if (count == 4) return {0.0, 45.0, 90.0, 135.0};
  if (count == 5) return {0.0, 36.0, 72.0, 108.0, 144.0};
  throw std::invalid_argument("the paper's angle sets have 4 or 5 angles, not " +
                              std::to_string(count));
}

namespace {
constexpr std::pair<AngleSet, const char*> kAngleSetNames[] = {
    {AngleSet::four, "4"}, {AngleSet::five, "5"}, {AngleSet::custom, "custom"}};
}  // namespace

const char* to_string(AngleSet set) {
  for (const auto& [value, name] : kAngleSetNames)
    if (value == set) return name;
  return "custom";
}

std::optional<AngleSet> parse_angle_set(std::string_view name) {
  for (const auto& [value, text] : kAngleSetNames)
    if (name == text) return value;
  return std::nullopt;
}

SweepObject sweep_object(const std::string& name_or_path, const std::string& objects_dir,
                         const std::string& cache_dir, std::vector<Eigen::Matrix3f> orientations,
                         std::vector<int> points_per_pose) {
  const LoadedObject loaded = load_object(name_or_path, objects_dir);
  return {simulated_object(loaded.name, loaded.mesh, loaded.model.mass_kg,
                           loaded.model.collisions.empty() ? 1.0 : loaded.model.collisions[0].mu,
                           cache_dir, loaded.convex_parts, loaded.mass_properties),
          loaded.mesh,
          std::move(orientations),
          std::move(points_per_pose),
          {}};
}

std::shared_ptr<SimulatedObject> simulated_object(
    const std::string& name, const TriangleMesh& mesh, std::optional<double> mass_kg,
    double friction, const std::string& cache_dir,
    const std::vector<Eigen::Matrix3Xf>& convex_parts,
    const std::optional<MassProperties>& mass_properties) {
  auto object = std::make_shared<SimulatedObject>();
  object->name = name;
  object->shape =
      convex_parts.empty() ? decompose(mesh, {}, cache_dir) : supplied_pieces(convex_parts);
  object->mass_kg = mass_kg && *mass_kg > 0 ? *mass_kg : 0.7;
  object->friction = friction;
  object->mass_properties = mass_properties;
  return object;
}

const char* to_string(GraspSampler sampler) {
  return sampler == GraspSampler::labels ? "labels" : "kmeans";
}

std::vector<PoseSlot> pose_slots(const SweepConfig& config) {
  if (config.objects.empty()) throw std::invalid_argument("sweep: no objects");
  if (config.angles_deg.empty()) throw std::invalid_argument("sweep: no roll angles");
  for (const double a : config.angles_deg)
    if (!std::isfinite(a)) throw std::invalid_argument("sweep: non-finite roll angle");
  std::vector<PoseSlot> slots;
  for (std::size_t o = 0; o < config.objects.size(); ++o) {
    const SweepObject& entry = config.objects[o];
    if (!entry.object) throw std::invalid_argument("sweep: an object is missing");
    if (entry.start_orientations.size() != entry.points_per_pose.size() ||
        entry.start_orientations.empty())
      throw std::invalid_argument("sweep: '" + entry.object->name +
                                  "' needs one grasp-point count per start pose");
    if (!entry.pose_names.empty() && entry.pose_names.size() != entry.start_orientations.size())
      throw std::invalid_argument("sweep: '" + entry.object->name + "' needs one name per pose");
    for (std::size_t pose = 0; pose < entry.start_orientations.size(); ++pose)
      slots.push_back({o, pose});
  }
  return slots;
}

PosePlan plan_pose(const SweepConfig& config, const std::vector<PoseSlot>& slots, std::size_t slot,
                   int threads) {
  const SweepObject& entry = config.objects.at(slots.at(slot).object);
  const std::size_t pose = slots[slot].pose;
  // The support as the attempts model it (World::add_support): a 4 m slab with its top at the
  // support height.
  PlacedMesh support{box_mesh({4.0f, 4.0f, 0.1f}), {}};
  support.pose.translation =
      Eigen::Vector3f(0.0f, 0.0f, static_cast<float>(config.support_height_m) - 0.05f);
  PosePlan out;
  PlannedPose& planned = out.pose;
  planned.object = entry.object->name;
  planned.pose_index = static_cast<int>(pose);
  planned.pose_name = entry.pose_names.empty() ? std::to_string(pose) : entry.pose_names[pose];
  const RigidPose start = resting_pose(entry.mesh, entry.start_orientations[pose], 0.0f, 0.0f,
                                       static_cast<float>(config.support_height_m), 0.001f);
  planned.settled = settle_object(*entry.object, start, config.support_height_m, config.physics);

  // Sense the settled object and keep the points that lie on it (above the support).
  const TriangleMesh placed =
      transformed(entry.mesh, planned.settled.rotation, planned.settled.translation);
  const Eigen::Vector3f centre = placed.vertices.rowwise().mean();
  CameraPose camera;
  camera.look_at = centre;
  camera.position = centre + config.camera_offset;
  const DepthCamera sensor({support, {entry.mesh, planned.settled}});
  PointCloud view = sensor.capture(camera, config.camera, threads);
  const Eigen::Vector3f low = placed.vertices.rowwise().minCoeff().array() - 0.01f;
  const Eigen::Vector3f high = placed.vertices.rowwise().maxCoeff().array() + 0.01f;
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < view.points.cols(); ++i) {
    const Eigen::Vector3f q = view.points.col(i);
    if (q.z() > config.support_height_m + 0.003 && (q.array() >= low.array()).all() &&
        (q.array() <= high.array()).all())
      keep.push_back(i);
  }
  if (keep.size() < 10)
    throw std::runtime_error("sweep: the camera sees almost nothing of '" + entry.object->name +
                             "' in pose " + std::to_string(pose));
  PointCloud on_object;
  on_object.points = view.points(Eigen::all, keep);
  on_object.sensor_origin = view.sensor_origin;
  if (config.smoothing) on_object = gaussian_smooth(on_object, *config.smoothing, threads);
  estimate_normals(on_object, config.normals, threads);
  // The sampling seed depends on the slot only, so that poses plan independently.
  const std::uint64_t seed = config.seed * 1000003u + slot;
  std::vector<GraspPoint> points;
  if (config.sampler == GraspSampler::labels) {
    LabelGraspPointParams labels = config.labels;
    labels.seed = seed;
    points = sample_grasp_points_by_labels(on_object, labels, threads).points;
  } else {
    GraspPointParams sampling;
    sampling.count = entry.points_per_pose[pose];
    sampling.normal_weight_m = config.normal_weight_m;
    sampling.seed = seed;
    points = grasp_points_at(on_object, sample_grasp_points(on_object, sampling));
  }
  planned.cloud_points = on_object.size();
  planned.grasp_points = points.size();
  planned.coverage = grasp_point_coverage(on_object, points);
  for (std::size_t g = 0; g < points.size(); ++g)
    for (const double roll : config.angles_deg) {
      GraspInput in;
      in.object = entry.object;
      in.object_pose = planned.settled;
      in.support_height_m = config.support_height_m;
      in.point = points[g].position;
      in.normal = points[g].normal;
      in.roll_deg = roll;
      in.grasp_point = static_cast<int>(g);
      in.cloud_index = points[g].nearest;
      out.attempts.push_back(in);
    }
  planned.cloud = std::make_shared<const PointCloud>(std::move(on_object));
  return out;
}

SweepPlan assemble_plan(const SweepConfig& config, std::vector<PosePlan> poses) {
  SweepPlan plan;
  plan.physics = config.physics;
  for (PosePlan& pose : poses) {
    const std::size_t slot = plan.poses.size();
    plan.poses.push_back(pose.pose);
    for (GraspInput& attempt : pose.attempts) {
      plan.attempts.push_back(std::move(attempt));
      plan.attempt_pose.push_back(slot);
    }
  }
  return plan;
}

SweepPlan plan_sweep(const SweepConfig& config, int threads) {
  const std::vector<PoseSlot> slots = pose_slots(config);
  std::vector<PosePlan> poses;
  for (std::size_t slot = 0; slot < slots.size(); ++slot)
    poses.push_back(plan_pose(config, slots, slot, threads));
  return assemble_plan(config, std::move(poses));
}

SweepPlan with_angles(const SweepPlan& plan, const std::vector<double>& angles_deg) {
  if (angles_deg.empty()) throw std::invalid_argument("sweep: no roll angles");
  for (const double a : angles_deg)
    if (!std::isfinite(a)) throw std::invalid_argument("sweep: non-finite roll angle");
  SweepPlan out;
  out.poses = plan.poses;
  out.physics = plan.physics;
  // Attempts come pose by pose, point by point; the first attempt of each point stands for it.
  for (std::size_t i = 0; i < plan.attempts.size(); ++i) {
    const GraspInput& first = plan.attempts[i];
    if (i > 0 && plan.attempt_pose[i - 1] == plan.attempt_pose[i] &&
        plan.attempts[i - 1].grasp_point == first.grasp_point)
      continue;
    for (const double roll : angles_deg) {
      GraspInput attempt = first;
      attempt.roll_deg = roll;
      out.attempts.push_back(std::move(attempt));
      out.attempt_pose.push_back(plan.attempt_pose[i]);
    }
  }
  return out;
}

std::vector<std::optional<GraspRecord>> run_sweep(const SweepPlan& plan, int threads,
                                                  const SweepCallbacks& callbacks) {
  std::vector<std::size_t> selected;
  for (std::size_t i = 0; i < plan.attempts.size(); ++i)
    if (!callbacks.selected || callbacks.selected(i)) selected.push_back(i);
  const auto total = static_cast<std::int64_t>(selected.size());
  std::vector<std::optional<GraspRecord>> records(plan.attempts.size());
  std::mutex report;
  std::size_t done = 0;
  std::exception_ptr failure;
#pragma omp parallel for num_threads(resolve_thread_count(threads)) schedule(dynamic, 1)
  for (std::int64_t k = 0; k < total; ++k) {
    if ((callbacks.cancel && callbacks.cancel->load()) || failure) continue;
    const std::size_t i = selected[static_cast<std::size_t>(k)];
    try {
      GraspRecord record = run_grasp_attempt(plan.attempts[i], plan.physics);
      std::lock_guard<std::mutex> lock(report);
      records[i] = record;
      ++done;
      if (callbacks.on_record) callbacks.on_record(i, record);
      if (callbacks.progress) callbacks.progress(done, selected.size());
    } catch (...) {  // exceptions must not cross the OpenMP region
      std::lock_guard<std::mutex> lock(report);
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
  return records;
}

}  // namespace graspd
