// Sweeps: planning senses and samples the object, attempts run in parallel, and the records are
// identical for 1 and 2 threads and when repeated.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "physics/objects/object_library.h"
#include "physics/sweeps/sweep.h"
#include "physics/sweeps/sweep_shard.h"

namespace graspd {
namespace {

SweepConfig can_sweep() {
  const LoadedObject can = load_object("can", GRASPD_DATA_DIR "/objects");
  auto object = std::make_shared<SimulatedObject>();
  object->name = can.name;
  object->shape = decompose(can.mesh);
  object->mass_kg = 0.39;
  SweepConfig config;
  config.objects.push_back({object, can.mesh, {Eigen::Matrix3f::Identity()}, {3}, {}});
  config.camera.width = 320;
  config.camera.height = 240;
  return config;
}

bool same(const GraspRecord& a, const GraspRecord& b) {
  return a.outcome == b.outcome && a.reason == b.reason && a.point == b.point &&
         a.normal == b.normal && a.roll_deg == b.roll_deg && a.lifted_m == b.lifted_m &&
         a.grasp_depth_m == b.grasp_depth_m;
}

// The two plans attempt the same grasps in the same order.
void expect_same_attempts(const SweepPlan& a, const SweepPlan& b) {
  ASSERT_EQ(a.attempts.size(), b.attempts.size());
  EXPECT_EQ(a.attempt_pose, b.attempt_pose);
  for (std::size_t i = 0; i < a.attempts.size(); ++i) {
    EXPECT_EQ(a.attempts[i].point, b.attempts[i].point) << i;
    EXPECT_EQ(a.attempts[i].normal, b.attempts[i].normal) << i;
    EXPECT_EQ(a.attempts[i].roll_deg, b.attempts[i].roll_deg) << i;
    EXPECT_EQ(a.attempts[i].grasp_point, b.attempts[i].grasp_point) << i;
    EXPECT_EQ(a.attempts[i].cloud_index, b.attempts[i].cloud_index) << i;
    EXPECT_EQ(a.attempts[i].object_pose.translation, b.attempts[i].object_pose.translation) << i;
  }
}

TEST(Sweep, PlansSensesAndRunsDeterministically) {
  const SweepConfig config = can_sweep();
  const SweepPlan plan = plan_sweep(config, 2);
  ASSERT_EQ(plan.poses.size(), 1u);
  EXPECT_GT(plan.poses[0].cloud_points, 300u);
  EXPECT_GT(plan.poses[0].coverage.max_m, 0.0f);
  EXPECT_NEAR(plan.poses[0].settled.translation.z(), 1.015f, 0.005f);  // on the table top
  ASSERT_EQ(plan.attempts.size(), 3u * 4u);
  std::size_t streamed = 0;
  SweepCallbacks callbacks;
  callbacks.on_record = [&](std::size_t, const GraspRecord&) { ++streamed; };
  const auto one = run_sweep(plan, 1);
  const auto two = run_sweep(plan, 2, callbacks);
  const auto again = run_sweep(plan_sweep(config, 1), 2);
  EXPECT_EQ(streamed, plan.attempts.size());
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t i = 0; i < one.size(); ++i) {
    ASSERT_TRUE(one[i] && two[i] && again[i]);
    EXPECT_TRUE(same(*one[i], *two[i])) << "attempt " << i;
    EXPECT_TRUE(same(*one[i], *again[i])) << "attempt " << i;
  }
}

TEST(SweepShard, ShardsPartitionTheAttemptsAndRunOnlyTheirOwn) {
  for (const std::size_t total : {0u, 1u, 7u, 12u, 100u})
    for (const std::size_t count : {1u, 3u, 4u, 13u}) {
      std::vector<int> owners(total, 0);
      std::size_t held = 0;
      for (std::size_t index = 0; index < count; ++index) {
        const SweepShard shard{index, count};
        std::size_t mine = 0;
        for (std::size_t a = 0; a < total; ++a) mine += shard.holds(a), owners[a] += shard.holds(a);
        EXPECT_EQ(mine, shard.attempts_of(total)) << shard.text() << " of " << total;
        held += mine;
      }
      EXPECT_EQ(held, total);
      for (const int n : owners) EXPECT_EQ(n, 1);
    }
  const SweepPlan plan = plan_sweep(can_sweep(), 2);
  const SweepShard shard = parse_shard("1/3");
  SweepCallbacks callbacks;
  callbacks.selected = [&](std::size_t a) { return shard.holds(a); };
  std::size_t last_total = 0;
  callbacks.progress = [&](std::size_t, std::size_t total) { last_total = total; };
  const auto records = run_sweep(plan, 2, callbacks);
  const auto all = run_sweep(plan, 1);
  EXPECT_EQ(last_total, shard.attempts_of(plan.attempts.size()));
  for (std::size_t a = 0; a < records.size(); ++a) {
    EXPECT_EQ(records[a].has_value(), shard.holds(a)) << a;
    if (records[a]) {
      EXPECT_TRUE(same(*records[a], *all[a])) << a;
    }
  }
}

TEST(SweepShard, BadShardTextIsRefusedWithTheRule) {
  EXPECT_EQ(parse_shard("0/1").count, 1u);
  EXPECT_EQ(parse_shard("7/8").index, 7u);
  for (const char* bad :
       {"", "3", "1/", "/4", "4/4", "-1/4", "1/0", "a/4", "1/4x", "1 /4", "0/100001"})
    EXPECT_THROW(parse_shard(bad), std::invalid_argument) << bad;
}

TEST(SweepShard, PlanDigestFollowsWhatDecidesTheRecords) {
  const SweepConfig config = can_sweep();
  const SweepPlan plan = plan_sweep(config, 2);
  const std::uint64_t digest = plan_digest(plan, 0);
  EXPECT_EQ(plan_digest(plan_sweep(config, 1), 0), digest);  // whatever the thread count
  SweepPlan heavier = plan;
  heavier.physics.finger_force_n += 1.0;
  EXPECT_NE(plan_digest(heavier, 0), digest);
  EXPECT_NE(plan_digest(with_angles(plan, {0.0, 90.0}), 0), digest);
  SweepConfig higher = config;
  higher.support_height_m += 0.1;
  EXPECT_NE(plan_digest(plan_sweep(higher, 2), 0), digest);
  EXPECT_NE(plan_digest(plan, 1), digest);  // chained onto another prefix
}

TEST(Sweep, PosesPlannedOutOfOrderAssembleToTheSamePlan) {
  SweepConfig config = can_sweep();
  config.objects[0].start_orientations.push_back(
      Eigen::AngleAxisf(1.5707963f, Eigen::Vector3f::UnitX()).toRotationMatrix());
  config.objects[0].points_per_pose.push_back(2);
  const SweepPlan whole = plan_sweep(config, 1);
  const std::vector<PoseSlot> slots = pose_slots(config);
  ASSERT_EQ(slots.size(), 2u);
  std::vector<PosePlan> pieces(2);
  pieces[1] = plan_pose(config, slots, 1, 1);  // the second pose first, as a worker may
  pieces[0] = plan_pose(config, slots, 0, 2);
  expect_same_attempts(assemble_plan(config, std::move(pieces)), whole);
}

TEST(Sweep, AnotherAngleSetReusesThePlanAsReplanningWould) {
  SweepConfig config = can_sweep();
  config.objects[0].start_orientations.push_back(
      Eigen::AngleAxisf(1.5707963f, Eigen::Vector3f::UnitX()).toRotationMatrix());
  config.objects[0].points_per_pose.push_back(2);
  const SweepPlan four = plan_sweep(config, 2);
  config.angles_deg = angle_set(5);
  const SweepPlan replanned = plan_sweep(config, 2);
  const SweepPlan reused = with_angles(four, config.angles_deg);
  EXPECT_EQ(reused.attempts.size(), 5u * 5u);
  expect_same_attempts(reused, replanned);
  EXPECT_THROW(with_angles(four, {}), std::invalid_argument);
}

TEST(Sweep, SmoothingMovesTheSensedPointsBeforeTheirNormalsAndIsDeterministic) {
  SweepConfig config = can_sweep();
  config.camera.noise.enabled = true;
  const SweepPlan raw = plan_sweep(config, 2);
  config.smoothing = SmoothingParams{0.004f, 0.008f};
  const SweepPlan smooth = plan_sweep(config, 2);
  const PointCloud& a = *raw.poses[0].cloud;
  const PointCloud& b = *smooth.poses[0].cloud;
  ASSERT_EQ(a.size(), b.size());  // the same points seen, moved
  EXPECT_GT((a.points - b.points).cwiseAbs().maxCoeff(), 1e-4f);
  // Smoothing removes noise: the normals of neighbouring points agree better.
  const auto roughness = [](const PointCloud& c) {
    double sum = 0.0;
    for (Eigen::Index i = 1; i < c.normals.cols(); ++i)
      sum += 1.0 - std::abs(c.normals.col(i).dot(c.normals.col(i - 1)));
    return sum / static_cast<double>(c.normals.cols() - 1);
  };
  EXPECT_LT(roughness(b), roughness(a));
  const SweepPlan again = plan_sweep(config, 1);
  EXPECT_EQ(again.poses[0].cloud->points, b.points);
}

TEST(Sweep, CancellationStopsBetweenAttempts) {
  const SweepPlan plan = plan_sweep(can_sweep(), 1);
  std::atomic<bool> cancel{false};
  SweepCallbacks callbacks;
  callbacks.cancel = &cancel;
  callbacks.on_record = [&](std::size_t, const GraspRecord&) { cancel = true; };
  const auto records = run_sweep(plan, 1, callbacks);
  EXPECT_TRUE(records[0].has_value());
  for (std::size_t i = 1; i < records.size(); ++i) EXPECT_FALSE(records[i].has_value());
}

TEST(Sweep, BadConfigurations) {
  EXPECT_THROW(plan_sweep(SweepConfig{}), std::invalid_argument);
  SweepConfig mismatched = can_sweep();
  mismatched.objects[0].points_per_pose = {3, 3};
  EXPECT_THROW(plan_sweep(mismatched), std::invalid_argument);
  EXPECT_THROW(angle_set(6), std::invalid_argument);
  EXPECT_EQ(angle_set(5).size(), 5u);
}

}  // namespace
}  // namespace graspd
