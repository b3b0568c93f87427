// given_grasps.cpp — see given_grasps.h. The pose is planned as a one-point k-means sweep would
// plan it (which senses the cloud), then the planned attempt is the template of the user's.
#include "server/experiment/given_grasps.h"

#include <limits>
#include <stdexcept>

#include "server/experiment/experiment_setup.h"

namespace graspd {
namespace {

// The cloud indices the request names: its points, or the sensed point nearest each triple.
std::vector<std::uint32_t> chosen_points(const proto::ExecuteRequest& request,
                                         const PointCloud& cloud) {
  std::vector<std::uint32_t> out;
  const auto size = static_cast<std::int64_t>(cloud.size());
  for (const std::int64_t index : request.points) {
    if (index < 0 || index >= size)
      throw std::invalid_argument("'points': " + std::to_string(index) +
                                  " is not a point of the sensed cloud (0…" +
                                  std::to_string(size - 1) + ")");
    out.push_back(static_cast<std::uint32_t>(index));
  }
  for (std::size_t t = 0; t + 2 < request.coordinates.size(); t += 3) {
    const Eigen::Vector3f wanted(static_cast<float>(request.coordinates[t]),
                                 static_cast<float>(request.coordinates[t + 1]),
                                 static_cast<float>(request.coordinates[t + 2]));
    Eigen::Index nearest = 0;
    (cloud.points.colwise() - wanted).colwise().squaredNorm().minCoeff(&nearest);
    out.push_back(static_cast<std::uint32_t>(nearest));
  }
  return out;
}

void check(const proto::ExecuteRequest& request) {
  if (request.object.empty()) throw std::invalid_argument("'object' names no object");
  if (request.points.empty() == request.coordinates.empty())
    throw std::invalid_argument("give the grasps as 'points' or as 'coordinates' (one of them)");
  if (request.coordinates.size() % 3 != 0)
    throw std::invalid_argument("'coordinates' must be x,y,z triples");
  if (request.angles_deg.empty()) throw std::invalid_argument("'angles_deg' names no roll");
}

}  // namespace

ExecutedGrasps execute_grasps(const proto::ExecuteRequest& request, const std::string& objects_dir,
                              const std::string& cache_dir, int threads, bool confined,
                              std::vector<std::string>* notes) {
  check(request);
  PaperSweep sweep =
      four_roll_paper_sweep(proto::execute_sweep(request), objects_dir, cache_dir, confined, notes);
  SweepConfig& config = sweep.config;
  if (config.objects.size() != 1)
    throw std::invalid_argument("'object' must name one object, not a set of " +
                                std::to_string(config.objects.size()));
  config.sampler = GraspSampler::kmeans;
  SweepObject& object = config.objects.front();
  object.points_per_pose.assign(object.start_orientations.size(), 1);
  ExecutedGrasps out;
  for (std::size_t i = 0; i < object.start_orientations.size(); ++i)
    out.pose_names.push_back(object.pose_names.empty() ? std::to_string(i) : object.pose_names[i]);
  std::size_t pose = 0;
  if (!request.pose.empty()) {
    while (pose < out.pose_names.size() && out.pose_names[pose] != request.pose) ++pose;
    if (pose == out.pose_names.size()) {
      std::string known;
      for (const std::string& name : out.pose_names) known += (known.empty() ? "" : ", ") + name;
      throw std::invalid_argument("'pose': " + object.object->name + " has no pose '" +
                                  request.pose + "' (" + known + ")");
    }
  }
  const std::vector<PoseSlot> slots = pose_slots(config);
  const PosePlan planned = plan_pose(config, slots, pose, threads);
  out.pose = planned.pose;
  const PointCloud& cloud = *planned.pose.cloud;
  SweepPlan plan;
  plan.physics = config.physics;
  plan.poses.push_back(planned.pose);
  const std::vector<std::uint32_t> points = chosen_points(request, cloud);
  for (const std::uint32_t p : points)
    if (!cloud.normals.col(p).allFinite())
      throw std::invalid_argument("point " + std::to_string(p) +
                                  " of the sensed cloud has no normal estimate to approach along");
  for (std::size_t g = 0; g < points.size(); ++g)
    for (const double roll : request.angles_deg) {
      GraspInput in = planned.attempts.front();  // the object, its settled pose, the support
      in.point = cloud.points.col(points[g]);
      in.normal = cloud.normals.col(points[g]);
      in.roll_deg = roll;
      in.grasp_point = static_cast<int>(g);
      in.cloud_index = points[g];
      plan.attempts.push_back(in);
      plan.attempt_pose.push_back(0);
    }
  for (std::optional<GraspRecord>& record : run_sweep(plan, threads)) {
    RecordContext context =
        sweep_record_context(config, sweep.angle_set, planned.pose, out.records.size());
    context.sampler = "given";
    context.angle_set = AngleSet::custom;  // the user's rolls
    out.contexts.push_back(context);
    out.records.push_back(std::move(*record));
  }
  return out;
}

nlohmann::json executed_json(const ExecutedGrasps& executed) {
  nlohmann::json records = nlohmann::json::array();
  for (std::size_t i = 0; i < executed.records.size(); ++i)
    records.push_back(to_json(executed.records[i], executed.contexts[i]));
  return {{"object", executed.pose.object},
          {"pose", executed.pose.pose_name},
          {"poses", executed.pose_names},
          {"cloud_points", executed.pose.cloud->size()},
          {"records", records}};
}

}  // namespace graspd
