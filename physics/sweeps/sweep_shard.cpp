// sweep_shard.cpp — shard parsing and the plan digest.
#include "physics/sweeps/sweep_shard.h"

#include <charconv>
#include <set>
#include <stdexcept>
#include <variant>

#include "core/common/fnv1a.h"

namespace graspd {
namespace {

constexpr std::size_t kMaxShards = 100000;

template <class T>
std::uint64_t hash_value(const T& value, std::uint64_t hash) {
  return fnv1a(&value, sizeof value, hash);
}

std::uint64_t hash_pose(const RigidPose& pose, std::uint64_t hash) {
  hash = fnv1a(pose.rotation.data(), sizeof(float) * 9, hash);
  return fnv1a(pose.translation.data(), sizeof(float) * 3, hash);
}

std::uint64_t hash_object(const SimulatedObject& object, std::uint64_t hash) {
  hash = fnv1a(object.name + '\0', hash);
  hash = hash_value(object.mass_kg, hash);
  hash = hash_value(object.friction, hash);
  if (object.mass_properties) {
    hash = fnv1a(object.mass_properties->centre_m.data(), sizeof(float) * 3, hash);
    hash = fnv1a(object.mass_properties->inertia_per_kg_m2.data(), sizeof(double) * 9, hash);
  }
  for (const Eigen::Matrix3Xf& hull : object.shape.hulls) {
    hash = hash_value(hull.cols(), hash);
    hash = fnv1a(hull.data(), sizeof(float) * static_cast<std::size_t>(hull.size()), hash);
  }
  return hash;
}

}  // namespace

SweepShard parse_shard(const std::string& text) {
  const auto fail = [&](const std::string& why) {
    return std::invalid_argument("shard '" + text + "': " + why);
  };
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) throw fail("give INDEX/COUNT, such as 0/8");
  SweepShard shard;
  const auto number = [&](std::size_t from, std::size_t to, std::size_t& out) {
    const char* first = text.data() + from;
    const char* last = text.data() + to;
    const auto [end, error] = std::from_chars(first, last, out);
    return first != last && error == std::errc() && end == last;
  };
  if (!number(0, slash, shard.index) || !number(slash + 1, text.size(), shard.count))
    throw fail("INDEX and COUNT must be whole numbers, such as 0/8");
  if (shard.count < 1 || shard.count > kMaxShards)
    throw fail("COUNT must be 1 … " + std::to_string(kMaxShards));
  if (shard.index >= shard.count)
    throw fail("INDEX counts from 0, so it must be below COUNT (" + std::to_string(shard.count) +
               ")");
  return shard;
}

std::uint64_t plan_digest(const SweepPlan& plan, std::uint64_t hash) {
  for (const PhysicsField& field : physics_fields()) {
    hash = fnv1a(std::string(field.name) + '\0', hash);
    hash = hash_value(field.get_raw(plan.physics, 0), hash);
  }
  std::set<const SimulatedObject*> objects;
  hash = hash_value(plan.attempts.size(), hash);
  for (std::size_t i = 0; i < plan.attempts.size(); ++i) {
    const GraspInput& in = plan.attempts[i];
    if (in.object && objects.insert(in.object.get()).second) hash = hash_object(*in.object, hash);
    hash = fnv1a((in.object ? in.object->name : std::string()) + '\0', hash);
    hash = hash_pose(in.object_pose, hash);
    hash = hash_value(in.support_height_m, hash);
    hash = fnv1a(in.point.data(), sizeof(float) * 3, hash);
    hash = fnv1a(in.normal.data(), sizeof(float) * 3, hash);
    hash = hash_value(in.roll_deg, hash);
    hash = hash_value(in.grasp_point, hash);
    hash = hash_value(in.cloud_index, hash);
    const PlannedPose& pose = plan.poses.at(plan.attempt_pose.at(i));
    hash = hash_value(pose.pose_index, hash);
    hash = fnv1a(pose.pose_name + '\0', hash);
  }
  return hash;
}

std::uint64_t sweep_digest(const SweepConfig& config, AngleSet angle_set, const SweepPlan& plan,
                           std::uint64_t hash) {
  const std::string settings = std::string(to_string(angle_set)) + '/' +
                               std::to_string(config.seed) + '/' +
                               (config.camera.noise.enabled ? "noise/" : "/") + config.object_set +
                               '/' + to_string(config.sampler) + '\0';
  return plan_digest(plan, fnv1a(settings, hash));
}

}  // namespace graspd
