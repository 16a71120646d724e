// check-plan's intake of a schedule: the JSON read (graspScheduleFromJson), the action sequence
// against the scene's objects (scheduleSteps) and the dense poses of every path at the default
// collision resolution (bounded by limits::kMaxDensePoses before allocating). The FCL and Monte
// Carlo checks that follow are not fuzzed (seconds per input).
#include "cairn/checker/path_collision_check.h"
#include "cairn/checker/schedule_steps.h"
#include "cairn/planner/grasp_schedule.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto j = cairn::fuzz::jsonOf(data, size);
  if (!j) return 0;
  cairn::fuzz::expectValueOrInputError([&] {
    const cairn::planner::GraspSchedule s = cairn::planner::graspScheduleFromJson(*j);
    cairn::checker::scheduleSteps(s, {2, 3, 4});
    const cairn::checker::CollisionCheckOptions options;
    for (const cairn::planner::GraspAction& a : s.actions) {
      cairn::checker::densePoses(a.path, options);
    }
  });
  return 0;
}
