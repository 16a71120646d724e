// cairn bringup [CONFIG]: the DDS components in one process (cairn-perception on the bundled
// example scene, cairn-reasoning with the standing task "clear the table", cairn-planner) and
// an observer that prints the support graph, the removal plan and the grasp schedule as they
// arrive. They share one participant, "cairn-bringup", as the nodes of a ROS 2 process do: the
// process is one peer on the network, its components need not discover one another, and with
// DDS Security it makes one handshake per remote peer instead of one per pair of components.
// (With a participant each, the security handshakes among the four participants of one process
// left a reader unmatched, or matched but never receiving, in about one start of thirty here,
// more under load; Fast DDS fixed races in the handshakes of several participants at once after
// 2.9.1, the version Debian 12 ships: eProsima/Fast-DDS#3362.) Component log lines (JSON, one
// per line) go to stderr. Exits 0 once the grasp schedule of the published scene was received
// (complete or not: the schedule says which step cannot be planned and why), 1 when the planner
// refused the plan or on timeout; --keep-running serves until SIGINT / SIGTERM.
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <sstream>

#include "../dds/component_cli.h"
#include "cairn/components/log.h"
#include "cairn/components/perception_component.h"
#include "cairn/components/planner_component.h"
#include "cairn/components/reasoning_component.h"
#include "cairn/components/shutdown.h"
#include "cairn/core/error.h"
#include "cairn/dds/graph_conversion.h"
#include "cairn/dds/graph_wire.h"
#include "cairn/dds/participant.h"
#include "cairn/dds/plan_conversion.h"
#include "cairn/components/socket_buffers.h"
#include "cairn_msgs/msg/GraspSchedulePubSubTypes.h"
#include "cairn_msgs/msg/RemovalPlanPubSubTypes.h"
#include "command.h"

#ifndef CAIRN_EXAMPLE_SCENE
#define CAIRN_EXAMPLE_SCENE "examples/scene.pcd"
#endif

