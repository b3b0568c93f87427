// HullShape (physics/simulation/hull_shape.h) answers every support query with the vertex
// Bullet's own hull answers, ties included, so a body built from it moves bit for bit as one
// built from btConvexHullShape.
#include <gtest/gtest.h>

#include <btBulletDynamicsCommon.h>

#include <cstring>
#include <memory>
#include <random>
#include <vector>

#include "physics/simulation/hull_shape.h"

namespace graspd {
namespace {

using bullet::HullShape;

Eigen::Matrix3Xf random_points(int count, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-0.05f, 0.05f);
  Eigen::Matrix3Xf points(3, count);
  for (int k = 0; k < count; ++k) points.col(k) = Eigen::Vector3f(u(rng), u(rng), u(rng));
  return points;
}

Eigen::Matrix3Xf cube_corners() {  // axis directions tie four corners: the first must win
  Eigen::Matrix3Xf corners(3, 8);
  for (int k = 0; k < 8; ++k)
    corners.col(k) =
        Eigen::Vector3f(k & 1 ? 0.02f : -0.02f, k & 2 ? 0.02f : -0.02f, k & 4 ? 0.02f : -0.02f);
  return corners;
}

std::unique_ptr<btConvexHullShape> bullet_hull(const Eigen::Matrix3Xf& points) {
  auto hull = std::make_unique<btConvexHullShape>();
  for (Eigen::Index k = 0; k < points.cols(); ++k)
    hull->addPoint(btVector3(points(0, k), points(1, k), points(2, k)), false);
  hull->recalcLocalAabb();
  return hull;
}

bool same_bits(const btVector3& a, const btVector3& b) {
  return std::memcmp(&a[0], &b[0], 3 * sizeof(btScalar)) == 0;
}

TEST(HullShape, PicksTheVertexBulletsLoopPicks) {
  std::mt19937 rng(7);
  std::vector<Eigen::Matrix3Xf> clouds = {cube_corners()};
  for (const int count : {1, 4, 7, 8, 9, 46, 64, 128}) clouds.push_back(random_points(count, rng));
  std::normal_distribution<float> n(0.0f, 1.0f);
  for (const Eigen::Matrix3Xf& points : clouds) {
    const HullShape ours(points);
    const auto theirs = bullet_hull(points);
    std::vector<btVector3> directions = {{1, 0, 0}, {0, -1, 0}, {0, 0, 1},
                                         {1, 1, 0}, {0, 0, 0},  {1e-30f, 0, 0}};
    for (int i = 0; i < 2000; ++i) directions.emplace_back(n(rng), n(rng), n(rng));
    for (const btVector3& d : directions) {
      ASSERT_TRUE(same_bits(ours.localGetSupportingVertexWithoutMargin(d),
                            theirs->localGetSupportingVertexWithoutMargin(d)))
          << points.cols() << " points, direction " << d.x() << " " << d.y() << " " << d.z();
      // With the margin: Bullet's hull path, the one contact generation takes.
      ASSERT_TRUE(
          same_bits(ours.localGetSupportingVertex(d), theirs->localGetSupportVertexNonVirtual(d)))
          << points.cols() << " points, direction " << d.x() << " " << d.y() << " " << d.z();
    }
  }
}

// A compound of three pieces dropped tilted onto a box, once with each kind of hull.
std::vector<btTransform> drop(bool ours) {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
  world.setGravity(btVector3(0, 0, -9.81f));
  btBoxShape floor_shape(btVector3(1, 1, 0.05f));
  btRigidBody floor(0, nullptr, &floor_shape);
  floor.setWorldTransform(btTransform(btQuaternion::getIdentity(), btVector3(0, 0, -0.05f)));
  world.addRigidBody(&floor);

  std::mt19937 rng(11);
  std::vector<std::unique_ptr<btConvexHullShape>> pieces;
  btCompoundShape compound;
  for (const int count : {5, 13, 40}) {
    const Eigen::Matrix3Xf points = random_points(count, rng);
    pieces.push_back(ours ? std::make_unique<HullShape>(points) : bullet_hull(points));
    pieces.back()->setMargin(0.001f);
    compound.addChildShape(btTransform(btQuaternion::getIdentity(),
                                       btVector3(0.03f * static_cast<float>(count % 3), 0.0f,
                                                 0.01f * static_cast<float>(count % 4))),
                           pieces.back().get());
  }
  btVector3 inertia;
  compound.calculateLocalInertia(0.5f, inertia);
  btDefaultMotionState state(
      btTransform(btQuaternion(btVector3(1, 1, 0).normalized(), 0.4f), btVector3(0, 0, 0.15f)));
  btRigidBody body(0.5f, &state, &compound, inertia);
  body.setActivationState(DISABLE_DEACTIVATION);
  world.addRigidBody(&body);
  std::vector<btTransform> path;
  for (int step = 0; step < 400; ++step) {
    world.stepSimulation(1.0f / 240.0f, 0);
    path.push_back(body.getWorldTransform());
  }
  world.removeRigidBody(&body);
  world.removeRigidBody(&floor);
  return path;
}

TEST(HullShape, ABodyMovesBitForBitAsWithBulletsHull) {
  const std::vector<btTransform> ours = drop(true), theirs = drop(false);
  ASSERT_EQ(ours.size(), theirs.size());
  for (std::size_t step = 0; step < ours.size(); ++step) {
    ASSERT_TRUE(same_bits(ours[step].getOrigin(), theirs[step].getOrigin())) << "step " << step;
    for (int row = 0; row < 3; ++row)
      ASSERT_TRUE(same_bits(ours[step].getBasis()[row], theirs[step].getBasis()[row]))
          << "step " << step;
  }
  // It fell and came to rest on the floor: the comparison covered contacts, not a free fall.
  EXPECT_LT(ours.back().getOrigin().z(), 0.08f);
  EXPECT_LT(ours.back().getOrigin().z() - ours[ours.size() - 40].getOrigin().z(), 1e-4f);
}

}  // namespace
}  // namespace graspd
