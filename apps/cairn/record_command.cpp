// cairn record --out FILE: subscribes to cairn's topics (by default the support graph, removal
// plan and grasp schedule) and writes every sample with its time stamps and its serialized bytes
// to an MCAP file (a ".rec" name: the older cairn-recording/1 format; docs/recording.md), until
// --duration has passed, --count samples were recorded, or SIGINT / SIGTERM.
// Exit codes: 0 recorded (the file is complete), 1 --count was given and fewer samples arrived,
// 2 unusable input (unknown topic, unwritable file, bad DDS settings).
#include <atomic>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>

#include "../dds/component_cli.h"
#include "cairn/components/shutdown.h"
#include "cairn/core/error.h"
#include "cairn/recording/recorder.h"
#include "command.h"
#include "common.h"

namespace cairn::cli {
namespace {

struct RecordArgs {
  std::string out;
  double duration_s = 0.0;  // 0: until a signal (or --count)
  std::vector<std::string> topics;
  long count = 0;  // 0: no limit
  std::string config;
  apps::DdsOverrides overrides;
  std::string json;
  bool quiet = false;
};

struct TopicStats {
  std::uint64_t samples = 0;
  std::uint64_t bytes = 0;
};

int runRecord(const RecordArgs& args) {
  throwInputErrorUnless(!args.out.empty(), "--out is required");
  throwInputErrorUnless(std::isfinite(args.duration_s) && args.duration_s >= 0.0,
                        "--duration must be >= 0 seconds");
  throwInputErrorUnless(args.count >= 0, "--count must be >= 0");
  const components::ComponentConfig config = apps::loadConfig(args.config, args.overrides);
  const std::vector<std::string> topics =
      args.topics.empty() ? recording::defaultRecordedTopics() : args.topics;
  for (const std::string& t : topics) recording::typeNameOfTopic(t);  // unknown: InputError

  std::mutex mutex;
  std::map<std::string, TopicStats> stats;
  const bool quiet = args.quiet;
  components::installShutdownHandlers();
  const auto start = std::chrono::steady_clock::now();
  recording::Recorder recorder(
      config.dds, topics, args.out, [&](const recording::RecordedSample& s) {
        std::lock_guard<std::mutex> lock(mutex);
        TopicStats& t = stats[s.topic];
        ++t.samples;
        t.bytes += s.payload.size();
        if (!quiet) {
          const double at =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          std::cerr << "record: " << std::fixed << std::setprecision(2) << at << " s  " << s.topic
                    << "  " << s.payload.size() << " bytes\n";
        }
      });
  std::cout << "cairn record: domain " << config.dds.domain_id << ", topics";
  for (const std::string& t : topics) std::cout << " " << config.dds.topic(t);
  std::cout << " -> " << args.out << "\n" << std::flush;

  const auto deadline =
      start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                  std::chrono::duration<double>(args.duration_s));
  while (!components::waitForShutdown(std::chrono::milliseconds(50))) {
    if (args.count > 0 && recorder.count() >= static_cast<std::uint64_t>(args.count)) break;
    if (args.duration_s > 0.0 && std::chrono::steady_clock::now() >= deadline) break;
  }
  recorder.close();
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::lock_guard<std::mutex> lock(mutex);
  std::cout << "\n" << std::left << std::setw(36) << "topic" << std::setw(10) << "samples"
            << "bytes\n";
  nlohmann::json per_topic = nlohmann::json::object();
  std::uint64_t total = 0;
  for (const std::string& t : topics) {
    const TopicStats s = stats[config.dds.topic(t)];
    std::cout << std::left << std::setw(36) << config.dds.topic(t) << std::setw(10) << s.samples
              << s.bytes << "\n";
    per_topic[config.dds.topic(t)] = {{"samples", s.samples}, {"bytes", s.bytes}};
    total += s.samples;
  }
  std::cout << "\n" << total << " samples in " << std::fixed << std::setprecision(1) << elapsed
            << " s written to " << args.out << "\n";
  const bool enough = args.count == 0 || total >= static_cast<std::uint64_t>(args.count);
  if (!enough) {
    std::cout << "only " << total << " of the " << args.count << " samples asked for arrived\n";
  }
  if (!args.json.empty()) {
    writeJsonFile(args.json, {{"format", "cairn-record-summary/1"},
                              {"file", args.out},
                              {"domain_id", config.dds.domain_id},
                              {"topics", per_topic},
                              {"samples", total},
                              {"duration_s", elapsed},
                              {"complete", enough}});
  }
  return enough ? 0 : 1;
}

}  // namespace

void addRecordCommand(CLI::App& app, Runner& runner) {
  auto args = std::make_shared<RecordArgs>();
  std::string known;
  for (const std::string& t : recording::knownTopics()) known += (known.empty() ? "" : ", ") + t;
  CLI::App* cmd = app.add_subcommand(
      "record",
      "Record cairn's DDS topics (every sample, time stamps and serialized bytes) to a "
      "file until --duration, --count or SIGINT: MCAP (ros2 profile, as ros2 bag and Foxglove "
      "read it), or cairn-recording/1 for a .rec name. Exit 0: recorded, 1: fewer "
      "than --count samples, 2: bad input.");
  cmd->add_option("-o,--out", args->out, "the recording file to write (.mcap; .rec: the old format)")
      ->required();
  cmd->add_option("--duration", args->duration_s, "seconds to record (0: until SIGINT / SIGTERM)")
      ->capture_default_str();
  cmd->add_option("--topics", args->topics,
                  "topics relative to the prefix (default: support_graph removal_plan "
                  "grasp_schedule; known: " + known + ")")
      ->delimiter(',');
  cmd->add_option("--count", args->count, "stop after this many samples (0: no limit)")
      ->capture_default_str();
  cmd->add_option("--config", args->config, "component config (JSON) whose \"dds\" object to use");
  apps::addDdsOptions(*cmd, &args->overrides);
  cmd->add_option("--json", args->json, "write a summary (JSON; - stdout)");
  cmd->add_flag("-q,--quiet", args->quiet, "no per-sample progress on stderr");
  cmd->callback([args, &runner] { runner = [args] { return runRecord(*args); }; });
}

}  // namespace cairn::cli