namespace cairn::cli {
namespace {

struct BringupArgs {
  std::string config;
  std::string pcd;
  double timeout_s = 300.0;
  bool keep_running = false;
  std::string log_file;
  apps::DdsOverrides overrides;
};

std::string fixed(double v, int digits = 2) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

std::string name(int id) { return id == kTableId ? "table" : std::to_string(id); }

std::string describeGraph(const dds::GraphMessage& g) {
  std::ostringstream out;
  const reasoning::SupportGraph& graph = g.graph;
  out << "support graph  scene " << g.header.scene_seq << "  (" << g.header.source << ")\n"
      << "  " << graph.scene.objects.size() << " objects, " << graph.edges.size() << " edges, m = "
      << graph.samples << " sampled scenes (" << toString(graph.method) << ")\n"
      << "  object  points  P(box) P(cyl) P(sph)  most likely\n";
  for (const perception::ObjectDistribution& o : graph.scene.objects) {
    char line[160];
    if (o.fit && !o.distribution.empty()) {
      const auto& p = o.distribution.probabilities();
      std::snprintf(line, sizeof(line), "  %6d  %6d  %6.2f %6.2f %6.2f  %s\n", o.id,
                    o.point_count, p[0], p[1], p[2], toString(o.distribution.mostLikelyType()));
    } else {
      std::snprintf(line, sizeof(line), "  %6d  %6d  unfit: %s\n", o.id, o.point_count,
                    o.problem.c_str());
    }
    out << line;
  }
  out << "  edges (P(A supports B)):";
  for (const reasoning::SupportGraphEdge& e : graph.edges) {
    out << "  " << name(e.supporter) << "->" << name(e.supported) << " " << fixed(e.probability);
  }
  out << "\n";
  return out.str();
}

std::string describePlan(const dds::PlanMessage& p) {
  std::ostringstream out;
  const reasoning::RemovalPlan& plan = p.plan;
  out << "removal plan   scene " << p.header.scene_seq << "  request " << p.request_id << "  ("
      << (plan.task.kind == reasoning::RemovalTask::Kind::kClear
              ? std::string("clear the table")
              : "retrieve object " + std::to_string(plan.task.target))
      << ")\n  " << plan.steps.size() << " steps, " << (plan.complete ? "complete" : "INCOMPLETE")
      << ", max step risk " << fixed(plan.maxRisk(), 3) << " (epsilon " << fixed(plan.epsilon)
      << ", " << plan.hands << " hands, model " << plan.model << ")\n";
  int k = 0;
  for (const reasoning::RemovalStep& s : plan.steps) {
    out << "  " << ++k << ". remove " << s.remove;
    if (!s.brace.empty()) {
      out << ", brace";
      for (int b : s.brace) out << " " << b;
    }
    if (!s.release.empty()) {
      out << ", release";
      for (int b : s.release) out << " " << b;
    }
    out << "  risk " << fixed(s.risk, 3) << (s.safe ? "" : "  UNSAFE");
    if (!s.reason.empty()) out << "  - " << s.reason;
    out << "\n";
  }
  return out.str();
}

std::string describeSchedule(const cairn_msgs::msg::GraspSchedule& s) {
  static const char* kActions[] = {"brace", "grasp", "lift", "release"};
  std::ostringstream out;
  out << "grasp schedule scene " << s.header().scene_seq() << "  " << s.actions().size()
      << " actions, " << (s.complete() ? "complete" : "INCOMPLETE") << "\n";
  int k = 0;
  for (const auto& a : s.actions()) {
    out << "  " << ++k << ". " << (a.hand() == 0 ? "left " : "right") << " "
        << (a.action() < 4 ? kActions[a.action()] : "?") << " " << a.object_id() << "  "
        << a.path().size() << " waypoints, P(success) " << fixed(a.expected_success());
    if (!a.planned()) out << "  NOT PLANNED: " << a.reason();
    out << "\n";
  }
  return out.str();
}

int runBringup(const BringupArgs& args) {
  components::ComponentConfig c = apps::loadConfig(args.config, args.overrides);
  if (args.config.empty() && !args.overrides.participant_profile) {
    c.dds.participant_profile = "cairn_loopback";  // one host: no multicast needed
    c.perception.dds = c.reasoning.dds = c.dds;
    c.planner.dds = c.dds;
  }
  components::PerceptionComponentOptions& po = c.perception;
  const bool no_input = (args.config.empty() || po.input.path.empty()) &&
                        po.input.kind != components::PerceptionInput::Kind::kTopic;
  if (!args.pcd.empty() || no_input) {
    po.input.kind = components::PerceptionInput::Kind::kPcdFile;
    po.input.path = args.pcd.empty() ? CAIRN_EXAMPLE_SCENE : args.pcd;
    throwInputErrorUnless(std::filesystem::is_regular_file(po.input.path),
                          po.input.path + ": the scene file does not exist (pass --pcd FILE)");
  }

  std::ofstream log_file;
  std::ostream* log_stream = &std::cerr;
  if (!args.log_file.empty()) {
    log_file.open(args.log_file);
    throwInputErrorUnless(log_file.good(), args.log_file + ": cannot open for writing");
    log_stream = &log_file;
  }
  const components::Logger perception_log("perception", log_stream);
  const components::Logger reasoning_log("reasoning", log_stream);
  const components::Logger planner_log("planner", log_stream);

  std::cout << "cairn bringup: domain " << c.dds.domain_id << ", participant profile "
            << c.dds.participant_profile << ", topics rt/" << c.dds.topic_prefix << "/..."
            << (c.dds.security.enabled ? ", DDS Security on" : "") << "\n"
            << "  scene: "
            << (po.input.kind == components::PerceptionInput::Kind::kTopic
                    ? "topic " + po.input.topic
                    : po.input.path)
            << "\n"
            << std::flush;

  // The observer: readers on the process's participant, which the components share.
  std::mutex mutex;
  std::condition_variable cv;
  std::optional<std::uint64_t> graphed;  // scene of the last printed graph
  std::optional<std::uint64_t> planned;  // scene of the last printed plan
  std::optional<std::uint64_t> scheduled;  // scene of the last printed schedule
  dds::Participant participant(c.dds, "cairn-bringup");
  components::logSocketBufferCaps(perception_log, participant);  // once, for the shared sockets
  const dds::MessageLimits limits = c.dds.limits;
  dds::Reader<dds::SupportGraphWireType> graphs(
      participant, c.dds.topic(dds::kGraphTopic), dds::kResultReaderProfile,
      [&](dds::GraphWireSample&& sample, const dds::SampleMeta&) {
        std::string text;
        std::optional<std::uint64_t> seq;
        if (const std::shared_ptr<dds::GraphMessage>& g = sample.graph()) {
          text = describeGraph(*g);
          seq = g->header.scene_seq;
        } else {
          text = "support graph rejected: " + sample.error() + "\n";
        }
        std::lock_guard<std::mutex> lock(mutex);
        std::cout << "\n" << text << std::flush;
        if (seq) graphed = seq;
        cv.notify_all();
      },
      {}, std::make_unique<dds::SupportGraphWireType>(limits));
  // A payload the generated type refused (a foreign encapsulation, malformed CDR) is printed.
  auto refused = [&](const std::string& what) {
    dds::EndpointEvents events;
    events.payload_refused = [&, what](const std::string& reason) {
      std::lock_guard<std::mutex> lock(mutex);
      std::cout << "\n" << what << " rejected: " << reason << "\n" << std::flush;
    };
    return events;
  };
  dds::Reader<cairn_msgs::msg::RemovalPlanPubSubType> plans(
      participant, c.dds.topic(dds::kPlanTopic), dds::kResultReaderProfile,
      [&](cairn_msgs::msg::RemovalPlan&& msg, const dds::SampleMeta&) {
        std::string text;
        std::optional<std::uint64_t> seq;
        try {
          const dds::PlanMessage p = dds::fromMsg(msg, limits);
          text = describePlan(p);
          seq = p.header.scene_seq;
        } catch (const InputError& e) {
          text = std::string("removal plan rejected: ") + e.what() + "\n";
        }
        std::lock_guard<std::mutex> lock(mutex);
        std::cout << "\n" << text << std::flush;
        if (seq) planned = seq;
        cv.notify_all();
      },
      refused("removal plan"));
  dds::Reader<cairn_msgs::msg::GraspSchedulePubSubType> schedules(
      participant, c.dds.topic(dds::kScheduleTopic), dds::kResultReaderProfile,
      [&](cairn_msgs::msg::GraspSchedule&& msg, const dds::SampleMeta&) {
        std::lock_guard<std::mutex> lock(mutex);
        std::cout << "\n" << describeSchedule(msg) << std::flush;
        scheduled = msg.header().scene_seq();
        cv.notify_all();
      },
      refused("grasp schedule"));

  components::PlannerComponent planner(c.planner, planner_log, participant);
  components::ReasoningComponent reasoning(c.reasoning, reasoning_log, participant);
  components::PerceptionComponent perception(po, perception_log, participant);
  components::installShutdownHandlers();
  planner.start();
  reasoning.start();
  perception.start();

  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(args.timeout_s);
  int code = 0;
  while (!components::shutdownRequested()) {
    std::optional<std::uint64_t> graph_seen, plan_seen, schedule_seen;
    {
      // The components are asked for their counters without this lock: their writes run the
      // observer's callbacks, which take it, on their own threads.
      std::unique_lock<std::mutex> lock(mutex);
      cv.wait_for(lock, std::chrono::milliseconds(100));
      graph_seen = graphed;
      plan_seen = planned;
      schedule_seen = scheduled;
    }
    if (args.keep_running) continue;
    // Done when the graph and the schedule of the last published scene have arrived (or its
    // plan was refused). The observer's readers match the writers at their own pace, so the
    // schedule can arrive before the graph.
    const std::uint64_t published = perception.counters().last_sequence;
    if (perception.inputDone() && published != 0 && graph_seen && *graph_seen == published &&
        plan_seen && *plan_seen == published) {
      if (schedule_seen && *schedule_seen == published) break;
      const components::PlannerCounters k = planner.counters();
      if (k.plans_rejected > 0 && k.schedules_published == 0) {
        std::lock_guard<std::mutex> lock(mutex);
        std::cout << "\ncairn bringup: the planner refused the removal plan (see the log)\n";
        code = 1;
        break;
      }
    }
    if (std::chrono::steady_clock::now() > deadline) {
      const char* missing =
          !graph_seen ? "support graph" : !plan_seen ? "plan" : "grasp schedule";
      std::lock_guard<std::mutex> lock(mutex);
      std::cout << "\ncairn bringup: no " << missing << " within " << args.timeout_s << " s\n";
      code = 1;
      break;
    }
  }
  perception.stop();
  reasoning.stop();
  planner.stop();
  const components::PerceptionCounters pc = perception.counters();
  const components::ReasoningCounters rc = reasoning.counters();
  const components::PlannerCounters sc = planner.counters();
  std::cout << "\ncairn bringup: " << pc.graphs_published << " graph(s) published, "
            << rc.plans_published << " plan(s) published, " << sc.schedules_published
            << " schedule(s) published; rejected: " << pc.clouds_rejected << " cloud(s), "
            << rc.graphs_rejected << " graph(s), " << rc.requests_rejected << " request(s), "
            << sc.plans_rejected << " plan(s)\n";
  if (pc.scenes_failed > 0 || rc.plans_failed > 0) code = 1;
  return code;
}

}  // namespace

void addBringupCommand(CLI::App& app, Runner& runner) {
  auto args = std::make_shared<BringupArgs>();
  CLI::App* cmd = app.add_subcommand(
      "bringup",
      "Run the DDS components in one process (on one shared participant) on the bundled "
      "example scene and print the support graph, the removal plan and the grasp schedule as "
      "they arrive");
  cmd->add_option("config", args->config,
                  "JSON config file (config/cairn.json); default: built-in settings");
  cmd->add_option("--pcd", args->pcd, "the scene (default: the bundled examples/scene.pcd)");
  cmd->add_option("--timeout", args->timeout_s, "give up after this many seconds (default 300)");
  cmd->add_flag("--keep-running", args->keep_running,
                "keep serving after the schedule until SIGINT / SIGTERM");
  cmd->add_option("--log", args->log_file, "write the components' JSON log lines here");
  apps::addDdsOptions(*cmd, &args->overrides);
  cmd->callback([&runner, args] { runner = [args] { return runBringup(*args); }; });
}

}  // namespace cairn::cli
