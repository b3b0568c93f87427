// bullet_world.h — a small owner of one Bullet dynamics world and the shapes, bodies and
// constraints in it (private to physics/simulation). Not thread-safe: one per thread.
#pragma once

#include <btBulletDynamicsCommon.h>

#include <functional>
#include <memory>
#include <vector>

#include "physics/objects/convex_decomposition.h"
#include "physics/objects/gazebo_model.h"

namespace graspd::bullet {

btVector3 to_bt(const Eigen::Vector3f& v);
Eigen::Vector3f from_bt(const btVector3& v);
btTransform to_bt(const RigidPose& pose);
RigidPose from_bt(const btTransform& t);

// A motion state the caller moves: Bullet reads it each step for kinematic bodies and derives
// their velocity from the change, so dynamic bodies are pushed correctly.
struct ScriptedMotionState : btMotionState {
  btTransform pose = btTransform::getIdentity();
  void getWorldTransform(btTransform& t) const override { t = pose; }
  void setWorldTransform(const btTransform&) override {}
};

class World {
 public:
  // `residual_threshold`: the solver stops iterating once the sum of squared impulse changes of
  // an iteration is below it (0: always solver_iterations).
  World(double gravity_mps2, int solver_iterations, double residual_threshold = 0.0);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  btDiscreteDynamicsWorld& dynamics() { return *world_; }
  void step(double dt) {
    for (const auto& hook : before_step_) hook(dt);
    world_->stepSimulation(static_cast<btScalar>(dt), 0);
  }
  // `hook(dt)` runs before every step, in the order added (the gripper's locked fingers take
  // the palm's rotation there). The caller keeps what it captures alive as long as the world.
  void before_each_step(std::function<void(double dt)> hook) {
    before_step_.push_back(std::move(hook));
  }

  // The body gets no rotation of its own (zero inverse inertia, no gyroscopic term): impulses
  // only push it, and whoever owns it sets its rotation (the gripper's locked fingers). Its
  // contacts with bodies that cannot turn either (static, kinematic, locked) get no rolling or
  // spinning friction: such a row could turn nothing, and Bullet's solver, which divides by
  // the two bodies' summed inverse inertia unguarded, fills it with 1/0 and the bodies'
  // velocities with NaN. (Through Bullet's process-wide gContactAddedCallback, which the first
  // World sets, replacing any other; it acts only on the bodies flagged here.)
  void lock_rotation(btRigidBody& body);

  // A static box whose top face is at z = height (large enough to be "the table").
  btRigidBody* add_support(double height_m, double friction);
  // The object as a compound of its convex pieces; the body's frame is the principal-axis frame
  // `principal` (model frame → body frame offset). The centre of mass and inertia are
  // `given`'s when there is one, else the pieces' with the mass spread by their volume.
  btRigidBody* add_object(const ConvexDecomposition& shape, double mass_kg, double friction,
                          const RigidPose& pose, btTransform& principal,
                          const MassProperties* given = nullptr);
  btRigidBody* add_box(const Eigen::Vector3d& half_extents_m, double mass_kg, double friction,
                       const btTransform& pose, ScriptedMotionState* kinematic = nullptr);
  template <class C, class... Args>
  C* add_constraint(Args&&... args) {
    auto c = std::make_unique<C>(std::forward<Args>(args)...);
    C* raw = c.get();
    world_->addConstraint(raw, true);
    constraints_.push_back(std::move(c));
    return raw;
  }
  // True when the two bodies currently touch (a contact point within `tolerance_m`).
  bool touching(const btCollisionObject* a, const btCollisionObject* b,
                double tolerance_m = 0.001) const;
  // True when the two bodies are now within `tolerance_m` of each other, by a fresh narrow-phase
  // test (touching() reads the contact cache of the last step, which can keep a point of a pair
  // the broad phase has stopped updating).
  bool within(const btCollisionObject* a, const btCollisionObject* b, double tolerance_m) const;
  // The mean contact normal between the two bodies (world frame, pointing from b toward a)
  // over contact points within `tolerance_m`; zero when they do not touch.
  [[nodiscard]] Eigen::Vector3f contact_normal(const btCollisionObject* a,
                                               const btCollisionObject* b,
                                               double tolerance_m = 0.001) const;

 private:
  std::unique_ptr<btDefaultCollisionConfiguration> config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btDbvtBroadphase> broadphase_;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver_;
  std::unique_ptr<btDiscreteDynamicsWorld> world_;
  std::vector<std::function<void(double)>> before_step_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btMotionState>> states_;
  std::vector<std::unique_ptr<btRigidBody>> bodies_;
  std::vector<std::unique_ptr<btTypedConstraint>> constraints_;
};

}  // namespace graspd::bullet
