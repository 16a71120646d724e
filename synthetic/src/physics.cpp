#include "cairn/synthetic/physics.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <set>

#include "cairn/core/error.h"
#include "cairn/core/validation.h"
#include "cairn/synthetic/physics_world.h"

namespace cairn::synthetic {
namespace {

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

void validate(const Scene& scene, const PhysicsOptions& options, const char* who) {
  std::string why;
  if (!options.isValid(&why)) throw InputError(std::string(who) + ": " + why);
  const std::string table_problem = scene.table.problem();
  throwInputErrorUnless(table_problem.empty(), std::string(who) + ": table: " + table_problem);
  throwInputErrorUnless(scene.gravity.allFinite() && scene.gravity.norm() > 0.0,
                        std::string(who) + ": gravity must be finite and non-zero");
  std::set<int> ids;
  for (const SceneObject& object : scene.objects) {
    const std::string name = std::string(who) + ": object " + std::to_string(object.id);
    throwInputErrorUnless(object.id != kTableId, name + ": the id of the table");
    throwInputErrorUnless(ids.insert(object.id).second, name + ": repeated id");
    const std::string problem = object.primitive.problem();
    throwInputErrorUnless(problem.empty(), name + ": " + problem);
  }
}

/// The world of the scene's table and objects, without the object `excluded_id` (-1: none).
std::unique_ptr<PhysicsWorld> makeWorld(const Scene& scene, const PhysicsOptions& options,
                                        int excluded_id) {
  auto world = std::make_unique<PhysicsWorld>(scene.table, scene.gravity, options);
  for (const SceneObject& object : scene.objects) {
    if (object.id != excluded_id) world->add(object);
  }
  return world;
}

/// Records the largest motion of every body of a world from its pose at construction.
class MotionTracker {
 public:
  explicit MotionTracker(const PhysicsWorld& world) {
    for (std::size_t i = 0; i < world.size(); ++i) {
      start_position_.push_back(world.position(i));
      start_rotation_.push_back(world.rotation(i));
    }
    motion_.resize(world.size());
  }
  void update(const PhysicsWorld& world) {
    for (std::size_t i = 0; i < world.size(); ++i) {
      BodyMotion& m = motion_[i];
      m.displacement = std::max(m.displacement, (world.position(i) - start_position_[i]).norm());
      m.rotation = std::max(m.rotation, start_rotation_[i].angularDistance(world.rotation(i)));
    }
  }
  const std::vector<BodyMotion>& motion() const { return motion_; }

