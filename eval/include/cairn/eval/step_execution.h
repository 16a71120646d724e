#pragma once
/// @file
/// One removal step executed in the true world (Bullet, synthetic::PhysicsWorld, the settings of
/// the synthetic ground truth), with the removal plan's execution model of holds
/// (cairn/reasoning/removal_plan.h: a brace is kept while the plan's next step still needs it):
///  0. the objects held from the previous step that this step neither braces nor removes are
///     released (dynamic again at their poses) and the world is simulated, the other holds fixed;
///  1. the braced objects are fixed bodies at their poses; the removed object is taken out at
///     once, without pushing its neighbours (RemovalMotion::kTakeOut, as the ground truth by
///     removal does: no friction drag), or (kLift) lifted as the grasp schedule's lift does:
///     straight up against gravity by lift_height at lift_speed, a kinematic body whose contacts
///     drag its neighbours by friction, then carried away (taken out);
///  2. the braces not kept for the next step are released.
/// After each change the world is simulated for removal_time and then until it is at rest
/// (every body slower than rest_speed / rest_angular_speed for rest_time; at most settle_time).
/// An object is *disturbed* when at any time of the step it moved more than move_threshold or
/// turned more than turn_threshold from its pose at the step's start. An object whose centre
/// ends below the table plane (it fell off the table) is gone.
///
/// Frame: the scene's (normally the world frame W of cairn synth: table z = 0, +z up); metres,
/// radians, seconds. Deterministic: the same scene and step give bit-identical results.

#include <string>
#include <vector>

#include "cairn/core/primitive.h"
#include "cairn/core/scene.h"
#include "cairn/synthetic/physics.h"

namespace cairn::eval {
using cairn::toString;  // core's overloads stay visible beside this library's

/// What one step did.
struct StepOutcome {
  Scene after;                 ///< the world at rest after the step (removed and fallen out)
  std::vector<int> disturbed;  ///< ids of remaining objects that moved or turned (ascending)
  std::vector<int> fell_off;   ///< ids of objects that left the table (ascending; disturbed too)
  std::vector<int> held;       ///< ids still held after the step (the kept braces, ascending)
  /// Of `disturbed`, those that first moved while holds were let go (parts 0 and 2), ascending.
  std::vector<int> disturbed_on_release;
  double max_displacement = 0.0;  ///< m, largest motion of any remaining object
  double max_rotation = 0.0;      ///< rad, largest turn of any remaining object
};

/// How the removed object leaves (see the file comment).
struct RemovalMotion {
  enum class Kind { kTakeOut, kLift };
  Kind kind = Kind::kTakeOut;
  double lift_height = 0.10;  ///< m, > 0 (the grasp scheduler's default lift)
  double lift_speed = 0.10;   ///< m/s, > 0

  /// True when usable; otherwise false with the reason in *why (if not null).
  bool isValid(std::string* why) const;
};

/// "take-out" or "lift".
const char* toString(RemovalMotion::Kind kind);

/// What the robot does in one step (object ids of the scene).
struct StepCommand {
  std::vector<int> held;   ///< held since the previous step
  int remove = -1;         ///< taken out, or -1 (only release what is not braced)
  std::vector<int> brace;  ///< fixed while `remove` is taken out
  std::vector<int> keep;   ///< of the braces, still held after the step
};

/// Executes `command` (see the file comment).
/// @throws InputError when the options or the motion are invalid, the scene is unusable, or the
/// command names
///         an object that is not in the scene, braces the removed object, or keeps an object it
///         does not brace.
StepOutcome executeStep(const Scene& world, const StepCommand& command,
                        const synthetic::PhysicsOptions& options, const RemovalMotion& motion = {});

}  // namespace cairn::eval
