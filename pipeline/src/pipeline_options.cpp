#include "cairn/pipeline/pipeline_options.h"

namespace cairn::pipeline {

bool PipelineOptions::isValid(std::string* why) const {
  std::string reason;
  const auto fail = [&](const char* stage) {
    if (why) *why = std::string(stage) + " options: " + reason;
    return false;
  };
  if (!load.isValid(&reason)) return fail("scene load");
  if (!fit.isValid(&reason)) return fail("fitter");
  if (!graph.isValid(&reason)) return fail("support graph");
  if (!plan.isValid(&reason)) return fail("removal planner");
  if (!inflation.isValid(&reason)) return fail("uncertainty inflation");
  if (!schedule.isValid(&reason)) return fail("grasp planner");
  if (max_objects < 0) {
    if (why) *why = "pipeline options: max_objects must be >= 0";
    return false;
  }
  return true;
}

}  // namespace cairn::pipeline
