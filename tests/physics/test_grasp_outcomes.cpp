// Every outcome reason produced on purpose: a box too heavy for the fingers slips on the lift
// (and holds with the grasp-fix model), a tall bar held near its top swings out when the
// gripper turns upwards, the shake throws what the reorientation kept, the arm's reach, and
// the parameter table itself.
#include <gtest/gtest.h>

#include "objects/primitives.h"
#include "simulation/grasp_attempt.h"

namespace graspd {
namespace {

std::shared_ptr<const SimulatedObject> box(const Eigen::Vector3f& size, double mass) {
  auto object = std::make_shared<SimulatedObject>();
  object->name = "box";
  object->shape = decompose(box_mesh(size));
  object->mass_kg = mass;
  return object;
}

GraspInput standing(const Eigen::Vector3f& size, double mass) {
  GraspInput in;
  in.object = box(size, mass);
  in.object_pose.translation = Eigen::Vector3f(0, 0, size.z() / 2 + 0.0005f);
  in.object_pose = settle_object(*in.object, in.object_pose, 0.0);
  return in;
}

// A 1 kg bar, 3 × 3 × 20 cm, standing; grasped from the side (+x) `z_m` above its centre,
// closing horizontally (roll 0).
GraspRecord bar_grasp(float z_m, double force_n, PhysicsParams p = {}) {
  const GraspInput base = standing({0.03f, 0.03f, 0.2f}, 1.0);
  GraspInput in = base;
  in.point = base.object_pose.translation + Eigen::Vector3f(0.015f, 0.0f, z_m);
  in.normal = Eigen::Vector3f::UnitX();
  p.finger_force_n = force_n;
  return run_grasp_attempt(in, p);
}

std::string what(const GraspRecord& r) {
  return std::string(to_string(r.outcome)) + "/" + to_string(r.reason);
}

TEST(GraspOutcomes, TooLittleForceSlipsOnTheLiftAndTheGraspFixHoldsIt) {
  const GraspRecord weak = bar_grasp(0.07f, 5.0);
  EXPECT_EQ(weak.reason, GraspReason::slipped_on_lift) << what(weak);
  EXPECT_FALSE(weak.attached);
  PhysicsParams fix;
  fix.success_model = SuccessModel::grasp_fix;
  const GraspRecord fixed = bar_grasp(0.07f, 5.0, fix);
  EXPECT_EQ(fixed.outcome, GraspOutcome::success) << what(fixed);
  EXPECT_TRUE(fixed.attached);
  EXPECT_EQ(fixed.physics.success_model, SuccessModel::grasp_fix);
}

TEST(GraspOutcomes, HeldNearItsTopTheBarSwingsOutWhenTheGripperTurnsUpwards) {
  const GraspRecord r = bar_grasp(0.08f, 10.0);
  EXPECT_EQ(r.reason, GraspReason::dropped_on_reorient) << what(r);
  PhysicsParams no_turn;
  no_turn.reorient = false;
  EXPECT_EQ(bar_grasp(0.08f, 10.0, no_turn).outcome, GraspOutcome::success);
}

TEST(GraspOutcomes, TheOptionalShakeThrowsWhatTheReorientationKept) {
  EXPECT_EQ(bar_grasp(0.07f, 10.0).outcome, GraspOutcome::success);
  PhysicsParams shake;
  shake.shake = true;
  const GraspRecord r = bar_grasp(0.07f, 10.0, shake);
  EXPECT_EQ(r.reason, GraspReason::dropped_on_shake) << what(r);
  EXPECT_TRUE(r.physics.shake);
}

TEST(GraspOutcomes, AWristBeyondTheArmsReachIsUnfeasibleOnlyWhenAsked) {
  PhysicsParams far;
  far.shoulder_x_m = -2.5;  // the robot stands 2.5 m away
  EXPECT_EQ(bar_grasp(0.07f, 40.0, far).outcome, GraspOutcome::success);
  far.reach_check = true;
  const GraspRecord r = bar_grasp(0.07f, 40.0, far);
  EXPECT_EQ(r.outcome, GraspOutcome::unfeasible);
  EXPECT_EQ(r.reason, GraspReason::out_of_reach);
  PhysicsParams near;
  near.reach_check = true;
  near.shoulder_x_m = 0.6;  // the robot on the side the gripper comes from
  EXPECT_EQ(bar_grasp(0.07f, 40.0, near).outcome, GraspOutcome::success);
}

}  // namespace
}  // namespace graspd
