// cairn-planner as a real process on loopback (own domain ids, testing::testPrefix()): the
// example scene through perception, reasoning and the planner to a grasp schedule; and plans the
// planner must refuse (unknown object, empty plan, plan of another scene, malformed), each with a
// log line naming the reason and a counter, while it keeps scheduling the good ones, whichever of
// a plan and its graph arrives first.
#include <gtest/gtest.h>
#include <signal.h>

#include <mutex>

#include "cairn/core/error.h"
#include "cairn/dds/graph_conversion.h"
#include "cairn/dds/participant.h"
#include "cairn/dds/plan_conversion.h"
#include "cairn/dds/schedule_conversion.h"
#include "cairn/planner/planning_scene.h"
#include "cairn/reasoning/removal_planner.h"
#include "cairn/reasoning/support_graph.h"
#include "cairn/synthetic/scene_builder.h"
#include "cairn_msgs/msg/GraspSchedulePubSubTypes.h"
#include "cairn_msgs/msg/RemovalPlanPubSubTypes.h"
#include "cairn_msgs/msg/SupportGraphPubSubTypes.h"
#include "process_harness.h"
#include "reasoning/removal_scenes.h"

namespace cairn::dds {
namespace {

using namespace std::chrono_literals;
using testing::isEvent;
using testing::Process;
using testing::waitUntil;

constexpr auto kLong = 180s;  // generous: fitting and planning on a loaded 2-core machine

std::vector<std::string> commonArgs(int domain, std::vector<std::string> extra = {}) {
  std::vector<std::string> a = {"--domain", std::to_string(domain), "--profile", "cairn_loopback",
                                "--prefix", testing::testPrefix()};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

std::string bin(const std::string& name) { return testing::binDir() + "/" + name; }

// Keeps every graph and every schedule (raw) seen on the test prefix.
class ScheduleObserver {
 public:
  explicit ScheduleObserver(int domain)
      : participant_(testing::loopbackSettings(domain), "test-schedule-observer"),
        graphs_(participant_, participant_.settings().topic(kGraphTopic), kResultReaderProfile,
                [this](cairn_msgs::msg::SupportGraph&& m, const SampleMeta&) {
                  try {
                    auto g = fromMsg(m, MessageLimits{});
                    std::lock_guard<std::mutex> lock(mutex_);
                    graphs_seen_.push_back(std::move(g));
                  } catch (const InputError&) {
                  }
                }),
        schedules_(participant_, participant_.settings().topic(kScheduleTopic),
                   kResultReaderProfile,
                   [this](cairn_msgs::msg::GraspSchedule&& m, const SampleMeta&) {
                     std::lock_guard<std::mutex> lock(mutex_);
                     schedules_seen_.push_back(std::move(m));
                   }) {}

  std::vector<GraphMessage> graphs() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return graphs_seen_;
  }
  std::vector<cairn_msgs::msg::GraspSchedule> schedules() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return schedules_seen_;
  }
  bool waitForSchedules(std::size_t n, std::chrono::milliseconds timeout) const {
    return waitUntil([&] { return schedules().size() >= n; }, timeout);
  }
  bool waitForGraphs(std::size_t n, std::chrono::milliseconds timeout) const {
    return waitUntil([&] { return graphs().size() >= n; }, timeout);
  }
  Participant& participant() { return participant_; }

 private:
  Participant participant_;
  mutable std::mutex mutex_;
  std::vector<GraphMessage> graphs_seen_;
  std::vector<cairn_msgs::msg::GraspSchedule> schedules_seen_;
  Reader<cairn_msgs::msg::SupportGraphPubSubType> graphs_;
  Reader<cairn_msgs::msg::GraspSchedulePubSubType> schedules_;
};

class PlannerComponentTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (testing::binDir().empty()) GTEST_SKIP() << "CAIRN_BIN_DIR is not set (run through ctest)";
    dir_ = testing::tempDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  std::string log(const std::string& name) const { return dir_ + "/" + name + ".log"; }
  std::string dir_;
};

