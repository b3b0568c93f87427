// The simulated gripper's pads: squeezing a box, rigid pads stop at its faces and compliant
// ones give, less the stiffer they are.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace graspd
