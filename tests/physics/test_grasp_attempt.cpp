// One grasp attempt: the canonical cases (a box held and lifted, closing on air, a pre-grasp
// inside the table, a grasp from below the support, an object wider than the opening, which
// the same gripper takes when rolled by 90°), the back-off from an object that stops the
// approach, orientation on the upright can, the hammer made
// dynamic, a simulation that goes non-finite, determinism and bad input.
#include <gtest/gtest.h>

#include <BulletCollision/CollisionDispatch/btManifoldResult.h>

#include <Eigen/Dense>

#include "box_on_floor.h"
#include "physics/objects/object_library.h"

namespace graspd {
namespace {

using testing::box_object;
using testing::on_floor;

TEST(GraspAttempt, ABoxHeldBetweenTheFingersIsLifted) {
  const Eigen::Vector3f size(0.05f, 0.05f, 0.05f);
  GraspInput in = on_floor(box_object(size, 0.2), size);
  EXPECT_NEAR(in.object_pose.translation.z(), 0.025f, 0.002f);  // settled on the floor
  in.point = Eigen::Vector3f(0, 0, 0.05f);
  in.normal = Eigen::Vector3f::UnitZ();
  const GraspRecord r = run_grasp_attempt(in);
  EXPECT_EQ(r.outcome, GraspOutcome::success) << to_string(r.reason);
  EXPECT_GT(r.lifted_m, 0.08);
}

TEST(GraspAttempt, ClosingOnEmptyAirGraspsNothing) {
  const Eigen::Vector3f size(0.05f, 0.05f, 0.05f);
  GraspInput in = on_floor(box_object(size, 0.2), size);
  in.point = Eigen::Vector3f(0.3f, 0.3f, 0.2f);
  in.normal = Eigen::Vector3f::UnitZ();
  const GraspRecord r = run_grasp_attempt(in);
  EXPECT_EQ(r.outcome, GraspOutcome::failed);
  EXPECT_EQ(r.reason, GraspReason::nothing_grasped);
}

TEST(GraspAttempt, APreGraspInsideTheTableIsUnfeasible) {
  const Eigen::Vector3f size(0.05f, 0.05f, 0.05f);
  GraspInput in = on_floor(box_object(size, 0.2), size);
  in.point = Eigen::Vector3f(0.025f, 0.0f, 0.004f);  // low on a side face: fingers reach the floor
  in.normal = Eigen::Vector3f::UnitX();
  in.roll_deg = 90.0;  // fingers close vertically, one finger below the floor
  const GraspRecord r = run_grasp_attempt(in);
  EXPECT_EQ(r.outcome, GraspOutcome::unfeasible);
  EXPECT_EQ(r.reason, GraspReason::pre_grasp_in_collision);
}

TEST(GraspAttempt, AGraspFromBelowTheSupportIsUnfeasible) {
  const Eigen::Vector3f size(0.05f, 0.05f, 0.05f);
  GraspInput in = on_floor(box_object(size, 0.2), size);
  in.point = Eigen::Vector3f(0, 0, 0.0f);
  in.normal = -Eigen::Vector3f::UnitZ();
  const GraspRecord r = run_grasp_attempt(in);
  EXPECT_EQ(r.outcome, GraspOutcome::unfeasible);
  EXPECT_EQ(r.reason, GraspReason::approach_from_below);
}

TEST(GraspAttempt, AnObjectWiderThanTheOpeningIsTriedAndFails) {
  const Eigen::Vector3f size(0.05f, 0.12f, 0.05f);  // 12 cm across Y_eff at roll 0 from the top
  GraspInput in = on_floor(box_object(size, 0.3), size);
  in.point = Eigen::Vector3f(0, 0, 0.05f);
  in.normal = Eigen::Vector3f::UnitZ();
  const Eigen::Matrix3f axes = effector_axes(in.normal, 0.0);
  ASSERT_GT(std::fabs(axes.col(1).dot(Eigen::Vector3f::UnitY())), 0.99f) << axes;
  GraspRecord r = run_grasp_attempt(in);
  // Executed, as in the authors' experiment: a fingertip lands on the top and the fingers
  // close on nothing there.
  EXPECT_EQ(r.outcome, GraspOutcome::failed);
  EXPECT_EQ(r.reason, GraspReason::nothing_grasped);
  EXPECT_EQ(r.approach_stop, ApproachStop::finger_blocked);
  EXPECT_GT(r.object_width_m, 0.115);  // 12 cm, measured through the hulls' margins
  EXPECT_LT(r.grasp_depth_m, 0.01);
  in.roll_deg = 90.0;  // close across the 5 cm side instead
  r = run_grasp_attempt(in);
  EXPECT_EQ(r.outcome, GraspOutcome::success) << to_string(r.reason);
}

TEST(GraspAttempt, AnApproachTheObjectStopsClosesBackedOffFromIt) {
  const Eigen::Vector3f size(0.05f, 0.12f, 0.05f);  // a fingertip lands on the top, as above
  GraspInput in = on_floor(box_object(size, 0.3), size);
  in.point = Eigen::Vector3f(0, 0, 0.05f);
  in.normal = Eigen::Vector3f::UnitZ();
  PhysicsParams p;
  p.object_backoff_m = 0.0;
  const GraspRecord pressed = run_grasp_attempt(in, p);
  p.object_backoff_m = 0.004;
  const GraspRecord backed_off = run_grasp_attempt(in, p);
  ASSERT_EQ(pressed.approach_stop, ApproachStop::finger_blocked);
  ASSERT_EQ(backed_off.approach_stop, ApproachStop::finger_blocked);
  // The stop is found at the same step; the close then starts 4 mm further out.
  EXPECT_NEAR(pressed.grasp_depth_m - backed_off.grasp_depth_m, 0.004, 1e-5);
  EXPECT_EQ(backed_off.physics.object_backoff_m, 0.004);
}

// The skipped free motion (skip_free_motion) changes where the simulation starts, not what
// happens: each case above, simulated from pre-grasp and fully open, ends the same way, the
// approach stopped by the same contact at the same depth.
TEST(GraspAttempt, SkippingTheFreeMotionKeepsTheOutcomeAndTheStop) {
  const Eigen::Vector3f cube(0.05f, 0.05f, 0.05f), wide(0.05f, 0.12f, 0.05f);
  std::vector<GraspInput> cases;
  cases.push_back(on_floor(box_object(cube, 0.2), cube));  // held and lifted
  cases.back().point = Eigen::Vector3f(0, 0, 0.05f);
  cases.push_back(cases.back());  // closing on empty air
  cases.back().point = Eigen::Vector3f(0.3f, 0.3f, 0.2f);
  cases.push_back(on_floor(box_object(wide, 0.3), wide));  // a fingertip lands on the top
  cases.back().point = Eigen::Vector3f(0, 0, 0.05f);
  cases.push_back(cases.back());  // the same, across the 5 cm side
  cases.back().roll_deg = 90.0;
  PhysicsParams full;
  full.skip_free_motion = false;
  for (GraspInput& in : cases) {
    in.normal = Eigen::Vector3f::UnitZ();
    const GraspRecord skipped = run_grasp_attempt(in);
    const GraspRecord simulated = run_grasp_attempt(in, full);
    EXPECT_EQ(skipped.outcome, simulated.outcome) << to_string(simulated.reason);
    EXPECT_EQ(skipped.reason, simulated.reason);
    EXPECT_EQ(skipped.approach_stop, simulated.approach_stop);
    EXPECT_NEAR(skipped.grasp_depth_m, simulated.grasp_depth_m, 1e-4);
    EXPECT_NEAR(skipped.lifted_m, simulated.lifted_m, 1e-3);
  }
}

TEST(GraspAttempt, SameInputsGiveIdenticalRecords) {
  const Eigen::Vector3f size(0.05f, 0.05f, 0.05f);
  GraspInput in = on_floor(box_object(size, 0.2), size);
  in.point = Eigen::Vector3f(0.01f, 0, 0.05f);
  in.normal = Eigen::Vector3f::UnitZ();
  in.roll_deg = 30.0;
  const GraspRecord a = run_grasp_attempt(in), b = run_grasp_attempt(in);
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.reason, b.reason);
  EXPECT_EQ(a.lifted_m, b.lifted_m);
}

TEST(GraspAttempt, BadInputIsRejected) {
  const Eigen::Vector3f size(0.05f, 0.05f, 0.05f);
  GraspInput in = on_floor(box_object(size, 0.2), size);
  in.point = Eigen::Vector3f(0, 0, 0.05f);
  in.normal = Eigen::Vector3f(0, 0, 2);
  EXPECT_THROW(run_grasp_attempt(in), std::invalid_argument);
  in.normal = Eigen::Vector3f::UnitZ();
  PhysicsParams bad;
  bad.time_step_s = 0.0;
  EXPECT_THROW(run_grasp_attempt(in, bad), std::invalid_argument);
  in.object = nullptr;
  EXPECT_THROW(run_grasp_attempt(in), std::invalid_argument);
}

}  // namespace
}  // namespace graspd

