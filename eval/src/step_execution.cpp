#include "cairn/eval/step_execution.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "cairn/core/error.h"
#include "cairn/synthetic/physics_world.h"

namespace cairn::eval {
namespace {

using Body = synthetic::PhysicsBody;

/// Largest motion per body from its pose at the step's start.
struct Motion {
  std::vector<double> moved, turned;
};

/// Simulates `bodies` (the fixed ones held) for removal_time and then until at rest (at most
/// settle_time in all); updates the bodies' states, the motion from `start` and the primitives at
/// the final poses.
void simulate(const Scene& world, std::vector<Body>* bodies, const std::vector<Body>& start,
              const synthetic::PhysicsOptions& options, Motion* motion,
              std::vector<Primitive>* final_shapes) {
  synthetic::PhysicsWorld sim(world.table, world.gravity, options);
  for (const Body& b : *bodies) sim.add(b);
  const int min_steps =
      static_cast<int>(std::ceil(options.removal_time / options.time_step - 1e-9));
  const int max_steps =
      std::max(min_steps, static_cast<int>(std::ceil(options.settle_time / options.time_step)));
  const int rest_steps = static_cast<int>(std::ceil(options.rest_time / options.time_step - 1e-9));
  int still = 0;
  for (int s = 0; s < max_steps; ++s) {
    sim.step();
    bool all_still = true;
    for (std::size_t i = 0; i < sim.size(); ++i) {
      motion->moved[i] = std::max(motion->moved[i], (sim.position(i) - start[i].position).norm());
      motion->turned[i] =
          std::max(motion->turned[i], start[i].rotation.angularDistance(sim.rotation(i)));
      // A body below the table plane is falling to nowhere: it does not count for rest.
      const bool gone = world.table.height(sim.position(i)) < 0.0;
      all_still = all_still && (gone || (sim.speed(i) < options.rest_speed &&
                                         sim.angularSpeed(i) < options.rest_angular_speed));
    }
    still = all_still ? still + 1 : 0;
    if (s + 1 >= min_steps && still >= rest_steps) break;
  }
  final_shapes->clear();
  for (std::size_t i = 0; i < sim.size(); ++i) {
    final_shapes->push_back(sim.primitiveAt(i));
    Body& b = (*bodies)[i];
    b.position = sim.position(i);
    b.rotation = sim.rotation(i);
    b.velocity = b.fixed ? Eigen::Vector3d::Zero() : sim.velocity(i);
    b.angular_velocity = b.fixed ? Eigen::Vector3d::Zero() : sim.angularVelocity(i);
  }
}

/// Lifts body `lifted` (fixed) straight up against gravity as a kinematic body by
/// motion.lift_height at motion.lift_speed, the others simulated (the fixed ones held); updates
/// the bodies' states and the motion from `start` (of every body but the lifted one).
void lift(const Scene& world, std::vector<Body>* bodies, std::size_t lifted,
          const std::vector<Body>& start, const synthetic::PhysicsOptions& options,
          const RemovalMotion& removal, Motion* motion) {
  synthetic::PhysicsWorld sim(world.table, world.gravity, options);
  for (const Body& b : *bodies) sim.add(b);
  const Eigen::Vector3d up = -world.gravity.normalized();
  const Eigen::Vector3d from = (*bodies)[lifted].position;
  const Eigen::Quaterniond rotation = (*bodies)[lifted].rotation;
  const int steps = std::max(
      1, static_cast<int>(std::ceil(removal.lift_height / removal.lift_speed / options.time_step)));
  for (int s = 1; s <= steps; ++s) {
    sim.moveKinematic(lifted, from + up * (removal.lift_height * s / steps), rotation);
    sim.step();
    for (std::size_t i = 0; i < sim.size(); ++i) {
      if (i == lifted) continue;
      motion->moved[i] = std::max(motion->moved[i], (sim.position(i) - start[i].position).norm());
      motion->turned[i] =
          std::max(motion->turned[i], start[i].rotation.angularDistance(sim.rotation(i)));
    }
  }
  for (std::size_t i = 0; i < sim.size(); ++i) {
    Body& b = (*bodies)[i];
    b.position = sim.position(i);
    b.rotation = sim.rotation(i);
    b.velocity = b.fixed ? Eigen::Vector3d::Zero() : sim.velocity(i);
    b.angular_velocity = b.fixed ? Eigen::Vector3d::Zero() : sim.angularVelocity(i);
  }
}

}  // namespace

bool RemovalMotion::isValid(std::string* why) const {
  if (!(lift_height > 0.0) || !std::isfinite(lift_height) || !(lift_speed > 0.0) ||
      !std::isfinite(lift_speed)) {
    if (why) *why = "lift_height and lift_speed must be positive and finite";
    return false;
  }
  return true;
}

const char* toString(RemovalMotion::Kind kind) {
  return kind == RemovalMotion::Kind::kLift ? "lift" : "take-out";
}

StepOutcome executeStep(const Scene& world, const StepCommand& command,
                        const synthetic::PhysicsOptions& options, const RemovalMotion& removal) {
  std::string why;
  if (!options.isValid(&why)) throw InputError("trial physics: " + why);
  if (!removal.isValid(&why)) throw InputError("trial removal motion: " + why);
  const std::string table_problem = world.table.problem();
  throwInputErrorUnless(table_problem.empty(), "trial physics: table: " + table_problem);
  const int remove = command.remove;
  throwInputErrorUnless(remove < 0 || world.indexOf(remove) >= 0,
                        "trial step: object " + std::to_string(remove) + " is not on the table");
  const std::set<int> held(command.held.begin(), command.held.end());
  const std::set<int> brace(command.brace.begin(), command.brace.end());
  const std::set<int> keep(command.keep.begin(), command.keep.end());
  for (int id : held) {
    throwInputErrorUnless(world.indexOf(id) >= 0,
                          "trial step: holds object " + std::to_string(id) + ", not on the table");
  }
  for (int id : brace) {
    throwInputErrorUnless(world.indexOf(id) >= 0 && id != remove,
                          "trial step: cannot brace object " + std::to_string(id));
  }
  for (int id : keep) {
    throwInputErrorUnless(brace.count(id) > 0,
                          "trial step: keeps object " + std::to_string(id) + " it does not brace");
  }
  std::vector<Body> bodies;
  for (const SceneObject& o : world.objects) {
    const std::string problem = o.primitive.problem();
    throwInputErrorUnless(problem.empty(),
                          "trial physics: object " + std::to_string(o.id) + ": " + problem);
    Body b;
    b.id = o.id;
    b.shape = o.primitive;
    b.position = o.primitive.center();
    b.rotation = synthetic::PhysicsWorld::bodyRotation(o.primitive);
    b.fixed = held.count(o.id) > 0;
    bodies.push_back(b);
  }
  StepOutcome out;
  std::vector<Body> start = bodies;
  Motion motion{std::vector<double>(bodies.size(), 0.0), std::vector<double>(bodies.size(), 0.0)};
  std::vector<Primitive> shapes;
  for (const SceneObject& o : world.objects) shapes.push_back(o.primitive);
  // 0. Holds this step does not need are let go.
  bool released = false;
  for (Body& b : bodies) {
    if (b.fixed && !brace.count(b.id) && b.id != remove) {
      b.fixed = false;
      released = true;
    }
  }
  // Objects first disturbed while holds were let go (parts 0 and 2).
  std::set<int> on_release;
  const auto disturbedNow = [&](std::set<int>* into, const std::set<int>& except) {
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      if ((motion.moved[i] > options.move_threshold || motion.turned[i] > options.turn_threshold) &&
          !except.count(bodies[i].id)) {
        into->insert(bodies[i].id);
      }
    }
  };
  if (released) {
    simulate(world, &bodies, start, options, &motion, &shapes);
    disturbedNow(&on_release, {});
  }
  // 1. The removed object is taken out (lifted first) with the braces fixed.
  if (remove >= 0) {
    if (removal.kind == RemovalMotion::Kind::kLift) {
      for (Body& b : bodies) b.fixed = brace.count(b.id) > 0 || b.id == remove;
      for (std::size_t i = 0; i < bodies.size(); ++i) {
        if (bodies[i].id == remove) lift(world, &bodies, i, start, options, removal, &motion);
      }
    }
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      if (bodies[i].id != remove) continue;
      bodies.erase(bodies.begin() + static_cast<long>(i));
      start.erase(start.begin() + static_cast<long>(i));
      motion.moved.erase(motion.moved.begin() + static_cast<long>(i));
      motion.turned.erase(motion.turned.begin() + static_cast<long>(i));
      break;
    }
    for (Body& b : bodies) b.fixed = brace.count(b.id) > 0;
    simulate(world, &bodies, start, options, &motion, &shapes);
    // 2. The braces not kept are let go.
    released = false;
    for (Body& b : bodies) {
      if (b.fixed && !keep.count(b.id)) {
        b.fixed = false;
        released = true;
      }
    }
    std::set<int> on_removal;
    disturbedNow(&on_removal, on_release);
    if (released) {
      simulate(world, &bodies, start, options, &motion, &shapes);
      std::set<int> known = on_release;
      known.insert(on_removal.begin(), on_removal.end());
      disturbedNow(&on_release, known);
    }
  }
  out.disturbed_on_release.assign(on_release.begin(), on_release.end());

  out.after.table = world.table;
  out.after.gravity = world.gravity;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const Body& b = bodies[i];
    out.max_displacement = std::max(out.max_displacement, motion.moved[i]);
    out.max_rotation = std::max(out.max_rotation, motion.turned[i]);
    if (motion.moved[i] > options.move_threshold || motion.turned[i] > options.turn_threshold) {
      out.disturbed.push_back(b.id);
    }
    if (world.table.height(b.position) < 0.0) {
      out.fell_off.push_back(b.id);
      continue;
    }
    out.after.objects.push_back({b.id, shapes[i]});
  }
  for (const Body& b : bodies) {
    if (b.fixed && world.table.height(b.position) >= 0.0) out.held.push_back(b.id);
  }
  std::sort(out.held.begin(), out.held.end());
  std::sort(out.disturbed.begin(), out.disturbed.end());
  std::sort(out.fell_off.begin(), out.fell_off.end());
  return out;
}

}  // namespace cairn::eval
