#pragma once
/// @file
/// Options of the offline plan checker (cairn/checker/plan_checker.h).
///
/// ## Collision resolution
/// Every path of a grasp schedule is a list of TCP waypoints X_CH (frame C) joined by straight
/// motions (cairn/planner/pose_path.h: linear in position, slerp in orientation). The checker
/// cuts each straight motion into n equal parts, n = max(1, ceil(|Δp| / max_translation_step),
/// ceil(Δθ / max_rotation_step)), and checks the hand (and a carried object) at each of the n + 1
/// poses. Consecutive checked poses are then at most `max_translation_step` apart in TCP position
/// and `max_rotation_step` apart in orientation, so no point of the hand moves more than
/// max_translation_step + hand radius · max_rotation_step between two checks (about 5 mm + 0.11 m ·
/// 2° ≈ 8.8 mm with the defaults). The checker reports that bound (PlanCheckReport::sweep_bound);
/// set `hand_margin` to at least half of it to make the check conservative between poses.
///
/// ## Monte Carlo
/// The `samples` scenes are the support graph's (estimateSupportGraph with these samples, seed,
/// contact and equilibrium options and `standing`): with `standing` the draws that stand
/// (cairn/reasoning/standing.h: a draw in which some object cannot be at rest contradicts the
/// observation), otherwise draws 0 .. samples-1 (the paper's posterior). With the same seed the
/// checker so sees the very scenes the removal planner reasoned over. The same samples feed the
/// physics check, which in addition leaves out the samples that collapse in Bullet before any
/// removal (physics_collapse_distance).

#include <cstdint>
#include <functional>
#include <string>

#include "cairn/planner/hand_model.h"
#include "cairn/planner/planning_scene.h"
#include "cairn/reasoning/contact_detector.h"
#include "cairn/reasoning/equilibrium_check.h"
#include "cairn/reasoning/support_graph.h"
#include "cairn/synthetic/physics.h"

namespace cairn::checker {

/// Dense collision checking of the schedule's paths (see the file comment). Metres, radians.
struct CollisionCheckOptions {
  /// Largest TCP translation between two checked poses, m (> 0).
  double max_translation_step = 0.005;
  /// Largest rotation between two checked poses, rad (> 0); 2 degrees.
  double max_rotation_step = 2.0 * 3.14159265358979323846 / 180.0;
  /// Grows the moving hand's boxes on every side, m (>= 0). 0 checks the hand as modelled.
  double hand_margin = 0.0;
  /// A carried (lifted) object is its mean primitive shrunk by this much, m (>= 0), so the
  /// resting contacts it is lifted from do not count (as the planner's CarriedObject::shrink).
  double carried_shrink = 0.008;
  /// How far a path's first waypoint may be from where the hand is, m and rad (>= 0).
  double continuity_tolerance = 1e-6;
  /// How the remaining objects' position uncertainty inflates them (planner's convention).
  planner::UncertaintyInflation inflation;

  /// True when every field is finite and in range; otherwise false with the reason in *why.
  bool isValid(std::string* why) const;
};

/// Options of checkPlan (see the file comment).
struct PlanCheckOptions {
  /// M: scenes sampled from the probabilistic scene (>= 1) for the risk and physics checks.
  int samples = 200;
  /// Seed of the sample streams (draw i uses splitSeed(seed, i)).
  std::uint64_t seed = 1;
  /// The standing-scene posterior (prob-rest, cairn/reasoning/support_graph.h); false: the
  /// paper's (prob). The support graph's default.
  bool standing = reasoning::SupportGraphOptions{}.standing;
  /// Per-step risk bound in [0, 1]: a removal is safe when its estimated risk <= epsilon.
  double epsilon = 0.1;
  /// Worker threads for the contact search of the samples (0: all cores); results do not
  /// depend on it.
  int threads = 0;

  /// The robot: gripper geometry and workspaces (the planner's defaults). The robot frame is
  /// taken from the schedule (GraspSchedule::X_CR), not re-derived.
  planner::HandModelOptions hands;
  CollisionCheckOptions collision;

  /// Static-equilibrium analysis of each sample (cairn/reasoning/equilibrium_model.h).
  reasoning::ContactOptions contact;
  reasoning::EquilibriumOptions equilibrium;

  /// Simulate the removals in Bullet on the samples (slow: seconds per schedule).
  bool physics = false;
  /// Sampled scenes simulated (-1: `samples`); the first ones of the same streams.
  int physics_samples = -1;
  /// Bullet settings: settling, removal_time, and what counts as falling (move_threshold,
  /// turn_threshold). The checker's default adds a rolling friction of 0.5 mm (hard objects on a
  /// table): with none, a sampled can lying on its side keeps rolling from its first contact
  /// impulse and the sample never settles.
  synthetic::PhysicsOptions physics_options = [] {
    synthetic::PhysicsOptions o;
    o.rolling_friction = 0.0005;
    return o;
  }();
  /// A simulated sample in which some object moves farther than this (m) while it settles,
  /// before any removal, has collapsed by itself: the observed scene stands, so the sample
  /// contradicts the observation and is left out (reported as physics_collapsed). Settling
  /// moves the objects of a sample by about their position uncertainty (millimetres).
  double physics_collapse_distance = 0.03;
  /// A step is unsafe when the fraction of simulated samples in which something falls during it
  /// exceeds this ([0, 1]; -1: epsilon).
  double physics_epsilon = -1.0;

  /// Called (on the calling thread) as the work advances: stage "paths" (0 of 1, then 1 of 1),
  /// "risk" (0 of 1, then 1 of 1), "physics" (after each simulated sample: done of
  /// physicsSamples()). May be empty; it must not throw.
  std::function<void(const char* stage, int done, int total)> progress;

  /// The physics samples actually used.
  int physicsSamples() const { return physics_samples < 0 ? samples : physics_samples; }
  /// The physics bound actually used.
  double physicsEpsilon() const { return physics_epsilon < 0.0 ? epsilon : physics_epsilon; }

  /// True when every field is in range; otherwise false with the reason in *why (if not null).
  bool isValid(std::string* why) const;
};

}  // namespace cairn::checker
