#include "cairn/checker/plan_check_options.h"

#include <cmath>

#include "cairn/core/limits.h"
#include "cairn/core/validation.h"

namespace cairn::checker {

bool CollisionCheckOptions::isValid(std::string* why) const {
  if (!std::isfinite(max_translation_step) || max_translation_step <= 0.0) {
    return fail(why, "collision max_translation_step must be positive");
  }
  if (!std::isfinite(max_rotation_step) || max_rotation_step <= 0.0) {
    return fail(why, "collision max_rotation_step must be positive");
  }
  if (!std::isfinite(hand_margin) || hand_margin < 0.0) {
    return fail(why, "collision hand_margin must be finite and >= 0");
  }
  if (!std::isfinite(carried_shrink) || carried_shrink < 0.0) {
    return fail(why, "collision carried_shrink must be finite and >= 0");
  }
  if (!std::isfinite(continuity_tolerance) || continuity_tolerance < 0.0) {
    return fail(why, "collision continuity_tolerance must be finite and >= 0");
  }
  return inflation.isValid(why);
}

bool PlanCheckOptions::isValid(std::string* why) const {
  if (samples < 1) return fail(why, "samples must be at least 1");
  if (static_cast<std::uint64_t>(samples) > limits::kMaxSamples) {
    return fail(why, "samples " + std::to_string(samples) + " exceeds the limit of " +
                         std::to_string(limits::kMaxSamples) + " (cairn::limits::kMaxSamples)");
  }
  if (!std::isfinite(epsilon) || epsilon < 0.0 || epsilon > 1.0) {
    return fail(why, "epsilon must be in [0, 1]");
  }
  if (threads < 0) return fail(why, "threads must be >= 0");
  if (physics_samples < -1 || physics_samples == 0) {
    return fail(why, "physics_samples must be -1 (samples) or at least 1");
  }
  if (physics_epsilon != -1.0 &&
      (!std::isfinite(physics_epsilon) || physics_epsilon < 0.0 || physics_epsilon > 1.0)) {
    return fail(why, "physics_epsilon must be -1 (epsilon) or in [0, 1]");
  }
  if (!std::isfinite(physics_collapse_distance) || physics_collapse_distance <= 0.0) {
    return fail(why, "physics_collapse_distance must be a positive distance (m)");
  }
  if (!hands.isValid(why)) return false;
  if (!collision.isValid(why)) return false;
  if (!equilibrium.isValid(why)) return false;
  if (physics && !physics_options.isValid(why)) return false;
  return true;
}

}  // namespace cairn::checker
