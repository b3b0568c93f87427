// Every outcome reason produced on purpose: a box too heavy for the fingers slips on the lift
// (and holds with the grasp-fix model, whose weld carries it rigidly and still needs opposing
// contact to attach), a grip that held the lift gives way when the gripper
// turns upwards, the pads keep an off-centre grip from pivoting out, the shake throws what the
// reorientation kept, the arm's reach, and the parameter table itself.
#include <gtest/gtest.h>

#include "box_on_floor.h"

namespace graspd {
namespace {

GraspInput standing(const Eigen::Vector3f& size, double mass) {
  return testing::on_floor(testing::box_object(size, mass), size);
}

// The fingers alone must hold (success_model hold): what these tests are about. The default
// model, grasp_fix, attaches the object to the palm once the fingers oppose.
PhysicsParams fingers_alone() {
  PhysicsParams p;
  p.success_model = SuccessModel::hold;
  return p;
}

// A 1 kg bar, 3 × 3 × 20 cm, standing; grasped from the side (+x) `z_m` above its centre,
// closing horizontally (roll 0).
GraspRecord bar_grasp(float z_m, double force_n, PhysicsParams p = fingers_alone()) {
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

TEST(GraspOutcomes, AnAttachedObjectMovesWithThePalmAndMustEndOffTheSupport) {
  PhysicsParams fix;
  fix.success_model = SuccessModel::grasp_fix;
  const GraspRecord carried = bar_grasp(0.07f, 40.0, fix);
  ASSERT_TRUE(carried.attached) << what(carried);
  EXPECT_EQ(carried.outcome, GraspOutcome::success);
  EXPECT_NEAR(carried.lifted_m, fix.lift_height_m, 1e-6);  // attached while closing: rigidly up
  // Neither lifted nor carried nor turned, the welded bar still stands on the support at the
  // evaluation pose: not held, as the simulated hold would have judged it.
  fix.lift_height_m = 0.0;
  fix.carry_height_m = 0.0;
  fix.reorient = false;
  const GraspRecord grounded = bar_grasp(0.07f, 40.0, fix);
  EXPECT_TRUE(grounded.attached);
  EXPECT_EQ(grounded.reason, GraspReason::dropped_on_reorient) << what(grounded);
}

TEST(GraspOutcomes, TheGraspFixNeedsOpposingContactEvenWithoutWaiting) {
  PhysicsParams fix;
  fix.success_model = SuccessModel::grasp_fix;
  fix.grasp_fix_time_s = 0.0;
  GraspInput air = standing({0.03f, 0.03f, 0.2f}, 1.0);
  air.point = Eigen::Vector3f(0.3f, 0.3f, 0.2f);  // closes on nothing
  air.normal = Eigen::Vector3f::UnitZ();
  const GraspRecord r = run_grasp_attempt(air, fix);
  EXPECT_FALSE(r.attached);
  EXPECT_EQ(r.reason, GraspReason::nothing_grasped) << what(r);
  EXPECT_TRUE(bar_grasp(0.07f, 40.0, fix).attached);
}

TEST(GraspOutcomes, AGripThatHoldsTheLiftCanGiveWayWhenTheGripperTurnsUpwards) {
  // 6.5 N per finger carries the 1 kg bar up, but not through the turn (held 9 cm above its
  // centre, the turn's lever is long).
  const GraspRecord r = bar_grasp(0.09f, 6.5);
  EXPECT_EQ(r.reason, GraspReason::dropped_on_reorient) << what(r);
  EXPECT_GT(r.lifted_m, 0.08);
  PhysicsParams no_turn = fingers_alone();
  no_turn.reorient = false;  // carried up without turning, it stays
  EXPECT_EQ(bar_grasp(0.09f, 6.5, no_turn).outcome, GraspOutcome::success);
  EXPECT_EQ(bar_grasp(0.09f, 14.0).outcome, GraspOutcome::success);  // a firmer grip holds
}

TEST(GraspOutcomes, PadsResistTheObjectPivotingOutOfTheGrip) {
  // Held 9 cm above its centre, the bar's weight turns it about the contact normal; the pads'
  // torsional friction keeps it, point contacts do not.
  EXPECT_EQ(bar_grasp(0.09f, 10.0).outcome, GraspOutcome::success);
  PhysicsParams point_contacts = fingers_alone();
  point_contacts.finger_spinning_friction_m = 0.0;
  point_contacts.finger_rolling_friction_m = 0.0;
  const GraspRecord r = bar_grasp(0.09f, 10.0, point_contacts);
  EXPECT_EQ(r.outcome, GraspOutcome::failed) << what(r);
  EXPECT_EQ(r.physics.finger_spinning_friction_m, 0.0);
}

TEST(GraspOutcomes, TheOptionalShakeThrowsWhatTheReorientationKept) {
  EXPECT_EQ(bar_grasp(0.07f, 10.0).outcome, GraspOutcome::success);
  PhysicsParams shake = fingers_alone();
  shake.shake = true;
  const GraspRecord r = bar_grasp(0.07f, 10.0, shake);
  EXPECT_EQ(r.reason, GraspReason::dropped_on_shake) << what(r);
  EXPECT_TRUE(r.physics.shake);
}

TEST(GraspOutcomes, AWristBeyondTheArmsReachIsUnfeasibleOnlyWhenAsked) {
  PhysicsParams far = fingers_alone();
  far.shoulder_x_m = -2.5;  // the robot stands 2.5 m away
  EXPECT_EQ(bar_grasp(0.07f, 40.0, far).outcome, GraspOutcome::success);
  far.reach_check = true;
  const GraspRecord r = bar_grasp(0.07f, 40.0, far);
  EXPECT_EQ(r.outcome, GraspOutcome::unfeasible);
  EXPECT_EQ(r.reason, GraspReason::out_of_reach);
  PhysicsParams near = fingers_alone();
  near.reach_check = true;
  near.shoulder_x_m = 0.6;  // the robot on the side the gripper comes from
  EXPECT_EQ(bar_grasp(0.07f, 40.0, near).outcome, GraspOutcome::success);
}

}  // namespace
}  // namespace graspd
