// bullet_world.cpp — world set-up, object compounds with principal axes, contact queries.
#include "physics/simulation/bullet_world.h"

#include "physics/simulation/hull_shape.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <mutex>

namespace graspd::bullet {

btVector3 to_bt(const Eigen::Vector3f& v) {
  return {v.x(), v.y(), v.z()};
}
Eigen::Vector3f from_bt(const btVector3& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}
btTransform to_bt(const RigidPose& pose) {
  const Eigen::Matrix3f& r = pose.rotation;
  const btMatrix3x3 basis(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1),
                          r(2, 2));
  return btTransform(basis, to_bt(pose.translation));
}
RigidPose from_bt(const btTransform& t) {
  RigidPose pose;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) pose.rotation(i, j) = static_cast<float>(t.getBasis()[i][j]);
  pose.translation = from_bt(t.getOrigin());
  return pose;
}

namespace {

// A grasp world holds a handful of bodies: Bullet's default pools (4096 manifolds and
// algorithms, several MB cleared per world) cost more to set up than a short attempt's steps.
// Past the pool Bullet allocates from the heap, so this bounds nothing.
btDefaultCollisionConstructionInfo small_world_pools() {
  btDefaultCollisionConstructionInfo info;
  info.m_defaultMaxPersistentManifoldPoolSize = 256;
  info.m_defaultMaxCollisionAlgorithmPoolSize = 256;
  return info;
}

bool turns_under_impulses(const btCollisionObject* object) {
  const btRigidBody* body = btRigidBody::upcast(object);
  return body != nullptr && !body->isStaticOrKinematicObject() &&
         !body->getInvInertiaDiagLocal().isZero();
}

// Bullet calls it for every contact point added to a pair with a body that lock_rotation
// flagged (CF_CUSTOM_MATERIAL_CALLBACK); the return value is unused.
bool drop_rolling_friction_between_unturnable(btManifoldPoint& point,
                                              const btCollisionObjectWrapper* a, int, int,
                                              const btCollisionObjectWrapper* b, int, int) {
  if (!turns_under_impulses(a->getCollisionObject()) &&
      !turns_under_impulses(b->getCollisionObject())) {
    point.m_combinedRollingFriction = 0;  // the solver adds the spinning row only with this
    point.m_combinedSpinningFriction = 0;
  }
  return false;
}

}  // namespace

void World::lock_rotation(btRigidBody& body) {
  body.setMassProps(body.getMass(), btVector3(0, 0, 0));
  body.updateInertiaTensor();
  body.setFlags(body.getFlags() & ~BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY);
  body.setCollisionFlags(body.getCollisionFlags() | btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK);
}

World::World(double gravity_mps2, int solver_iterations, double residual_threshold)
    : config_(std::make_unique<btDefaultCollisionConfiguration>(small_world_pools())),
      dispatcher_(std::make_unique<btCollisionDispatcher>(config_.get())),
      broadphase_(std::make_unique<btDbvtBroadphase>()),
      solver_(std::make_unique<btSequentialImpulseConstraintSolver>()),
      world_(std::make_unique<btDiscreteDynamicsWorld>(dispatcher_.get(), broadphase_.get(),
                                                       solver_.get(), config_.get())) {
  // Every world's contacts read Bullet's global callback, so it is set before the first world
  // steps, once: a later write would race with worlds stepping on other threads.
  static std::once_flag installed;
  std::call_once(installed,
                 [] { gContactAddedCallback = &drop_rolling_friction_between_unturnable; });
  world_->setGravity(btVector3(0, 0, static_cast<btScalar>(-gravity_mps2)));
  world_->getSolverInfo().m_numIterations = solver_iterations;
  world_->getSolverInfo().m_leastSquaresResidualThreshold =
      static_cast<btScalar>(residual_threshold);
  // Two friction directions with cached anchors: without them a squeezed object creeps
  // downward between the fingers (the robotics examples of Bullet enable the same).
  world_->getSolverInfo().m_solverMode |=
      SOLVER_USE_2_FRICTION_DIRECTIONS | SOLVER_ENABLE_FRICTION_DIRECTION_CACHING;
}

