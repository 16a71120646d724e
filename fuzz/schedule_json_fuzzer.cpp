// The grasp schedule reader (cairn-grasp-schedule/1, graspScheduleFromJson) on any JSON document.
#include "cairn/planner/grasp_schedule.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto j = cairn::fuzz::jsonOf(data, size);
  if (!j) return 0;
  cairn::fuzz::expectValueOrInputError([&] {
    const cairn::planner::GraspSchedule s = cairn::planner::graspScheduleFromJson(*j);
    cairn::planner::graspScheduleFromJson(cairn::planner::toJson(s));
  });
  return 0;
}
