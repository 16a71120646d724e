// cairn replay FILE: publishes the samples of a cairn-recording/1 file again, in order, with the
// recorded gaps (scaled by --rate), on the same topics (relative to --prefix) with the live
// system's QoS. The file is verified first: a truncated or modified recording is rejected.
// Exit codes: 0 every sample published (and acknowledged by every matched reader), 1 some sample
// was not acknowledged in time or fewer than --min-readers readers matched, 2 unusable input.
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>

#include "../dds/component_cli.h"
#include "cairn/components/shutdown.h"
#include "cairn/core/error.h"
#include "cairn/recording/recorder.h"
#include "cairn/recording/recording_file.h"
#include "command.h"
#include "common.h"

namespace cairn::cli {
namespace {

struct ReplayArgs {
  std::string file;
  double rate = 1.0;
  int min_readers = 0;
  double wait_s = 2.0;
  double hold_s = 1.0;
  double ack_timeout_s = 5.0;
  std::string config;
  apps::DdsOverrides overrides;
  std::string json;
  bool quiet = false;
};

std::chrono::milliseconds ms(double seconds) {
  return std::chrono::milliseconds(static_cast<long long>(std::llround(seconds * 1e3)));
}

int runReplay(const ReplayArgs& args) {
  throwInputErrorUnless(std::isfinite(args.rate) && args.rate >= 0.0, "--rate must be >= 0");
  throwInputErrorUnless(args.min_readers >= 0, "--min-readers must be >= 0");
  for (double s : {args.wait_s, args.hold_s, args.ack_timeout_s}) {
    throwInputErrorUnless(std::isfinite(s) && s >= 0.0 && s < 1e6,
                          "--wait, --hold and --ack-timeout must be seconds >= 0");
  }
  const recording::Recording rec = recording::readRecording(args.file);
  const components::ComponentConfig config = apps::loadConfig(args.config, args.overrides);

  std::map<std::string, int> per_topic;
  for (const recording::RecordedSample& s : rec.samples) ++per_topic[s.topic];
  std::cout << "cairn replay: " << args.file << " (recorded " << rec.header.created
            << ", domain " << rec.header.domain_id << "): " << rec.samples.size()
            << " samples\n";
  for (const auto& [topic, n] : per_topic) std::cout << "  " << topic << ": " << n << "\n";
  std::cout << "publishing on domain " << config.dds.domain_id << ", prefix "
            << config.dds.topic_prefix << ", rate " << args.rate << "\n"
            << std::flush;

  recording::ReplayOptions options;
  options.dds = config.dds;
  options.rate = args.rate;
  options.min_readers = args.min_readers;
  options.wait_for_readers = ms(args.wait_s);
  options.hold = ms(args.hold_s);
  options.ack_timeout = ms(args.ack_timeout_s);
  components::installShutdownHandlers();
  options.stop = [] { return components::shutdownRequested(); };
  std::unique_ptr<Progress> bar;
  if (!args.quiet && !rec.samples.empty()) {
    bar = std::make_unique<Progress>("replay", static_cast<int>(rec.samples.size()));
    options.progress = [&](std::size_t index, std::size_t) {
      bar->step(rec.samples[index].topic);
    };
  }
  const recording::ReplayStats stats = recording::replay(rec, options);
  if (bar) bar->done();
  const bool stopped = components::shutdownRequested();
  std::cout << "published " << stats.published << ", skipped " << stats.skipped
            << " (unknown topic or type), not acknowledged in time " << stats.unacknowledged
            << (stopped ? " (stopped by a signal)" : "") << "\n";
  const bool ok = stats.unacknowledged == 0 && !stopped &&
                  stats.published + stats.skipped == rec.samples.size();
  if (!args.json.empty()) {
    writeJsonFile(args.json, {{"format", "cairn-replay-summary/1"},
                              {"file", args.file},
                              {"samples", rec.samples.size()},
                              {"published", stats.published},
                              {"skipped", stats.skipped},
                              {"unacknowledged", stats.unacknowledged},
                              {"stopped", stopped},
                              {"ok", ok}});
  }
  return ok ? 0 : 1;
}

}  // namespace

void addReplayCommand(CLI::App& app, Runner& runner) {
  auto args = std::make_shared<ReplayArgs>();
  CLI::App* cmd = app.add_subcommand(
      "replay",
      "Publish a cairn-recording/1 file again (verified first). Exit 0: every sample published "
      "and acknowledged, 1: some sample not acknowledged in time, 2: bad input (truncated or "
      "modified file).");
  cmd->add_option("file", args->file, "the recording (from `cairn record`)")->required();
  cmd->add_option("--rate", args->rate,
                  "playback speed: 1 keeps the recorded gaps, 2 halves them, 0 as fast as "
                  "acknowledgments allow")
      ->capture_default_str();
  cmd->add_option("--min-readers", args->min_readers,
                  "wait (up to --wait) for this many readers on every topic before publishing")
      ->capture_default_str();
  cmd->add_option("--wait", args->wait_s, "seconds to wait for readers")->capture_default_str();
  cmd->add_option("--hold", args->hold_s,
                  "seconds the writers stay up after the last sample (late joiners get it)")
      ->capture_default_str();
  cmd->add_option("--ack-timeout", args->ack_timeout_s,
                  "seconds each sample may wait for its acknowledgments")
      ->capture_default_str();
  cmd->add_option("--config", args->config, "component config (JSON) whose \"dds\" object to use");
  apps::addDdsOptions(*cmd, &args->overrides);
  cmd->add_option("--json", args->json, "write a summary (JSON; - stdout)");
  cmd->add_flag("-q,--quiet", args->quiet, "no progress on stderr");
  cmd->callback([args, &runner] { runner = [args] { return runReplay(*args); }; });
}

}  // namespace cairn::cli
