#pragma once
/// @file
/// Cross-check of a removal plan read from a file against the scene it is applied to.

#include <vector>

#include "cairn/reasoning/removal_plan.h"

namespace cairn::reasoning {

/// Checks that `plan` is a plan for a scene with exactly the (fitted) objects `objects`: its
/// "objects" (when given) are those objects, every id a step removes, braces or releases is one
/// of them, no object is removed twice or braced after its removal, a retrieve task's target is
/// one of them, and a complete plan achieves its task (a clear plan removes every object, a
/// retrieve plan ends with removing its target).
/// @throws InputError naming the step, the field and the id that does not fit.
void checkPlanObjects(const RemovalPlan& plan, const std::vector<int>& objects);

}  // namespace cairn::reasoning
