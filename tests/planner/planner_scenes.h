#pragma once
// Test helpers: hand-built scenes (synthetic::SceneBuilder's world frame W: table top z = 0, 1.2 m
// along x by 0.8 m along y, centred at the origin) and hand-built removal plans, so the planner's
// tests do not depend on the removal planner.
//
// With the default hand model the robot faces +x (the camera axis of W is vertical, so forward
// falls back to x) and its torso stands 5 cm behind the table's near edge x = -0.6: robot-frame
// x_R = x + 0.65. The hands reach x_R in [0, 0.85], i.e. x in [-0.65, 0.2].

#include <vector>

#include "cairn/planner/planning_scene.h"
#include "cairn/reasoning/removal_plan.h"
#include "cairn/synthetic/scene_builder.h"

namespace cairn::planner::testing {

inline reasoning::RemovalStep step(int remove, std::vector<int> brace = {}, double risk = 0.0) {
  reasoning::RemovalStep s;
  s.remove = remove;
  s.brace = std::move(brace);
  s.risk = risk;
  s.safe = risk <= 0.1;
  return s;
}

inline reasoning::RemovalPlan makePlan(const PlanningScene& scene,
                                       std::vector<reasoning::RemovalStep> steps,
                                       std::vector<int> held_at_end = {}) {
  reasoning::RemovalPlan p;
  p.objects = scene.objectIds();
  p.steps = std::move(steps);
  p.held_at_end = std::move(held_at_end);
  p.complete = true;
  return p;
}

// Clear the table in id order (top objects must have larger ids in the scenes that use it).
inline reasoning::RemovalPlan clearInOrder(const PlanningScene& scene,
                                           const std::vector<int>& order) {
  std::vector<reasoning::RemovalStep> steps;
  for (int id : order) steps.push_back(step(id));
  return makePlan(scene, steps);
}

// Three objects side by side: a box, an upright cylinder and a sphere.
inline PlanningScene sideBySide(double inflation = 0.005) {
  synthetic::SceneBuilder b;
  b.addBoxOnTable({0.06, 0.06, 0.10}, -0.30, 0.12, 0.3);
  b.addUprightCylinderOnTable(0.03, 0.12, -0.30, -0.10);
  b.addSphereOnTable(0.035, -0.15, 0.0);
  return planningSceneFrom(b.scene(), inflation, "side-by-side");
}

// A flat box with a smaller box on top and a can beside them.
inline PlanningScene stack(double inflation = 0.004) {
  synthetic::SceneBuilder b;
  const int base = b.addBoxOnTable({0.20, 0.08, 0.05}, -0.30, 0.0);
  b.addBoxOn(base, {0.07, 0.07, 0.07}, 0.0, 0.0, 0.2);
  b.addUprightCylinderOnTable(0.035, 0.11, -0.15, 0.20);
  return planningSceneFrom(b.scene(), inflation, "stack");
}

// A target (id 2) behind a tall thin wall (id 3) that blocks the straight way from the left
// hand's home, so the motion planner has to go around or over it.
inline PlanningScene walled(double inflation = 0.004) {
  synthetic::SceneBuilder b;
  b.addBoxOnTable({0.05, 0.05, 0.08}, -0.20, 0.30);
  b.addBoxOnTable({0.02, 0.36, 0.42}, -0.36, 0.30);
  return planningSceneFrom(b.scene(), inflation, "walled");
}

// A target (id 2) boxed in by four taller neighbours 5 mm away.
inline PlanningScene surrounded(double inflation = 0.004) {
  synthetic::SceneBuilder b;
  const double x = -0.30, y = 0.0, gap = 0.005;
  b.addBoxOnTable({0.05, 0.05, 0.08}, x, y);
  const double off = 0.025 + gap + 0.03;
  b.addBoxOnTable({0.06, 0.18, 0.14}, x - off, y);
  b.addBoxOnTable({0.06, 0.18, 0.14}, x + off, y);
  b.addBoxOnTable({0.05, 0.06, 0.14}, x, y - off);
  b.addBoxOnTable({0.05, 0.06, 0.14}, x, y + off);
  return planningSceneFrom(b.scene(), inflation, "surrounded");
}

// The paper's Fig. 5 situation: a long flat box (id 2) with a can (id 3) standing on one end.
inline PlanningScene bracing(double inflation = 0.004) {
  synthetic::SceneBuilder b;
  const int box = b.addBoxOnTable({0.08, 0.30, 0.05}, -0.30, 0.0);
  b.addUprightCylinderOn(box, 0.035, 0.12, 0.0, 0.10);
  return planningSceneFrom(b.scene(), inflation, "bracing");
}

// 16 objects on a 4 x 4 grid (boxes, cylinders, spheres), 13 cm apart.
inline PlanningScene grid16(double inflation = 0.004) {
  synthetic::SceneBuilder b;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      const double x = -0.45 + 0.13 * i, y = -0.195 + 0.13 * j;
      switch ((i + j) % 3) {
        case 0:
          b.addBoxOnTable({0.05, 0.06, 0.07 + 0.01 * j}, x, y, 0.2 * i);
          break;
        case 1:
          b.addUprightCylinderOnTable(0.028, 0.10, x, y);
          break;
        default:
          b.addSphereOnTable(0.03, x, y);
          break;
      }
    }
  }
  return planningSceneFrom(b.scene(), inflation, "grid16");
}

}  // namespace cairn::planner::testing