World::~World() {
  for (auto it = constraints_.rbegin(); it != constraints_.rend(); ++it)
    world_->removeConstraint(it->get());
  for (auto it = bodies_.rbegin(); it != bodies_.rend(); ++it) world_->removeRigidBody(it->get());
}

btRigidBody* World::add_box(const Eigen::Vector3d& half_extents_m, double mass_kg, double friction,
                            const btTransform& pose, ScriptedMotionState* kinematic) {
  auto shape = std::make_unique<btBoxShape>(btVector3(static_cast<btScalar>(half_extents_m.x()),
                                                      static_cast<btScalar>(half_extents_m.y()),
                                                      static_cast<btScalar>(half_extents_m.z())));
  shape->setMargin(0.001f);
  btVector3 inertia(0, 0, 0);
  if (mass_kg > 0.0) shape->calculateLocalInertia(static_cast<btScalar>(mass_kg), inertia);
  btMotionState* state = kinematic;
  if (!state) {
    auto owned = std::make_unique<btDefaultMotionState>(pose);
    state = owned.get();
    states_.push_back(std::move(owned));
  } else {
    kinematic->pose = pose;
  }
  btRigidBody::btRigidBodyConstructionInfo info(static_cast<btScalar>(mass_kg), state, shape.get(),
                                                inertia);
  info.m_friction = static_cast<btScalar>(friction);
  auto body = std::make_unique<btRigidBody>(info);
  if (kinematic) {
    body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
  }
  body->setActivationState(DISABLE_DEACTIVATION);
  btRigidBody* raw = body.get();
  world_->addRigidBody(raw);
  shapes_.push_back(std::move(shape));
  bodies_.push_back(std::move(body));
  return raw;
}

btRigidBody* World::add_support(double height_m, double friction) {
  const btTransform pose(btQuaternion::getIdentity(),
                         btVector3(0, 0, static_cast<btScalar>(height_m - 0.05)));
  return add_box({2.0, 2.0, 0.05}, 0.0, friction, pose);
}

btRigidBody* World::add_object(const ConvexDecomposition& decomposition, double mass_kg,
                               double friction, const RigidPose& pose, btTransform& principal,
                               const MassProperties* given) {
  auto model_compound = std::make_unique<btCompoundShape>();
  std::vector<btScalar> masses;
  std::vector<double> volumes = decomposition.piece_volumes_m3;
  if (volumes.size() != decomposition.hulls.size()) {
    volumes.clear();
    for (const auto& hull : decomposition.hulls) volumes.push_back(convex_hull_volume(hull));
  }
  double total_volume = 0.0;
  for (double& v : volumes) {
    v = std::max(v, 1e-12);
    total_volume += v;
  }
  std::vector<std::unique_ptr<btCollisionShape>> pieces;
  for (std::size_t i = 0; i < decomposition.hulls.size(); ++i) {
    // Each piece is centred on its own point centroid: the principal-axis computation takes a
    // child's transform origin as its centre of mass.
    const Eigen::Matrix3Xf& hull = decomposition.hulls[i];
    const Eigen::Vector3f centre = hull.rowwise().mean();
    auto piece = std::make_unique<HullShape>(Eigen::Matrix3Xf(hull.colwise() - centre));
    piece->setMargin(0.001f);
    model_compound->addChildShape(btTransform(btQuaternion::getIdentity(), to_bt(centre)),
                                  piece.get());
    masses.push_back(static_cast<btScalar>(mass_kg * volumes[i] / total_volume));
    pieces.push_back(std::move(piece));
  }
  btVector3 inertia;
  if (given) {
    // The file's inertia, diagonalised: its eigenvectors are the principal axes.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(given->inertia_per_kg_m2 * mass_kg);
    Eigen::Matrix3d axes = solver.eigenvectors();
    if (axes.determinant() < 0.0) axes.col(2) *= -1.0;
    const Eigen::Matrix3f a = axes.cast<float>();
    principal = btTransform(btMatrix3x3(a(0, 0), a(0, 1), a(0, 2), a(1, 0), a(1, 1), a(1, 2),
                                        a(2, 0), a(2, 1), a(2, 2)),
                            to_bt(given->centre_m));
    const Eigen::Vector3f moments = solver.eigenvalues().cast<float>();
    inertia = to_bt(moments);
  } else {
    model_compound->calculatePrincipalAxisTransform(masses.data(), principal, inertia);
  }
  // Re-express every piece in the principal frame, so the body's frame is its centre of mass.
  auto compound = std::make_unique<btCompoundShape>();
  for (int i = 0; i < model_compound->getNumChildShapes(); ++i)
    compound->addChildShape(principal.inverse() * model_compound->getChildTransform(i),
                            model_compound->getChildShape(i));
  auto state = std::make_unique<btDefaultMotionState>(to_bt(pose) * principal);
  btRigidBody::btRigidBodyConstructionInfo info(static_cast<btScalar>(mass_kg), state.get(),
                                                compound.get(), inertia);
  info.m_friction = static_cast<btScalar>(friction);
  info.m_rollingFriction = 0.0f;
  auto body = std::make_unique<btRigidBody>(info);
  body->setActivationState(DISABLE_DEACTIVATION);
  btRigidBody* raw = body.get();
  world_->addRigidBody(raw);
  for (auto& p : pieces) shapes_.push_back(std::move(p));
  shapes_.push_back(std::move(model_compound));
  shapes_.push_back(std::move(compound));
  states_.push_back(std::move(state));
  bodies_.push_back(std::move(body));
  return raw;
}

