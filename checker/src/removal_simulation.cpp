#include "cairn/checker/removal_simulation.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "cairn/core/error.h"
#include "cairn/synthetic/physics_world.h"

namespace cairn::checker {
namespace {

/// The state of one object between events.
using BodyState = synthetic::PhysicsBody;

/// Simulates the bodies with `fixed` held for removal_time; returns the free objects that
/// moved or turned too much, and updates the states.
std::set<int> simulate(const Scene& scene, std::vector<BodyState>* bodies,
                       const std::set<int>& fixed, const synthetic::PhysicsOptions& options) {
  synthetic::PhysicsWorld world(scene.table, scene.gravity, options);
  for (BodyState& b : *bodies) {
    b.fixed = fixed.count(b.id) > 0;
    world.add(b);
  }
  std::vector<double> moved(bodies->size(), 0.0), turned(bodies->size(), 0.0);
  std::vector<Eigen::Vector3d> p0;
  std::vector<Eigen::Quaterniond> q0;
  for (std::size_t i = 0; i < world.size(); ++i) {
    p0.push_back(world.position(i));
    q0.push_back(world.rotation(i));
  }
  const int steps = static_cast<int>(std::ceil(options.removal_time / options.time_step - 1e-9));
  for (int s = 0; s < steps; ++s) {
    world.step();
    for (std::size_t i = 0; i < world.size(); ++i) {
      moved[i] = std::max(moved[i], (world.position(i) - p0[i]).norm());
      turned[i] = std::max(turned[i], q0[i].angularDistance(world.rotation(i)));
    }
  }
  std::set<int> fell;
  for (std::size_t i = 0; i < world.size(); ++i) {
    BodyState& b = (*bodies)[i];
    b.position = world.position(i);
    b.rotation = world.rotation(i);
    if (fixed.count(b.id)) {
      b.velocity.setZero();
      b.angular_velocity.setZero();
      continue;
    }
    b.velocity = world.velocity(i);
    b.angular_velocity = world.angularVelocity(i);
    if (moved[i] > options.move_threshold || turned[i] > options.turn_threshold) fell.insert(b.id);
  }
  return fell;
}

}  // namespace

std::vector<std::vector<int>> simulateRemovals(const Scene& settled,
                                               const std::vector<RemovalEvent>& events,
                                               const synthetic::PhysicsOptions& options) {
  std::string why;
  if (!options.isValid(&why)) throw InputError("plan check physics: " + why);
  const std::string table_problem = settled.table.problem();
  throwInputErrorUnless(table_problem.empty(), "plan check physics: table: " + table_problem);
  std::vector<BodyState> bodies;
  for (const SceneObject& o : settled.objects) {
    const std::string problem = o.primitive.problem();
    throwInputErrorUnless(problem.empty(), "plan check physics: object " + std::to_string(o.id) +
                                               ": " + problem);
    BodyState b;
    b.id = o.id;
    b.shape = o.primitive;
    b.position = o.primitive.center();
    b.rotation = synthetic::PhysicsWorld::bodyRotation(o.primitive);
    bodies.push_back(b);
  }
  auto present = [&](int id) {
    return std::any_of(bodies.begin(), bodies.end(), [&](const BodyState& b) { return b.id == id; });
  };
  auto check = [&](const std::vector<int>& ids, const std::string& what) {
    for (int id : ids) {
      throwInputErrorUnless(present(id), "plan check physics: " + what + " object " +
                                             std::to_string(id) + ", which is not on the table");
    }
  };

  std::vector<std::vector<int>> out;
  for (const RemovalEvent& e : events) {
    std::set<int> fell;
    if (!e.released.empty()) {
      check(e.released, "releases");
      std::set<int> kept(e.held_before.begin(), e.held_before.end());
      for (int id : e.released) kept.erase(id);
      const std::set<int> f = simulate(settled, &bodies, kept, options);
      fell.insert(f.begin(), f.end());
    }
    if (e.remove >= 0) {
      check({e.remove}, "removes");
      check(e.brace, "braces");
      bodies.erase(std::remove_if(bodies.begin(), bodies.end(),
                                  [&](const BodyState& b) { return b.id == e.remove; }),
                   bodies.end());
      const std::set<int> f =
          simulate(settled, &bodies, std::set<int>(e.brace.begin(), e.brace.end()), options);
      fell.insert(f.begin(), f.end());
    }
    out.emplace_back(fell.begin(), fell.end());
  }
  return out;
}

}  // namespace cairn::checker
