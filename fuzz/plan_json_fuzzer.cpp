// The removal plan reader (cairn-removal-plan/1) and its cross-check against a scene's objects.
#include "cairn/reasoning/removal_plan.h"
#include "cairn/reasoning/removal_plan_objects.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto j = cairn::fuzz::jsonOf(data, size);
  if (!j) return 0;
  cairn::fuzz::expectValueOrInputError([&] {
    const cairn::reasoning::RemovalPlan plan = cairn::reasoning::removalPlanFromJson(*j);
    cairn::reasoning::removalPlanFromJson(toJson(plan));  // what it wrote reads back
    cairn::reasoning::checkPlanObjects(plan, {2, 3, 4});
  });
  return 0;
}
