// Resting poses found by dropping: a box's three face pairs, a can's two ways of lying, the
// same answer for any thread count, and drops that roll away counted rather than kept.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "physics/objects/object_library.h"
#include "physics/objects/primitives.h"
#include "physics/simulation/resting_poses.h"
#include "physics/sweeps/sweep.h"

namespace graspd {
namespace {

std::shared_ptr<SimulatedObject> body_of(const TriangleMesh& mesh, double mass_kg) {
  auto object = std::make_shared<SimulatedObject>();
  object->name = "test";
  object->shape = decompose(mesh);
  object->mass_kg = mass_kg;
  object->friction = 0.8;
  return object;
}

// The survey in words, for failure messages.
std::string described(const RestingPoseSurvey& survey) {
  std::ostringstream out;
  out << survey.settled << " settled, " << survey.never_settled << " never, " << survey.rolled_off
      << " rolled off; poses:";
  for (const RestingPose& pose : survey.poses)
    out << " [up " << pose.up_model.transpose() << " ×" << pose.count << "]";
  return out.str();
}

TEST(RestingPoses, ABoxRestsOnEachOfItsThreeFacePairs) {
  const TriangleMesh box = box_mesh({0.12f, 0.07f, 0.03f});
  const auto object = body_of(box, 0.3);
  RestingPoseParams params;
  params.drops = 24;
  params.max_poses = 10;
  const RestingPoseSurvey survey = find_resting_poses(*object, box, 0.0, params);
  EXPECT_EQ(survey.drops, 24);
  EXPECT_EQ(survey.settled + survey.never_settled + survey.rolled_off, 24);
  EXPECT_GE(survey.settled, 20);
  // Upside down is the same pose for a box: three faces, so three poses.
  ASSERT_EQ(survey.distinct, 3) << described(survey);
  ASSERT_EQ(survey.poses.size(), 3u);
  int counted = 0;
  for (const RestingPose& pose : survey.poses) {
    counted += pose.count;
    // At rest a face is down: the up direction is one of the box's axes.
    EXPECT_GT(pose.up_model.cwiseAbs().maxCoeff(), 0.99f);
    EXPECT_DOUBLE_EQ(pose.frequency, pose.count / 24.0);
  }
  EXPECT_EQ(counted, survey.settled);
  EXPECT_GE(survey.poses[0].count, survey.poses[1].count);
  EXPECT_GE(survey.poses[1].count, survey.poses[2].count);
  // The large face down is the most frequent rest, as for any flat box.
  EXPECT_GT(std::abs(survey.poses[0].up_model.z()), 0.99f);
}

TEST(RestingPoses, ACanLyingIsOnePoseWhicheverWayItFell) {
  const TriangleMesh can = cylinder_mesh(0.033f, 0.12f, 32);
  const auto object = body_of(can, 0.35);
  RestingPoseParams params;
  params.drops = 16;
  params.max_poses = 10;
  const RestingPoseSurvey survey = find_resting_poses(*object, can, 0.0, params);
  EXPECT_GE(survey.settled, 12) << "rolling friction should stop a lying can";
  // Standing (either end: the same shape) and lying.
  EXPECT_EQ(survey.distinct, 2) << described(survey);
  for (const RestingPose& pose : survey.poses) {
    const float along_axis = std::abs(pose.up_model.z());
    EXPECT_TRUE(along_axis > 0.99f || along_axis < 0.05f) << pose.up_model.transpose();
  }
}

TEST(RestingPoses, TheSameForAnyThreadCount) {
  const std::filesystem::path objects = GRASPD_DATA_DIR "/objects";
  const SweepObject hammer = sweep_object("hammer", objects.string(), "", {}, {});
  RestingPoseParams params;
  params.drops = 12;
  const RestingPoseSurvey one = find_resting_poses(*hammer.object, hammer.mesh, 0.0, params, {}, 1);
  const RestingPoseSurvey two = find_resting_poses(*hammer.object, hammer.mesh, 0.0, params, {}, 2);
  ASSERT_EQ(one.poses.size(), two.poses.size());
  EXPECT_EQ(one.settled, two.settled);
  EXPECT_EQ(one.distinct, two.distinct);
  for (std::size_t i = 0; i < one.poses.size(); ++i) {
    EXPECT_EQ(one.poses[i].count, two.poses[i].count);
    EXPECT_EQ(one.poses[i].first_drop, two.poses[i].first_drop);
    EXPECT_TRUE(one.poses[i].rotation == two.poses[i].rotation) << "bit-identical rests";
  }
  EXPECT_GE(one.distinct, 2) << "a hammer lies on either side";
}

TEST(RestingPoses, DropsThatRollAwayAreCountedNotKept) {
  // A ball with no rolling friction on a frictionless table keeps rolling from its bounce.
  const TriangleMesh ball = sphere_mesh(0.03f, 2);
  auto object = body_of(ball, 0.1);
  RestingPoseParams params;
  params.drops = 6;
  params.rolling_friction = 0.0;
  params.max_travel_m = 0.001;
  params.drop_clearance_m = 0.05;
  const RestingPoseSurvey survey = find_resting_poses(*object, ball, 0.0, params);
  EXPECT_EQ(survey.settled + survey.never_settled + survey.rolled_off, 6);
  EXPECT_GT(survey.rolled_off + survey.never_settled, 0);
  int kept = 0;
  for (const RestingPose& pose : survey.poses) kept += pose.count;
  EXPECT_EQ(kept, survey.settled);
}

TEST(RestingPoses, DropOrientationsAreUniformRotations) {
  Eigen::Vector3f mean_up = Eigen::Vector3f::Zero();
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Matrix3f r = drop_orientation(7, i);
    EXPECT_NEAR((r * r.transpose() - Eigen::Matrix3f::Identity()).norm(), 0.0f, 1e-5f);
    EXPECT_NEAR(r.determinant(), 1.0f, 1e-5f);
    mean_up += r.col(2);
  }
  // Uniform rotations send +Z anywhere on the sphere: the mean is near zero (σ ≈ 0.013).
  EXPECT_LT((mean_up / 2000.0f).norm(), 0.06f);
  EXPECT_TRUE(drop_orientation(7, 3) == drop_orientation(7, 3));
  EXPECT_FALSE(drop_orientation(7, 3) == drop_orientation(8, 3));
}

TEST(RestingPoses, BadParametersAreRefusedByName) {
  const TriangleMesh box = box_mesh({0.1f, 0.05f, 0.03f});
  const auto object = body_of(box, 0.2);
  RestingPoseParams params;
  params.drops = 0;
  EXPECT_THROW(
      {
        try {
          find_resting_poses(*object, box, 0.0, params);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("drops"), std::string::npos);
          throw;
        }
      },
      std::invalid_argument);
}

}  // namespace
}  // namespace graspd
