// cairn-perception: clouds in (PCD files, or sensor_msgs/PointCloud2 on a DDS topic), the
// probabilistic support graph out on rt/<prefix>/support_graph. Structured log lines (one JSON
// object per line) on stderr; runs until SIGINT / SIGTERM. Exit codes: 0 ok, 2 unusable input
// or configuration, 1 a DDS failure.
#include <iostream>

#include "cairn/components/log.h"
#include "cairn/components/perception_component.h"
#include "cairn/core/error.h"
#include "cairn/core/process_memory.h"
#include "cairn/dds/participant.h"
#include "../dds/component_cli.h"

int main(int argc, char** argv) {
  cairn::keepFreedMemory();
  using namespace cairn;
  CLI::App app{
      "cairn-perception: fits every object of each cloud with a distribution over primitives, "
      "estimates the probabilistic support graph and publishes it (DDS topic "
      "rt/<prefix>/support_graph, type cairn_msgs::msg::dds_::SupportGraph_)."};
  std::string config;
  std::string pcd, directory, topic;
  std::optional<double> rate;
  bool loop = false;
  bool exit_when_done = false;
  std::optional<std::uint64_t> first_sequence;
  std::optional<int> samples, iterations;
  apps::DdsOverrides overrides;
  app.add_option("--config", config, "JSON config file (see config/cairn.json)");
  auto* pcd_opt = app.add_option("--pcd", pcd, "one PCD file");
  auto* dir_opt = app.add_option("--directory", directory, "a directory of PCD files (at --rate)");
  auto* topic_opt = app.add_option(
      "--topic", topic, "subscribe to sensor_msgs/PointCloud2 on this DDS topic (e.g. rt/camera/points)");
  pcd_opt->excludes(dir_opt)->excludes(topic_opt);
  dir_opt->excludes(topic_opt);
  app.add_option("--rate", rate, "files per second (a single file: 0 publishes it once)");
  app.add_flag("--loop", loop, "start the directory over after its last file");
  app.add_flag("--exit-when-done", exit_when_done,
               "exit once the file input is exhausted (default: keep serving the latest graph)");
  app.add_option("--first-sequence", first_sequence,
                 "first scene sequence number (default: start time in microseconds)");
  app.add_option("--samples", samples, "m, sampled scenes of the support graph");
  app.add_option("--iterations", iterations, "RANSAC iterations per object");
  apps::addDdsOptions(app, &overrides);
  CLI11_PARSE(app, argc, argv);

  components::Logger log("perception", &std::cerr);
  try {
    components::ComponentConfig c = apps::loadConfig(config, overrides);
    components::PerceptionComponentOptions& o = c.perception;
    if (!pcd.empty()) {
      o.input.kind = components::PerceptionInput::Kind::kPcdFile;
      o.input.path = pcd;
    } else if (!directory.empty()) {
      o.input.kind = components::PerceptionInput::Kind::kPcdDirectory;
      o.input.path = directory;
    } else if (!topic.empty()) {
      o.input.kind = components::PerceptionInput::Kind::kTopic;
      o.input.topic = topic;
    }
    if (rate) o.input.rate_hz = *rate;
    if (loop) o.input.loop = true;
    if (first_sequence) o.first_sequence = *first_sequence;
    if (samples) o.support.samples = *samples;
    if (iterations) o.fitter.iterations = *iterations;
    components::PerceptionComponent component(o, log);
    return apps::runUntilShutdown([&] { component.start(); }, [&] { component.stop(); },
                                  [&] { return exit_when_done && component.inputDone(); });
  } catch (const InputError& e) {
    log.error("unusable_input", {{"reason", e.what()}});
    return 2;
  } catch (const dds::DdsError& e) {
    log.error("dds_error", {{"reason", e.what()}});
    return 1;
  }
}