namespace graspd {
namespace {

const std::string kObjects = GRASPD_DATA_DIR "/objects";

std::shared_ptr<const SimulatedObject> stock(const std::string& name, double mass) {
  const LoadedObject loaded = load_object(name, kObjects);
  auto object = std::make_shared<SimulatedObject>();
  object->name = loaded.name;
  object->shape = decompose(loaded.mesh);
  object->mass_kg = mass;
  object->friction = loaded.model.collisions[0].mu;
  return object;
}

TEST(GraspAttempt, OnTheUprightCanOnlyRollsClosingAcrossItSucceed) {
  GraspInput in;
  in.object = stock("can", 0.39);
  in.object_pose.translation = Eigen::Vector3f(0, 0, 0.0005f);
  in.object_pose = settle_object(*in.object, in.object_pose, 0.0);
  // The side of the can, half-way up, approached horizontally from +x.
  in.point = in.object_pose.translation + Eigen::Vector3f(0.0335f, 0.0f, 0.064f);
  in.normal = Eigen::Vector3f::UnitX();
  for (const double roll : {0.0, 90.0}) {
    in.roll_deg = roll;
    const GraspRecord r = run_grasp_attempt(in);
    SCOPED_TRACE("roll " + std::to_string(roll) + ": " + to_string(r.outcome) + "/" +
                 to_string(r.reason));
    if (roll == 0.0) {  // closes along y: across the 6.7 cm can
      EXPECT_EQ(r.outcome, GraspOutcome::success);
    } else {  // closes along its 12.4 cm height: tried, and fails
      EXPECT_EQ(r.outcome, GraspOutcome::failed);
      EXPECT_GT(r.object_width_m, 0.11);
    }
  }
}

// The stock hammer is static and massless; the override gives it the 0.7 kg of the haptix
// branch's SDF. Its handle grasped from above, closing across it, near the centre of mass of
// its uniform-density pieces (y ≈ −0.09 m: the handle outweighs the hollow head); the
// fingertips reach down to the table beside the handle.
GraspInput dynamic_hammer_by_the_handle() {
  const LoadedObject loaded = load_object("hammer", kObjects);
  GazeboModel model = loaded.model;
  apply_overrides(model, {.is_static = false, .mass_kg = 0.7, .friction = {}});
  EXPECT_FALSE(model.is_static);  // (a helper returning a value cannot ASSERT)
  GraspInput in;
  in.object = stock("hammer", *model.mass_kg);
  in.object_pose = resting_pose(loaded.mesh, Eigen::Matrix3f::Identity(), 0, 0, 0.0f, 0.0005f);
  in.object_pose = settle_object(*in.object, in.object_pose, 0.0);
  const float y = -0.09f;
  float x_low = 1, x_high = -1, z_top = -1;
  const Eigen::Matrix3Xf world =
      transformed(loaded.mesh, in.object_pose.rotation, in.object_pose.translation).vertices;
  for (Eigen::Index i = 0; i < world.cols(); ++i)
    if (std::fabs(world(1, i) - y) < 0.01f) {
      x_low = std::min(x_low, world(0, i));
      x_high = std::max(x_high, world(0, i));
      z_top = std::max(z_top, world(2, i));
    }
  EXPECT_LT(x_high - x_low, 0.05f) << "the handle, not the head";
  in.point = Eigen::Vector3f((x_low + x_high) / 2, y, z_top);
  in.normal = Eigen::Vector3f::UnitZ();
  in.roll_deg = 90.0;  // Y_eff along world x: across the handle
  return in;
}

PhysicsParams lift_only() {
  PhysicsParams p;
  p.reorient = false;  // held by the handle and turned upwards, the hammer swings out
  return p;
}

TEST(GraspAttempt, TheHammerMadeDynamicCanBeLifted) {
  const GraspRecord r = run_grasp_attempt(dynamic_hammer_by_the_handle(), lift_only());
  EXPECT_EQ(r.outcome, GraspOutcome::success) << to_string(r.reason);
  EXPECT_GT(r.lifted_m, 0.08);
}

// The guard behind World::lock_rotation's fix: without Bullet's contact callback that drops
// the locked fingers' rolling friction on the table, those rows divide by zero again and the
// attempt goes non-finite. It is then recorded as no label, not as a failure.
TEST(GraspAttempt, ASimulationThatGoesNonFiniteIsNoLabel) {
  const GraspInput in = dynamic_hammer_by_the_handle();
  ASSERT_TRUE(PhysicsParams{}.finger_rotation_locked);
  ASSERT_EQ(run_grasp_attempt(in, lift_only()).outcome, GraspOutcome::success);
  struct Restore {  // Bullet's global, put back however the test ends
    ContactAddedCallback installed = gContactAddedCallback;  // by the first World
    ~Restore() { gContactAddedCallback = installed; }
  } restore;
  ASSERT_NE(restore.installed, nullptr);
  gContactAddedCallback = nullptr;
  const GraspRecord r = run_grasp_attempt(in, lift_only());
  EXPECT_EQ(r.outcome, GraspOutcome::unfeasible);
  EXPECT_EQ(r.reason, GraspReason::simulation_diverged);
  // What a record carries of the bodies is finite: a NaN would not survive its JSON.
  EXPECT_TRUE(std::isfinite(r.lifted_m) && std::isfinite(r.grasp_depth_m) &&
              std::isfinite(r.object_width_m));
}

}  // namespace
}  // namespace graspd

