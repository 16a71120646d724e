#include "cairn/synthetic/physics_world.h"

#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

static_assert(sizeof(btScalar) == sizeof(double),
              "cairn's physics needs Bullet in double precision (BT_USE_DOUBLE_PRECISION)");

namespace cairn::synthetic {
namespace {

btVector3 toBt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3d fromBt(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }
btQuaternion toBt(const Eigen::Quaterniond& q) { return btQuaternion(q.x(), q.y(), q.z(), q.w()); }
Eigen::Quaterniond fromBt(const btQuaternion& q) {
  return Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z());
}

}  // namespace

struct PhysicsWorld::Impl {
  explicit Impl(const PhysicsOptions& o)
      : options(o),
        dispatcher(&configuration),
        world(&dispatcher, &broadphase, &solver, &configuration) {}

  ~Impl() {
    for (int i = world.getNumCollisionObjects() - 1; i >= 0; --i) {
      world.removeCollisionObject(world.getCollisionObjectArray()[i]);
    }
  }

  void configure(btRigidBody& body, int id) const {
    // Bullet combines the two bodies' coefficients of a contact as their product (friction,
    // restitution): every body gets the square root, so every contact has the option's value.
    body.setFriction(std::sqrt(options.friction));
    body.setRestitution(std::sqrt(options.restitution));
    // Rolling and spinning friction combine as r0 f1 + r1 f0.
    const double rolling = options.friction > 0.0
                               ? options.rolling_friction / (2.0 * std::sqrt(options.friction))
                               : 0.0;
    body.setRollingFriction(rolling);
    body.setSpinningFriction(rolling);
    body.setActivationState(DISABLE_DEACTIVATION);
    body.setUserIndex(id);
  }

  /// Adds a rigid body of `shape` at `pose` (static when mass is 0) and keeps what it made.
  btRigidBody* add(std::unique_ptr<btCollisionShape> shape, const btTransform& pose, double mass,
                   int id) {
    btVector3 inertia(0, 0, 0);
    if (mass > 0.0) shape->calculateLocalInertia(mass, inertia);
    auto motion = std::make_unique<btDefaultMotionState>(pose);
    btRigidBody::btRigidBodyConstructionInfo info(mass, motion.get(), shape.get(), inertia);
    auto body = std::make_unique<btRigidBody>(info);
    configure(*body, id);
    world.addRigidBody(body.get());
    btRigidBody* raw = body.get();
    shapes.push_back(std::move(shape));
    motions.push_back(std::move(motion));
    owned.push_back(std::move(body));
    return raw;
  }

  void addTable(const Table& table) {
    const Eigen::Vector3d n = table.normal.normalized();
    std::unique_ptr<btCollisionShape> shape;
    if (table.hull.size() >= 3) {
      // A prism 5 cm deep under the hull; its points sit one margin below the plane so that the
      // margin (added outwards) puts the top face exactly on the plane.
      auto hull = std::make_unique<btConvexHullShape>();
      const double margin = options.collision_margin;
      for (const Eigen::Vector3d& p : table.hull) {
        const Eigen::Vector3d top = table.project(p) - margin * n;
        hull->addPoint(toBt(top), false);
        hull->addPoint(toBt(top - 0.05 * n), false);
      }
      hull->recalcLocalAabb();
      hull->setMargin(margin);
      shape = std::move(hull);
    } else {
      // The plane n.p + offset = 0 as a half-space.
      shape = std::make_unique<btStaticPlaneShape>(toBt(n), -table.offset);
    }
    btTransform pose;
    pose.setIdentity();
    table_body = add(std::move(shape), pose, 0.0, kTableId);
  }

