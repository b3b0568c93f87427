// HullShape (physics/simulation/hull_shape.h) answers every support query with the vertex
// Bullet's own hull answers, ties included, so a body built from it moves bit for bit as one
// built from btConvexHullShape.
#include <gtest/gtest.h>

#include <btBulletDynamicsCommon.h>

#include <cmath>
#include <cstring>
#include <iostream>
#include <limits>
#include <memory>
#include <random>
#include <string>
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
  // Ties across lanes: the cube's corners repeated 5 times (40 points, 20 of each sign per axis).
  Eigen::Matrix3Xf repeated(3, 40);
  for (int copy = 0; copy < 5; ++copy) repeated.middleCols(8 * copy, 8) = cube_corners();
  std::vector<Eigen::Matrix3Xf> clouds = {cube_corners(), repeated};
  for (const int count : {1, 4, 7, 8, 9, 15, 16, 17, 46, 64, 128})
    clouds.push_back(random_points(count, rng));
  std::normal_distribution<float> n(0.0f, 1.0f);
  for (const Eigen::Matrix3Xf& points : clouds) {
    const HullShape ours(points);
    const auto theirs = bullet_hull(points);
    std::vector<btVector3> directions = {{1, 0, 0}, {0, -1, 0}, {0, 0, 1},
                                         {1, 1, 0}, {0, 0, 0},  {1e-30f, 0, 0}};
    for (int i = 0; i < 2000; ++i) directions.emplace_back(n(rng), n(rng), n(rng));
    for (const btVector3& d : directions) {
      // Every scan this processor runs (SSE2, AVX2) picks Bullet's vertex.
      const btVector3 bullets = theirs->localGetSupportingVertexWithoutMargin(d);
      for (const HullShape::Scan scan : HullShape::available_scans()) {
        const int k = ours.farthest_vertex(d, scan);
        ASSERT_GE(k, 0);
        ASSERT_TRUE(same_bits(ours.getUnscaledPoints()[k], bullets))
            << "scan " << static_cast<int>(scan) << ", " << points.cols() << " points";
      }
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

// Near-ties: points on a plane across the direction, so that their dot products differ by a
// few ulps and rounding decides the vertex (a fused multiply-add picks others: an AVX-512 trial
// of the scan did, built through a precompiled header that let GCC contract it).
TEST(HullShape, NearTiesAreDecidedAsBulletsLoopRoundsThem) {
  std::mt19937 rng(5);
  std::normal_distribution<float> n(0.0f, 1.0f);
  std::uniform_real_distribution<float> u(-0.05f, 0.05f);
  int disagreements_without_rounding_care = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3f d = Eigen::Vector3f(n(rng), n(rng), n(rng)).normalized();
    const Eigen::Vector3f e1 = d.unitOrthogonal(), e2 = d.cross(e1);
    Eigen::Matrix3Xf points(3, 64);
    for (int k = 0; k < 64; ++k) points.col(k) = 0.03f * d + u(rng) * e1 + u(rng) * e2;
    const HullShape ours(points);
    const auto theirs = bullet_hull(points);
    const btVector3 direction(d.x(), d.y(), d.z());
    const btVector3 bullets = theirs->localGetSupportingVertexWithoutMargin(direction);
    for (const HullShape::Scan scan : HullShape::available_scans()) {
      const int k = ours.farthest_vertex(direction, scan);
      ASSERT_GE(k, 0);
      ASSERT_TRUE(same_bits(ours.getUnscaledPoints()[k], bullets))
          << "scan " << static_cast<int>(scan) << ", trial " << trial;
    }
    // The same choice by fused multiply-adds would differ in some trials: the case is one
    // where rounding matters.
    int fused = 0;
    for (int k = 1; k < 64; ++k) {
      const auto dot = [&](int i) {
        return std::fma(points(2, i), d.z(), std::fma(points(1, i), d.y(), points(0, i) * d.x()));
      };
      if (dot(k) > dot(fused)) fused = k;
    }
    if (!same_bits(ours.getUnscaledPoints()[fused], bullets)) ++disagreements_without_rounding_care;
  }
  EXPECT_GT(disagreements_without_rounding_care, 0);
}

// A NaN direction (Bullet's own loop would index vertex −1 there): no vertex, from every scan.
TEST(HullShape, ANanDirectionHasNoSupportVertex) {
  std::mt19937 rng(9);
  const HullShape ours(random_points(46, rng));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (const btVector3& d : {btVector3(nan, 0, 0), btVector3(nan, nan, nan)}) {
    for (const HullShape::Scan scan : HullShape::available_scans())
      EXPECT_EQ(ours.farthest_vertex(d, scan), -1) << "scan " << static_cast<int>(scan);
    EXPECT_TRUE(same_bits(ours.localGetSupportingVertexWithoutMargin(d), btVector3(0, 0, 0)));
  }
  // Which scans ran here (an x86-64 processor without AVX2 tests SSE2 alone).
  std::string scans;
  for (const HullShape::Scan scan : HullShape::available_scans())
    scans += scan == HullShape::Scan::avx2 ? " avx2" : " sse2";
  RecordProperty("scans", scans);
  std::cout << "HullShape scans tested:" << scans << "\n";
}

// A scaled hull (unit scaling skips the multiplications; any other keeps them).
TEST(HullShape, AScaledHullPicksTheVertexBulletsScaledHullPicks) {
  std::mt19937 rng(3);
  const Eigen::Matrix3Xf points = random_points(46, rng);
  HullShape ours(points);
  const auto theirs = bullet_hull(points);
  const btVector3 scaling(2.0f, 1.0f, 0.5f);
  ours.setLocalScaling(scaling);
  theirs->setLocalScaling(scaling);
  std::normal_distribution<float> n(0.0f, 1.0f);
  for (int i = 0; i < 2000; ++i) {
    const btVector3 d(n(rng), n(rng), n(rng));
    ASSERT_TRUE(same_bits(ours.localGetSupportingVertexWithoutMargin(d),
                          theirs->localGetSupportingVertexWithoutMargin(d)));
  }
  ours.setLocalScaling(btVector3(1, 1, 1));
  theirs->setLocalScaling(btVector3(1, 1, 1));
  const btVector3 d(0.3f, -0.8f, 0.5f);
  EXPECT_TRUE(same_bits(ours.localGetSupportingVertexWithoutMargin(d),
                        theirs->localGetSupportingVertexWithoutMargin(d)));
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