 private:
  std::vector<Eigen::Vector3d> start_position_;
  std::vector<Eigen::Quaterniond> start_rotation_;
  std::vector<BodyMotion> motion_;
};

int stepCount(double duration, double time_step) {
  return static_cast<int>(std::ceil(duration / time_step - 1e-9));
}

/// Simulates `world` for `duration` and returns the largest motion of each body.
std::vector<BodyMotion> simulateMotion(PhysicsWorld& world, double duration, double time_step) {
  MotionTracker tracker(world);
  const int steps = stepCount(duration, time_step);
  for (int s = 0; s < steps; ++s) {
    world.step();
    tracker.update(world);
  }
  return tracker.motion();
}

}  // namespace

bool PhysicsOptions::isValid(std::string* why) const {
  if (!positive(time_step) || time_step > 0.05) {
    return fail(why, "physics time_step must be positive and at most 0.05 s");
  }
  if (solver_iterations < 1 || solver_iterations > 10000) {
    return fail(why, "physics solver_iterations must be between 1 and 10000");
  }
  if (!std::isfinite(friction) || friction < 0.0) {
    return fail(why, "physics friction must be finite and non-negative");
  }
  if (!std::isfinite(restitution) || restitution < 0.0 || restitution > 1.0) {
    return fail(why, "physics restitution must be in [0, 1]");
  }
  if (!std::isfinite(rolling_friction) || rolling_friction < 0.0) {
    return fail(why, "physics rolling_friction must be finite and non-negative");
  }
  if (!positive(density)) return fail(why, "physics density must be positive");
  if (!positive(collision_margin)) return fail(why, "physics collision_margin must be positive");
  if (!positive(settle_time) || !positive(rest_time) || rest_time > settle_time) {
    return fail(why, "physics needs 0 < rest_time <= settle_time");
  }
  if (settle_time / time_step > 1e7 || removal_time / time_step > 1e7) {
    return fail(why, "physics times need more than 10^7 steps: time_step is too small");
  }
  if (!positive(rest_speed) || !positive(rest_angular_speed)) {
    return fail(why, "physics rest_speed and rest_angular_speed must be positive");
  }
  if (!positive(removal_time)) return fail(why, "physics removal_time must be positive");
  if (!positive(move_threshold) || !positive(turn_threshold)) {
    return fail(why, "physics move_threshold and turn_threshold must be positive");
  }
  if (!positive(contact_distance)) return fail(why, "physics contact_distance must be positive");
  return true;
}

Scene settle(const Scene& scene, const PhysicsOptions& options, SettleSummary* summary) {
  validate(scene, options, "settle");
  const std::unique_ptr<PhysicsWorld> owned = makeWorld(scene, options, /*excluded_id=*/-1);
  PhysicsWorld& world = *owned;
  MotionTracker tracker(world);
  const int max_steps = stepCount(options.settle_time, options.time_step);
  const int rest_steps = stepCount(options.rest_time, options.time_step);
  int still_steps = 0;
  int steps = 0;
  double speed = 0.0, angular_speed = 0.0;
  while (steps < max_steps && still_steps < rest_steps) {
    world.step();
    ++steps;
    tracker.update(world);
    speed = 0.0;
    angular_speed = 0.0;
    for (std::size_t i = 0; i < world.size(); ++i) {
      speed = std::max(speed, world.speed(i));
      angular_speed = std::max(angular_speed, world.angularSpeed(i));
    }
    const bool still = speed < options.rest_speed && angular_speed < options.rest_angular_speed;
    still_steps = still ? still_steps + 1 : 0;
  }
  Scene settled = scene;
  for (std::size_t i = 0; i < world.size(); ++i)
    settled.objects[i].primitive = world.primitiveAt(i);
  if (summary != nullptr) {
    summary->at_rest = still_steps >= rest_steps;
    summary->time = steps * options.time_step;
    summary->max_speed = speed;
    summary->max_angular_speed = angular_speed;
    summary->max_displacement = 0.0;
    for (const BodyMotion& m : tracker.motion()) {
      summary->max_displacement = std::max(summary->max_displacement, m.displacement);
    }
  }
  return settled;
}

Scene settle(const Scene& scene, const PhysicsOptions& options, bool* at_rest) {
  SettleSummary summary;
  Scene settled = settle(scene, options, &summary);
  if (at_rest != nullptr) *at_rest = summary.at_rest;
  return settled;
}

bool RemovalSupportTruth::directlySupports(int a, int b) const {
  return std::binary_search(direct.begin(), direct.end(), std::make_pair(a, b));
}

bool RemovalSupportTruth::transitivelySupports(int a, int b) const {
  return std::binary_search(transitive.begin(), transitive.end(), std::make_pair(a, b));
}

RemovalSupportTruth supportByRemoval(const Scene& settled, const PhysicsOptions& options) {
  validate(settled, options, "supportByRemoval");
  RemovalSupportTruth truth;
  for (const SceneObject& object : settled.objects) truth.objects.push_back(object.id);
  std::sort(truth.objects.begin(), truth.objects.end());

  // Contacts of the settled scene, and the baseline motion with nothing removed.
  std::set<std::pair<int, int>> touching;
  {
    const std::unique_ptr<PhysicsWorld> world = makeWorld(settled, options, -1);
    touching = world->touchingPairs();
    for (const BodyMotion& m : simulateMotion(*world, options.removal_time, options.time_step)) {
      truth.baseline.displacement = std::max(truth.baseline.displacement, m.displacement);
      truth.baseline.rotation = std::max(truth.baseline.rotation, m.rotation);
    }
  }
  truth.touching.assign(touching.begin(), touching.end());
  auto touches = [&](int a, int b) { return touching.count({std::min(a, b), std::max(a, b)}) > 0; };

  std::set<std::pair<int, int>> direct;
  for (int b : truth.objects) {
    if (touches(kTableId, b)) direct.insert({kTableId, b});
  }
  for (int a : truth.objects) {
    const std::unique_ptr<PhysicsWorld> world = makeWorld(settled, options, a);
    const std::vector<BodyMotion> motion =
        simulateMotion(*world, options.removal_time, options.time_step);
    for (std::size_t i = 0; i < world->size(); ++i) {
      const int b = world->id(i);
      const bool lost = motion[i].displacement > options.move_threshold ||
                        motion[i].rotation > options.turn_threshold;
      if (!lost) continue;
      truth.lost_state.emplace_back(a, b);
      if (touches(a, b)) direct.insert({a, b});
    }
  }
  std::sort(truth.lost_state.begin(), truth.lost_state.end());
  truth.direct.assign(direct.begin(), direct.end());

  // Transitive closure over the supporters (table and objects).
  std::map<int, std::set<int>> reach;
  for (const auto& [a, b] : direct) reach[a].insert(b);
  bool changed = true;
  while (changed) {
    changed = false;
    for (auto& [a, targets] : reach) {
      std::set<int> more;
      for (int b : targets) {
        auto it = reach.find(b);
        if (it == reach.end()) continue;
        for (int c : it->second) {
          if (c != a && !targets.count(c)) more.insert(c);
        }
      }
      if (!more.empty()) {
        targets.insert(more.begin(), more.end());
        changed = true;
      }
    }
  }
  for (const auto& [a, targets] : reach) {
    for (int b : targets) truth.transitive.emplace_back(a, b);
  }
  std::sort(truth.transitive.begin(), truth.transitive.end());
  return truth;
}

}  // namespace cairn::synthetic
