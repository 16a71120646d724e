#pragma once
/// @file
/// One Bullet world (double precision; Bullet stays inside the .cpp) of a table and rigid
/// primitives under gravity: the one place where cairn's geometry becomes Bullet bodies (shapes,
/// margins, mass, friction). settle() and supportByRemoval() (physics.h) and the plan checker's
/// removal simulation run on it.
///
/// Frames and units: the scene frame of the table and the primitives; metres, seconds, radians,
/// kg; gravity in m/s^2. The table is a fixed body: a 5 cm thick prism below the table plane
/// over its hull (a half-space when the hull is empty). Objects are uniform solids of density
/// `PhysicsOptions::density`. A body's frame is the primitive's: a box's R_CB, a cylinder's
/// local z along its axis (bodyRotation()), a sphere's the scene frame's axes.
///
/// The caller validates the table, the primitives and the options (physics.h's functions do);
/// the world does not throw on them. Deterministic: the same calls give bit-identical states.
#include <cstddef>
#include <memory>
#include <set>
#include <utility>

#include <Eigen/Geometry>

#include "cairn/core/scene.h"
#include "cairn/synthetic/physics.h"

namespace cairn::synthetic {

/// A body to add: the primitive's sizes, a pose and a starting velocity.
struct PhysicsBody {
  int id = 0;           ///< the object id (not kTableId)
  Primitive shape;      ///< sizes; its own pose is replaced by position / rotation
  Eigen::Vector3d position = Eigen::Vector3d::Zero();            ///< of the centre, m
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  ///< of the body frame
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();            ///< m/s
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();    ///< rad/s
  bool fixed = false;  ///< a static body (held by a hand): no mass, does not move
};

class PhysicsWorld {
 public:
  /// The world with its table; no object yet.
  PhysicsWorld(const Table& table, const Eigen::Vector3d& gravity, const PhysicsOptions& options);
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  /// Adds a body; bodies are numbered 0, 1, ... in the order they are added.
  void add(const PhysicsBody& body);
  /// The body of a scene object at the object's pose, at rest.
  void add(const SceneObject& object);

  /// One fixed time step (options.time_step).
  void step();

  std::size_t size() const;
  int id(std::size_t i) const;
  Eigen::Vector3d position(std::size_t i) const;     ///< of the centre, m
  Eigen::Quaterniond rotation(std::size_t i) const;  ///< of the body frame (normalized)
  Eigen::Vector3d velocity(std::size_t i) const;         ///< m/s
  Eigen::Vector3d angularVelocity(std::size_t i) const;  ///< rad/s
  double speed(std::size_t i) const;                 ///< |velocity| as Bullet computes it, m/s
  double angularSpeed(std::size_t i) const;          ///< |angular velocity|, rad/s
  /// The body's primitive at its current pose.
  Primitive primitiveAt(std::size_t i) const;
  /// Moves body i, which must have been added fixed, to a pose before the next step, as a hand
  /// carries it (a kinematic body): Bullet gives it the velocity of that motion, so its contacts
  /// drag its neighbours by friction. @pre i < size() and body i was added fixed.
  void moveKinematic(std::size_t i, const Eigen::Vector3d& position,
                     const Eigen::Quaterniond& rotation);

  /// Unordered pairs of ids (a < b, the table is kTableId) nearer than options.contact_distance
  /// at the current poses: a contact point of Bullet's narrow phase (which finds penetrations)
  /// or a GJK distance (which finds small gaps: Bullet's box-box detector reports only overlaps).
  std::set<std::pair<int, int>> touchingPairs();

  /// The rotation of a primitive's body frame (see the file comment).
  static Eigen::Quaterniond bodyRotation(const Primitive& primitive);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cairn::synthetic