// 1. The example scene -> graph -> plan -> grasp schedule, all real processes.
TEST_F(PlannerComponentTest, ExampleSceneYieldsAGraspSchedule) {
  constexpr int kDomain = 111;
  const std::string scene = testing::exampleOrTestScene(dir_);
  ScheduleObserver observer(kDomain);
  Process planner(bin("cairn-planner"), commonArgs(kDomain), log("planner"));
  Process reasoning(bin("cairn-reasoning"), commonArgs(kDomain), log("reasoning"));
  // The default fitter and sampling (as cairn bringup runs them): with a cheaper fit (100 RANSAC
  // iterations) the can's mean bottom can sink into the board by more than the carried shrink
  // plus the board's inflation, so that its lift is refused (a correct but early end).
  Process perception(bin("cairn-perception"), commonArgs(kDomain, {"--pcd", scene}),
                     log("perception"));
  ASSERT_TRUE(observer.waitForSchedules(1, kLong)) << "no schedule; see " << dir_;
  ASSERT_TRUE(observer.waitForGraphs(1, kLong)) << "no graph; see " << dir_;
  const GraphMessage graph = observer.graphs().at(0);
  const cairn_msgs::msg::GraspSchedule msg = observer.schedules().at(0);
  EXPECT_EQ(msg.header().scene_seq(), graph.header.scene_seq);  // the schedule is of that scene

  // The sample decodes against its scene: every object known, every pose finite.
  ScheduleContext context;
  context.scene = planner::planningSceneFrom(graph.graph.scene);
  const ScheduleMessage s = fromMsg(msg, MessageLimits{}, context);
  ASSERT_FALSE(s.schedule.actions.empty());
  EXPECT_EQ(s.header.source, scene);
  int lifted = 0;
  for (const planner::GraspAction& a : s.schedule.actions) {
    if (a.planned) {
      EXPECT_GE(a.path.size(), 2u);
    } else {
      EXPECT_FALSE(a.reason.empty());  // an unplanned step says why
    }
    if (a.planned && a.kind == planner::GraspActionKind::kLift) ++lifted;
  }
  EXPECT_GE(lifted, 1) << s.schedule.actions.back().reason;

  perception.signal(SIGTERM);
  reasoning.signal(SIGTERM);
  planner.signal(SIGINT);
  EXPECT_EQ(perception.wait(30s), 0);
  EXPECT_EQ(reasoning.wait(30s), 0);
  EXPECT_EQ(planner.wait(30s), 0);
  const auto stopped = planner.waitForLog(isEvent("stopped"), 1s);
  ASSERT_FALSE(stopped.is_null());
  EXPECT_EQ(stopped["schedules_published"], 1);
  EXPECT_EQ(stopped["plans_rejected"], 0);
  EXPECT_EQ(stopped["plans_other_scene"], 0);
}

// Three small objects side by side (all graspable, no braces): graph and clearing plan made
// here, without perception or reasoning.
struct SmallScene {
  reasoning::SupportGraph graph;
  reasoning::RemovalPlan plan;
  SmallScene() {
    synthetic::SceneBuilder b;
    b.addBoxOnTable({0.06, 0.06, 0.10}, -0.30, 0.12, 0.3);
    b.addUprightCylinderOnTable(0.03, 0.12, -0.30, -0.10);
    b.addSphereOnTable(0.035, -0.15, 0.0);
    reasoning::SupportGraphOptions o;
    o.samples = 20;
    o.threads = 1;
    graph = reasoning::estimateSupportGraph(cairn::testing::nearlyCertain(b.scene(), 0.001), o);
    plan = reasoning::planRemoval(graph, reasoning::RemovalTask::clear());
  }
};

MessageHeader headerOf(std::uint64_t seq) {
  MessageHeader h;
  h.stamp_ns = nowNanoseconds();
  h.scene_seq = seq;
  h.source = "planner-test";
  return h;
}

