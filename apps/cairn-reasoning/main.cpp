// cairn-reasoning: support graphs and task requests in, removal plans out on
// rt/<prefix>/removal_plan. Structured log lines (one JSON object per line) on stderr; runs until
// SIGINT / SIGTERM. Exit codes: 0 ok, 2 unusable input or configuration, 1 a DDS failure.
#include <iostream>

#include "cairn/components/log.h"
#include "cairn/components/reasoning_component.h"
#include "cairn/core/error.h"
#include "cairn/core/process_memory.h"
#include "cairn/dds/participant.h"
#include "../dds/component_cli.h"

int main(int argc, char** argv) {
  cairn::keepFreedMemory();
  using namespace cairn;
  CLI::App app{
      "cairn-reasoning: plans the removal order (and braces) of each support graph for the "
      "standing task or requested tasks and publishes it (DDS topic rt/<prefix>/removal_plan, "
      "type cairn_msgs::msg::dds_::RemovalPlan_)."};
  std::string config;
  std::string task;
  std::optional<std::string> model;
  apps::DdsOverrides overrides;
  app.add_option("--config", config, "JSON config file (see config/cairn.json)");
  app.add_option("--task", task,
                 "standing task: clear, retrieve:ID, or none (wait for task requests)");
  app.add_option("--model", model, "stability model: support-edges or equilibrium");
  apps::addDdsOptions(app, &overrides);
  CLI11_PARSE(app, argc, argv);

  components::Logger log("reasoning", &std::cerr);
  try {
    components::ComponentConfig c = apps::loadConfig(config, overrides);
    components::ReasoningComponentOptions& o = c.reasoning;
    if (task == "clear") {
      o.default_task = cairn::reasoning::RemovalTask::clear();
    } else if (task == "none") {
      o.default_task.reset();
    } else if (task.rfind("retrieve:", 0) == 0) {
      try {
        o.default_task = cairn::reasoning::RemovalTask::retrieve(std::stoi(task.substr(9)));
      } catch (const std::exception&) {
        throw InputError("--task: '" + task + "' is not retrieve:ID");
      }
    } else if (!task.empty()) {
      throw InputError("--task: '" + task + "' (clear, retrieve:ID, none)");
    }
    if (model) o.model = *model;
    components::ReasoningComponent component(o, log);
    return apps::runUntilShutdown([&] { component.start(); }, [&] { component.stop(); });
  } catch (const InputError& e) {
    log.error("unusable_input", {{"reason", e.what()}});
    return 2;
  } catch (const dds::DdsError& e) {
    log.error("dds_error", {{"reason", e.what()}});
    return 1;
  }
}