  /// Distance between two bodies' shapes (margins included), m; +infinity when their bounding
  /// boxes are farther apart than the contact distance or the shapes are not convex.
  double distance(const btRigidBody& a, const btRigidBody& b) const {
    const double infinity = std::numeric_limits<double>::infinity();
    btVector3 a_min, a_max, b_min, b_max;
    a.getAabb(a_min, a_max);
    b.getAabb(b_min, b_max);
    const btScalar d = options.contact_distance;
    for (int k = 0; k < 3; ++k) {
      if (a_min[k] > b_max[k] + d || b_min[k] > a_max[k] + d) return infinity;
    }
    const btCollisionShape* sa = a.getCollisionShape();
    const btCollisionShape* sb = b.getCollisionShape();
    if (sa->getShapeType() == STATIC_PLANE_PROXYTYPE ||
        sb->getShapeType() == STATIC_PLANE_PROXYTYPE) {
      // Half-space: distance of the body's lowest point (its support point against the normal).
      const bool a_is_plane = sa->getShapeType() == STATIC_PLANE_PROXYTYPE;
      const auto* plane = static_cast<const btStaticPlaneShape*>(a_is_plane ? sa : sb);
      const btRigidBody& other = a_is_plane ? b : a;
      if (!other.getCollisionShape()->isConvex()) return infinity;
      const auto* convex = static_cast<const btConvexShape*>(other.getCollisionShape());
      const btTransform& X = other.getWorldTransform();
      const btVector3 n = plane->getPlaneNormal();
      const btVector3 lowest =
          X * convex->localGetSupportingVertex(X.getBasis().transpose() * (-n));
      return n.dot(lowest) - plane->getPlaneConstant();
    }
    if (!sa->isConvex() || !sb->isConvex()) return infinity;
    btVoronoiSimplexSolver simplex;
    btGjkEpaPenetrationDepthSolver epa;
    btGjkPairDetector gjk(static_cast<const btConvexShape*>(sa),
                          static_cast<const btConvexShape*>(sb), &simplex, &epa);
    btDiscreteCollisionDetectorInterface::ClosestPointInput input;
    input.m_transformA = a.getWorldTransform();
    input.m_transformB = b.getWorldTransform();
    btPointCollector result;
    gjk.getClosestPoints(input, result, nullptr);
    return result.m_hasResult ? static_cast<double>(result.m_distance) : infinity;
  }

  PhysicsOptions options;
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher;
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btMotionState>> motions;
  std::vector<std::unique_ptr<btRigidBody>> owned;
  std::vector<int> ids;
  std::vector<Primitive> primitives;
  std::vector<btRigidBody*> bodies;  ///< the objects, in the order added
  btRigidBody* table_body = nullptr;
};

PhysicsWorld::PhysicsWorld(const Table& table, const Eigen::Vector3d& gravity,
                           const PhysicsOptions& options)
    : impl_(std::make_unique<Impl>(options)) {
  impl_->world.setGravity(toBt(gravity));
  btContactSolverInfo& info = impl_->world.getSolverInfo();
  info.m_numIterations = options.solver_iterations;
  info.m_splitImpulse = 1;
  // Two friction directions per contact: with one, resting contacts creep (a leaning plank
  // slides down by degrees per second even at friction 1).
  info.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS | SOLVER_ENABLE_FRICTION_DIRECTION_CACHING;
  impl_->addTable(table);
}

PhysicsWorld::~PhysicsWorld() = default;

void PhysicsWorld::add(const PhysicsBody& b) {
  const PhysicsOptions& options = impl_->options;
  const Primitive& p = b.shape;
  std::unique_ptr<btCollisionShape> shape;
  if (const Box* box = p.box()) {
    shape = std::make_unique<btBoxShape>(toBt(0.5 * box->size));
    shape->setMargin(std::min(options.collision_margin, 0.1 * box->size.minCoeff()));
  } else if (const Cylinder* c = p.cylinder()) {
    shape = std::make_unique<btCylinderShapeZ>(btVector3(c->radius, c->radius, 0.5 * c->height));
    shape->setMargin(
        std::min(options.collision_margin, 0.1 * std::min(c->radius, 0.5 * c->height)));
  } else {
    shape = std::make_unique<btSphereShape>(p.sphere()->radius);
  }
  const double mass = b.fixed ? 0.0 : options.density * p.volume();
  const btTransform pose(toBt(b.rotation), toBt(b.position));
  btRigidBody* body = impl_->add(std::move(shape), pose, mass, b.id);
  if (!b.fixed) {
    body->setLinearVelocity(toBt(b.velocity));
    body->setAngularVelocity(toBt(b.angular_velocity));
  }
  impl_->ids.push_back(b.id);
  impl_->primitives.push_back(p);
  impl_->bodies.push_back(body);
}

