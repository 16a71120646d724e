// cairn-planner: support graphs and removal plans in, grasp schedules out on
// rt/<prefix>/grasp_schedule. Structured log lines (one JSON object per line) on stderr; runs
// until SIGINT / SIGTERM. Exit codes: 0 ok, 2 unusable input or configuration, 1 a DDS failure.
#include <iostream>

#include "../dds/component_cli.h"
#include "cairn/components/log.h"
#include "cairn/components/planner_component.h"
#include "cairn/core/error.h"
#include "cairn/core/process_memory.h"
#include "cairn/dds/participant.h"
#include "cairn/planner/motion_planner.h"

int main(int argc, char** argv) {
  cairn::keepFreedMemory();
  using namespace cairn;
  CLI::App app{
      "cairn-planner: plans the two-hand grasp schedule (OMPL + FCL) of each removal plan in "
      "the scene of its support graph and publishes it (DDS topic rt/<prefix>/grasp_schedule, "
      "type cairn_msgs::msg::dds_::GraspSchedule_)."};
  std::string config;
  std::optional<std::string> motion_planner;
  std::optional<std::uint64_t> seed;
  std::optional<long> iteration_budget;
  std::optional<double> time_budget;
  apps::DdsOverrides overrides;
  app.add_option("--config", config, "JSON config file (see config/cairn.json)");
  std::string names;
  for (const std::string& n : planner::plannerNames()) names += (names.empty() ? "" : ", ") + n;
  app.add_option("--planner", motion_planner, "OMPL planner: " + names + " (default RRTConnect)");
  app.add_option("--seed", seed, "motion planning seed (default 1)");
  app.add_option("--iteration-budget", iteration_budget, "planner iterations per motion query");
  app.add_option("--time-budget", time_budget, "seconds per motion query (a safety net)");
  apps::addDdsOptions(app, &overrides);
  CLI11_PARSE(app, argc, argv);

  components::Logger log("planner", &std::cerr);
  try {
    components::ComponentConfig c = apps::loadConfig(config, overrides);
    components::PlannerComponentOptions& o = c.planner;
    if (motion_planner) o.scheduler.motion.planner = *motion_planner;
    if (seed) o.scheduler.seed = *seed;
    if (iteration_budget) o.scheduler.motion.iteration_budget = *iteration_budget;
    if (time_budget) o.scheduler.motion.time_budget = *time_budget;
    components::PlannerComponent component(o, log);
    return apps::runUntilShutdown([&] { component.start(); }, [&] { component.stop(); });
  } catch (const InputError& e) {
    log.error("unusable_input", {{"reason", e.what()}});
    return 2;
  } catch (const dds::DdsError& e) {
    log.error("dds_error", {{"reason", e.what()}});
    return 1;
  }
}