bool World::touching(const btCollisionObject* a, const btCollisionObject* b,
                     double tolerance_m) const {
  const int manifolds = dispatcher_->getNumManifolds();
  for (int m = 0; m < manifolds; ++m) {
    const btPersistentManifold* manifold = dispatcher_->getManifoldByIndexInternal(m);
    const bool pair = (manifold->getBody0() == a && manifold->getBody1() == b) ||
                      (manifold->getBody0() == b && manifold->getBody1() == a);
    if (!pair) continue;
    for (int c = 0; c < manifold->getNumContacts(); ++c)
      if (manifold->getContactPoint(c).getDistance() <= tolerance_m) return true;
  }
  return false;
}

bool World::within(const btCollisionObject* a, const btCollisionObject* b,
                   double tolerance_m) const {
  struct Nearest : btCollisionWorld::ContactResultCallback {
    btScalar limit;
    bool found = false;
    explicit Nearest(btScalar l) : limit(l) {}
    btScalar addSingleResult(btManifoldPoint& point, const btCollisionObjectWrapper*, int, int,
                             const btCollisionObjectWrapper*, int, int) override {
      if (point.getDistance() <= limit) found = true;
      return 0;
    }
  } nearest(static_cast<btScalar>(tolerance_m));
  world_->contactPairTest(const_cast<btCollisionObject*>(a), const_cast<btCollisionObject*>(b),
                          nearest);
  return nearest.found;
}

Eigen::Vector3f World::contact_normal(const btCollisionObject* a, const btCollisionObject* b,
                                      double tolerance_m) const {
  btVector3 sum(0, 0, 0);
  const int manifolds = dispatcher_->getNumManifolds();
  for (int m = 0; m < manifolds; ++m) {
    const btPersistentManifold* manifold = dispatcher_->getManifoldByIndexInternal(m);
    // Bullet's normal points from body 1 toward body 0 (normalWorldOnB is on B = body 1).
    float sign = 0.0f;
    if (manifold->getBody0() == a && manifold->getBody1() == b) sign = 1.0f;
    if (manifold->getBody0() == b && manifold->getBody1() == a) sign = -1.0f;
    if (sign == 0.0f) continue;
    for (int c = 0; c < manifold->getNumContacts(); ++c) {
      const btManifoldPoint& point = manifold->getContactPoint(c);
      if (point.getDistance() <= tolerance_m) sum += sign * point.m_normalWorldOnB;
    }
  }
  const Eigen::Vector3f normal = from_bt(sum);
  return normal.norm() > 1e-6f ? Eigen::Vector3f(normal.normalized()) : Eigen::Vector3f::Zero();
}

}  // namespace graspd::bullet