void PhysicsWorld::add(const SceneObject& object) {
  PhysicsBody b;
  b.id = object.id;
  b.shape = object.primitive;
  b.position = object.primitive.center();
  b.rotation = bodyRotation(object.primitive);
  add(b);
}

void PhysicsWorld::step() { impl_->world.stepSimulation(impl_->options.time_step, 0); }

std::size_t PhysicsWorld::size() const { return impl_->bodies.size(); }
int PhysicsWorld::id(std::size_t i) const { return impl_->ids[i]; }

Eigen::Vector3d PhysicsWorld::position(std::size_t i) const {
  return fromBt(impl_->bodies[i]->getCenterOfMassTransform().getOrigin());
}
Eigen::Quaterniond PhysicsWorld::rotation(std::size_t i) const {
  return fromBt(impl_->bodies[i]->getCenterOfMassTransform().getRotation()).normalized();
}
Eigen::Vector3d PhysicsWorld::velocity(std::size_t i) const {
  return fromBt(impl_->bodies[i]->getLinearVelocity());
}
Eigen::Vector3d PhysicsWorld::angularVelocity(std::size_t i) const {
  return fromBt(impl_->bodies[i]->getAngularVelocity());
}
double PhysicsWorld::speed(std::size_t i) const {
  return impl_->bodies[i]->getLinearVelocity().length();
}
double PhysicsWorld::angularSpeed(std::size_t i) const {
  return impl_->bodies[i]->getAngularVelocity().length();
}

Primitive PhysicsWorld::primitiveAt(std::size_t i) const {
  const Primitive& original = impl_->primitives[i];
  const Eigen::Vector3d c = position(i);
  const Eigen::Quaterniond q = rotation(i);
  if (const Box* box = original.box()) {
    Box moved = *box;
    moved.center = c;
    moved.R_CB = q;
    return moved;
  }
  if (const Cylinder* cylinder = original.cylinder()) {
    Cylinder moved = *cylinder;
    moved.center = c;
    moved.axis = (q * Eigen::Vector3d::UnitZ()).normalized();
    return moved;
  }
  Sphere moved = *original.sphere();
  moved.center = c;
  return moved;
}

void PhysicsWorld::moveKinematic(std::size_t i, const Eigen::Vector3d& position,
                                 const Eigen::Quaterniond& rotation) {
  btRigidBody* body = impl_->bodies[i];
  if (!(body->getCollisionFlags() & btCollisionObject::CF_KINEMATIC_OBJECT)) {
    body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    body->setActivationState(DISABLE_DEACTIVATION);
  }
  body->getMotionState()->setWorldTransform(btTransform(toBt(rotation), toBt(position)));
}

std::set<std::pair<int, int>> PhysicsWorld::touchingPairs() {
  Impl& w = *impl_;
  w.world.performDiscreteCollisionDetection();
  std::set<std::pair<int, int>> pairs;
  for (int m = 0; m < w.dispatcher.getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = w.dispatcher.getManifoldByIndexInternal(m);
    bool touching = false;
    for (int c = 0; c < manifold->getNumContacts(); ++c) {
      if (manifold->getContactPoint(c).getDistance() < w.options.contact_distance) touching = true;
    }
    if (!touching) continue;
    const int a = manifold->getBody0()->getUserIndex();
    const int b = manifold->getBody1()->getUserIndex();
    if (a == b) continue;
    pairs.insert({std::min(a, b), std::max(a, b)});
  }
  std::vector<btRigidBody*> all = w.bodies;
  all.push_back(w.table_body);
  for (std::size_t i = 0; i < all.size(); ++i) {
    for (std::size_t j = i + 1; j < all.size(); ++j) {
      const int a = all[i]->getUserIndex();
      const int b = all[j]->getUserIndex();
      const std::pair<int, int> key{std::min(a, b), std::max(a, b)};
      if (pairs.count(key)) continue;
      if (w.distance(*all[i], *all[j]) < w.options.contact_distance) pairs.insert(key);
    }
  }
  return pairs;
}

Eigen::Quaterniond PhysicsWorld::bodyRotation(const Primitive& p) {
  if (const Box* b = p.box()) return b->R_CB.normalized();
  if (const Cylinder* c = p.cylinder()) {
    return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), c->axis.normalized());
  }
  return Eigen::Quaterniond::Identity();
}

}  // namespace cairn::synthetic
