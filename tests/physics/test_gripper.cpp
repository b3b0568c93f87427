// The simulated gripper's pads: squeezing a box, rigid pads stop at its faces and compliant
// ones give, less the stiffer they are.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "physics/objects/convex_decomposition.h"
#include "physics/objects/primitives.h"
#include "physics/simulation/bullet_world.h"
#include "physics/simulation/grasp_attempt.h"
#include "physics/simulation/gripper.h"

namespace graspd {
namespace {

// The inner gap between the fingers after closing for 1 s on a 3 cm cube standing on the
// floor, approached from above with the fingertips at mid-height.
double squeezed_gap_m(const PhysicsParams& p) {
  const float side_m = 0.03f;
  bullet::World world(p.gravity_mps2, p.solver_iterations);
  world.add_support(0.0, p.support_friction);
  btTransform principal;
  RigidPose pose;
  pose.translation = Eigen::Vector3f(0, 0, side_m / 2);
  world.add_object(decompose(box_mesh(Eigen::Vector3f::Constant(side_m))), 0.2, 1.0, pose,
                   principal);
  const Eigen::Matrix3f axes = effector_axes(Eigen::Vector3f::UnitZ(), 0.0);
  const Eigen::Vector3f origin(0, 0, side_m / 2 + static_cast<float>(p.finger_length_m));
  bullet::Gripper gripper(world, p, origin, axes);
  gripper.close();
  for (int s = 0; s < static_cast<int>(1.0 / p.time_step_s); ++s) world.step(p.time_step_s);
  return gripper.gap_m();
}

TEST(Gripper, CompliantPadsGiveUnderTheSqueezeLessTheStifferTheyAre) {
  PhysicsParams rigid;
  rigid.finger_pad_stiffness_npm = 0.0;
  const double rigid_gap_m = squeezed_gap_m(rigid);
  // Rigid pads stop at the faces (plus the shapes' 1 mm collision margins).
  EXPECT_GE(rigid_gap_m, 0.03);
  EXPECT_LT(rigid_gap_m, 0.0325);

  // The defaults are compliant: each pad gives, by less than a spring of the nominal stiffness
  // would (Bullet's split-impulse penetration recovery is stiffer; about 1.7 mm here).
  const PhysicsParams pads;
  const double nominal_give_m = pads.finger_force_n / pads.finger_pad_stiffness_npm;
  const double give_m = (rigid_gap_m - squeezed_gap_m(pads)) / 2;
  EXPECT_GT(give_m, 0.001);
  EXPECT_LT(give_m, nominal_give_m);

  // Four times stiffer, they give a quarter as much, roughly.
  PhysicsParams stiffer = pads;
  stiffer.finger_pad_stiffness_npm *= 4;
  const double stiffer_give_m = (rigid_gap_m - squeezed_gap_m(stiffer)) / 2;
  EXPECT_GT(stiffer_give_m, give_m / 8);
  EXPECT_LT(stiffer_give_m, give_m / 2);
}

// A 3 cm cube on the floor and the open gripper above it, pointing down.
struct CubeUnderGripper {
  static constexpr float kSide_m = 0.03f;
  PhysicsParams p;
  bullet::World world{p.gravity_mps2, p.solver_iterations};
  btRigidBody* floor = world.add_support(0.0, p.support_friction);
  btRigidBody* cube = nullptr;
  const Eigen::Matrix3f axes = effector_axes(Eigen::Vector3f::UnitZ(), 0.0);
  CubeUnderGripper() {
    btTransform principal;
    RigidPose pose;
    pose.translation = Eigen::Vector3f(0, 0, kSide_m / 2);
    cube = world.add_object(decompose(box_mesh(Eigen::Vector3f::Constant(kSide_m))), 0.2, 1.0, pose,
                            principal);
  }
};

TEST(Gripper, ASweepFindsWhereTheOpenGripperFirstComesNearABody) {
  CubeUnderGripper scene;
  const Eigen::Vector3f from(0, 0, 0.15f), to(0, 0, 0.0f);  // the palm's front face, 15 cm down
  bullet::Gripper gripper(scene.world, scene.p, from, scene.axes);
  // The fingers straddle the cube, so the palm meets its top (3 cm, and the hull's 1 mm
  // margin), grown by 8 mm: at a palm height of 3.9 cm.
  const std::array<bullet::Clearance, 1> cube_only{{{scene.cube, 0.008}}};
  EXPECT_NEAR(gripper.first_contact_fraction(from, to, scene.axes, cube_only),
              (0.15 - 0.039) / 0.15, 2e-3);
  // The 5 cm fingertips, grown by 2 mm, reach the floor first: at a palm height of 5.2 cm.
  const std::array<bullet::Clearance, 2> both{{{scene.cube, 0.008}, {scene.floor, 0.002}}};
  EXPECT_NEAR(gripper.first_contact_fraction(from, to, scene.axes, both), (0.15 - 0.052) / 0.15,
              2e-3);
  // Sideways, 20 cm off, nothing is met.
  const Eigen::Vector3f aside(0.2f, 0.2f, 0.0f);
  EXPECT_EQ(gripper.first_contact_fraction(from + aside, to + aside + Eigen::Vector3f(0, 0, 0.06f),
                                           scene.axes, cube_only),
            1.0);
}

TEST(Gripper, TheFreeCloseEndsAMarginShortOfTheObject) {
  CubeUnderGripper scene;
  // Fingertips at the cube's mid-height, the cube between the fingers.
  const Eigen::Vector3f origin(0, 0, CubeUnderGripper::kSide_m / 2 + 0.05f);
  bullet::Gripper gripper(scene.world, scene.p, origin, scene.axes);
  gripper.close();
  // Each finger travels (9 − 3) / 2 cm less the cube's 1 mm margin and the 8 mm one; the floor,
  // beneath the fingertips and parallel to the close, is not in the way.
  const std::array<bullet::Clearance, 2> clear{{{scene.cube, 0.008}, {scene.floor, 0.002}}};
  const double free_m = gripper.free_closing_m(clear);
  EXPECT_NEAR(free_m, 0.03 - 0.001 - 0.008, 5e-4);
  // Put there at once (the sliders read the poses at the next step), the fingers go on closing
  // and stop at the cube.
  gripper.advance_closing(free_m);
  scene.world.step(scene.p.time_step_s);
  EXPECT_NEAR(gripper.gap_m(), 0.09 - 2 * free_m, 1e-4);
  for (int s = 0; s < 120; ++s) scene.world.step(scene.p.time_step_s);
  EXPECT_GT(gripper.gap_m(), 0.028);
  EXPECT_LT(gripper.gap_m(), 0.0325);
  // Nothing between the fingers: they may close until they nearly meet.
  CubeUnderGripper empty;
  bullet::Gripper aside(empty.world, empty.p, origin + Eigen::Vector3f(0.2f, 0, 0), empty.axes);
  aside.close();
  const std::array<bullet::Clearance, 1> cube_only{{{empty.cube, 0.008}}};
  EXPECT_NEAR(aside.free_closing_m(cube_only), 0.045 - empty.p.min_closed_gap_m / 4, 1e-4);
}

// finger_rotation_locked: the fingers have no rotation of their own and take the palm's, also
// while it turns (as in the carry to the evaluation pose), and they squeeze as the free ones do.
TEST(Gripper, LockedFingersTurnWithThePalmAndSqueezeAsFreeOnes) {
  PhysicsParams locked;
  locked.finger_rotation_locked = true;
  PhysicsParams free_fingers;  // the physics of earlier releases
  free_fingers.finger_rotation_locked = false;
  free_fingers.solver_iterations = 50;
  EXPECT_NEAR(squeezed_gap_m(locked), squeezed_gap_m(free_fingers), 0.001);

  bullet::World world(locked.gravity_mps2, locked.solver_iterations);
  const Eigen::Matrix3f axes = effector_axes(Eigen::Vector3f::UnitX(), 0.0);
  const Eigen::Vector3f origin(0, 0, 0.5f);
  bullet::Gripper gripper(world, locked, origin, axes);
  for (int side = 0; side < 2; ++side)
    EXPECT_EQ(gripper.finger(side)->getInvInertiaDiagLocal(), btVector3(0, 0, 0));
  // A quarter turn about world y in 0.75 s, then 0.25 s still.
  const int turn_steps = static_cast<int>(0.75 / locked.time_step_s);
  for (int s = 1; s <= turn_steps + 60; ++s) {
    const float done = static_cast<float>(std::min(s, turn_steps)) / static_cast<float>(turn_steps);
    const Eigen::Matrix3f now =
        Eigen::AngleAxisf(done * static_cast<float>(M_PI / 2), Eigen::Vector3f::UnitY()) * axes;
    gripper.move_to(origin, now);
    world.step(locked.time_step_s);
    const btMatrix3x3& palm = gripper.palm()->getWorldTransform().getBasis();
    for (int side = 0; side < 2; ++side) {
      const btMatrix3x3& finger = gripper.finger(side)->getWorldTransform().getBasis();
      for (int row = 0; row < 3; ++row)
        ASSERT_LT((finger[row] - palm[row]).length(), 1e-4f) << "step " << s << " side " << side;
    }
  }
  // The turn is done and the fingers hold still with the palm, open as they were.
  for (int side = 0; side < 2; ++side)
    EXPECT_LT(gripper.finger(side)->getAngularVelocity().length(), 1e-6f);
  EXPECT_NEAR(gripper.gap_m(), locked.max_opening_m, 0.002);
}

// Locked fingers pressing into the table around the cube. Bullet divides a rolling-friction
// row by the two bodies' summed inverse inertia, which is zero for a locked finger on the
// static table, and the NaN that follows left every finger that touched the table lost (3% of
// the paper set's attempts). lock_rotation drops those rows and keeps the ones on the cube.
TEST(Gripper, LockedFingersOnTheTableStayFiniteAndGripTheObjectWithThePadsFriction) {
  CubeUnderGripper scene;
  scene.p.finger_rotation_locked = true;
  const Eigen::Vector3f origin(0, 0, static_cast<float>(scene.p.finger_length_m) - 0.001f);
  bullet::Gripper gripper(scene.world, scene.p, origin, scene.axes);
  gripper.close();
  for (int s = 0; s < static_cast<int>(1.0 / scene.p.time_step_s); ++s) {
    scene.world.step(scene.p.time_step_s);
    for (int side = 0; side < 2; ++side) {
      const btRigidBody* finger = gripper.finger(side);
      ASSERT_TRUE(std::isfinite(finger->getWorldTransform().getOrigin().length2()) &&
                  std::isfinite(finger->getLinearVelocity().length2()) &&
                  std::isfinite(finger->getAngularVelocity().length2()))
          << "step " << s << " side " << side;
    }
  }
  EXPECT_NEAR(gripper.gap_m(), CubeUnderGripper::kSide_m, 0.004);  // squeezing the cube

  int on_table = 0, on_cube = 0;
  btDispatcher& dispatcher = *scene.world.dynamics().getDispatcher();
  for (int m = 0; m < dispatcher.getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = dispatcher.getManifoldByIndexInternal(m);
    const btCollisionObject* a = manifold->getBody0();
    const btCollisionObject* b = manifold->getBody1();
    const bool finger = a == gripper.finger(0) || a == gripper.finger(1) ||
                        b == gripper.finger(0) || b == gripper.finger(1);
    if (!finger) continue;
    const bool table = a == scene.floor || b == scene.floor;
    const bool cube = a == scene.cube || b == scene.cube;
    for (int i = 0; i < manifold->getNumContacts(); ++i) {
      const btManifoldPoint& point = manifold->getContactPoint(i);
      if (table) {
        ++on_table;
        EXPECT_EQ(point.m_combinedRollingFriction, 0);
        EXPECT_EQ(point.m_combinedSpinningFriction, 0);
      } else if (cube) {
        ++on_cube;
        EXPECT_GT(point.m_combinedRollingFriction, 0);
        EXPECT_GT(point.m_combinedSpinningFriction, 0);
      }
    }
  }
  EXPECT_GT(on_table, 0);
  EXPECT_GT(on_cube, 0);
}

}  // namespace
}  // namespace graspd