// 2. Bad plans are refused with a reason and counted; the planner keeps running and schedules
//    the good plans, also one that arrives before its graph.
TEST_F(PlannerComponentTest, BadPlansAreRejectedWithAReasonAndCounted) {
  constexpr int kDomain = 112;
  const SmallScene small;
  ASSERT_EQ(small.plan.steps.size(), 3u);
  ScheduleObserver observer(kDomain);
  Process planner(bin("cairn-planner"), commonArgs(kDomain), log("planner"));
  Participant& p = observer.participant();
  Writer<cairn_msgs::msg::SupportGraphPubSubType> graphs(p, p.settings().topic(kGraphTopic),
                                                         kResultWriterProfile);
  Writer<cairn_msgs::msg::RemovalPlanPubSubType> plans(p, p.settings().topic(kPlanTopic),
                                                       kResultWriterProfile);
  ASSERT_TRUE(graphs.waitForMatched(1, 60s)) << "see " << dir_;
  ASSERT_TRUE(plans.waitForMatched(1, 60s)) << "see " << dir_;

  ASSERT_TRUE(graphs.write(toMsg(small.graph, headerOf(2000))));
  ASSERT_FALSE(planner.waitForLog(isEvent("graph_received"), 60s).is_null()) << "see " << dir_;

  // Each bad plan in turn (one at a time: the readers keep only the latest sample).
  struct Bad {
    std::string event;   // the log line expected
    std::string needle;  // what its reason must say
    cairn_msgs::msg::RemovalPlan msg;
  };
  std::vector<Bad> bad;
  {
    reasoning::RemovalPlan unknown =
        small.plan;  // a consistent plan, but about an object 9 not in scene
    unknown.objects.push_back(9);
    unknown.steps[0].remove = 9;
    bad.push_back({"plan_rejected", "unknown object 9", toMsg(unknown, headerOf(2000), 1)});
    reasoning::RemovalPlan empty = small.plan;
    empty.steps.clear();
    bad.push_back({"plan_rejected", "empty plan", toMsg(empty, headerOf(2000), 2)});
    bad.push_back({"plan_other_scene", "scene 1999", toMsg(small.plan, headerOf(1999), 3)});
    auto malformed = toMsg(small.plan, headerOf(2000), 4);
    malformed.steps()[0].risk(2.0);  // outside [0, 1]: fails validation
    bad.push_back({"plan_rejected", "risk", malformed});
  }
  for (const Bad& b : bad) {
    const int before = planner.countEvent(b.event);
    ASSERT_TRUE(plans.write(b.msg));
    ASSERT_TRUE(waitUntil([&] { return planner.countEvent(b.event) == before + 1; }, 60s))
        << b.needle << "; see " << dir_;
    std::string reason;
    for (const auto& l : planner.logLines()) {
      if (l.value("event", "") == b.event) reason = l.value("reason", "");
    }
    EXPECT_NE(reason.find(b.needle), std::string::npos) << reason << " should mention "
                                                        << b.needle;
  }
  EXPECT_TRUE(planner.running());
  EXPECT_TRUE(observer.schedules().empty());

  // The good plan of the same scene is scheduled.
  ASSERT_TRUE(plans.write(toMsg(small.plan, headerOf(2000), 5)));
  ASSERT_TRUE(observer.waitForSchedules(1, kLong)) << "see " << dir_;
  {
    const auto msg = observer.schedules().back();
    EXPECT_EQ(msg.header().scene_seq(), 2000u);
    EXPECT_EQ(msg.request_id(), 5u);
    EXPECT_TRUE(msg.complete());
    ScheduleContext context;
    context.scene = planner::planningSceneFrom(small.graph.scene);
    context.plan = small.plan;
    const ScheduleMessage s = fromMsg(msg, MessageLimits{}, context);
    EXPECT_EQ(s.schedule.steps_planned, 3);
  }

  // A plan that arrives before its graph waits for it.
  const int received = planner.countEvent("plan_received");
  ASSERT_TRUE(plans.write(toMsg(small.plan, headerOf(2001), 6)));
  ASSERT_TRUE(waitUntil([&] { return planner.countEvent("plan_received") == received + 1; }, 60s));
  ASSERT_TRUE(graphs.write(toMsg(small.graph, headerOf(2001))));
  ASSERT_TRUE(observer.waitForSchedules(2, kLong)) << "see " << dir_;
  EXPECT_EQ(observer.schedules().back().header().scene_seq(), 2001u);
  EXPECT_EQ(observer.schedules().back().request_id(), 6u);

  // An older graph is stale.
  ASSERT_TRUE(graphs.write(toMsg(small.graph, headerOf(1500))));
  ASSERT_FALSE(planner.waitForLog(isEvent("graph_stale"), 60s).is_null());

  planner.signal(SIGTERM);
  ASSERT_EQ(planner.wait(30s), 0);
  const auto stopped = planner.waitForLog(isEvent("stopped"), 1s);
  ASSERT_FALSE(stopped.is_null());
  EXPECT_EQ(stopped["plans_received"], 6);
  EXPECT_EQ(stopped["plans_rejected"], 3);
  EXPECT_EQ(stopped["plans_other_scene"], 1);
  EXPECT_EQ(stopped["schedules_published"], 2);
  EXPECT_EQ(stopped["schedules_incomplete"], 0);
  EXPECT_EQ(stopped["graphs_stale"], 1);
  EXPECT_EQ(stopped["last_sequence"], 2001);
}

// 3. Unusable configuration: exit code 2 with the reason.
TEST_F(PlannerComponentTest, UnknownMotionPlannerIsUnusableInput) {
  Process planner(bin("cairn-planner"), commonArgs(113, {"--planner", "Dijkstra"}),
                  log("planner"));
  EXPECT_EQ(planner.wait(30s), 2);
  const auto line = planner.waitForLog(isEvent("unusable_input"), 1s);
  ASSERT_FALSE(line.is_null());
  EXPECT_NE(line["reason"].get<std::string>().find("Dijkstra"), std::string::npos);
}

}  // namespace
}  // namespace cairn::dds
