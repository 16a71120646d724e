#pragma once
/// @file
/// A removal sequence simulated in Bullet (synthetic::PhysicsWorld, double precision), with
/// braced objects held still: the physics part of the plan checker.
///
/// The scene should be at rest (synthetic::settle). Each event then runs on the current state:
/// 1. if it releases objects, they become free (dynamic) and the world is simulated for
///    PhysicsOptions::removal_time with the kept holds fixed;
/// 2. if it removes an object, the object is taken out at once and the world is simulated for
///    removal_time with the event's braces fixed (static bodies at their current poses).
/// An object *falls* in an event when, in either part, it moves more than move_threshold or turns
/// more than turn_threshold from its pose at the part's start while it is free. Positions and
/// velocities carry over from event to event. Bodies, friction and contact settings are those of
/// the synthetic ground truth (cairn/synthetic/physics_world.h: a fixed table prism under the
/// hull, or a half-space; uniform density).

#include <vector>

#include "cairn/core/scene.h"
#include "cairn/synthetic/physics.h"

namespace cairn::checker {

/// One event of a removal sequence (see the file comment). Ids are object ids of the scene.
struct RemovalEvent {
  std::vector<int> held_before;  ///< fixed when the event starts
  std::vector<int> released;     ///< of those, made free first
  int remove = -1;               ///< object taken out, or -1 (a release only)
  std::vector<int> brace;        ///< fixed while `remove` is taken out
};

/// Per event, the ids of the objects that fell (ascending).
/// @throws InputError when the options are invalid, the scene is unusable (as synthetic::settle)
///         or an event names an object that is not in the scene or already removed.
std::vector<std::vector<int>> simulateRemovals(const Scene& settled,
                                               const std::vector<RemovalEvent>& events,
                                               const synthetic::PhysicsOptions& options);

}  // namespace cairn::checker