namespace graspd {
namespace {

TEST(EffectorAxes, MatchTheDchEffectorFrame) {
  // DCH's effector frame puts band 0 along Z_eff and band 90° along n × Z_eff; the gripper's
  // fingers close along Y_eff, which must be that band.
  for (const Eigen::Vector3f& n : {Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(0, 0, 1),
                                   Eigen::Vector3f(0.3f, -0.4f, 0.866f).normalized()})
    for (const double roll : {0.0, 36.0, 90.0, 135.0}) {
      const Eigen::Matrix3f axes = effector_axes(n, roll);
      EXPECT_TRUE((axes.transpose() * axes).isIdentity(1e-5f));
      EXPECT_NEAR(axes.determinant(), 1.0f, 1e-5f);  // right-handed
      EXPECT_TRUE(axes.col(0).isApprox(-n, 1e-5f));  // approach along −n
      EXPECT_NEAR(axes.col(2).dot(n), 0.0f, 1e-5f);  // Z_eff in the tangent plane
      EXPECT_TRUE(axes.col(1).isApprox(n.cross(axes.col(2)), 1e-5f));
      // The roll turns Z_eff right-handedly about the approach axis.
      const Eigen::Matrix3f zero = effector_axes(n, 0.0);
      const float angle =
          std::atan2(zero.col(2).cross(axes.col(2)).dot(axes.col(0)), zero.col(2).dot(axes.col(2)));
      EXPECT_NEAR(angle, static_cast<float>(roll * M_PI / 180.0), 1e-4f);
    }
}

}  // namespace
}  // namespace graspd
