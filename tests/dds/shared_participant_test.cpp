// The components on one shared participant, as cairn bringup runs them: in-process, the test
// scene goes through perception, reasoning and the planner to a grasp schedule. The readers'
// callbacks run on the writing component's thread there (intra-process delivery), so they ask
// that component for its counters: a component that wrote while holding its own lock would
// deadlock on that call. A participant made with other settings than the component's is refused
// with the setting named.
#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <optional>

#include "cairn/components/perception_component.h"
#include "cairn/components/planner_component.h"
#include "cairn/components/reasoning_component.h"
#include "cairn/core/error.h"
#include "cairn/dds/participant.h"
#include "cairn_msgs/msg/GraspSchedulePubSubTypes.h"
#include "cairn_msgs/msg/RemovalPlanPubSubTypes.h"
#include "process_harness.h"

namespace cairn::dds {
namespace {

using namespace std::chrono_literals;

TEST(SharedParticipantTest, ComponentsOnOneParticipantScheduleTheTestScene) {
  const std::string dir = testing::tempDir("shared_participant");
  const DdsSettings settings = testing::loopbackSettings(120);
  Participant participant(settings, "test-shared");
  const components::Logger log("test");

  components::PlannerComponentOptions planner_options;
  planner_options.dds = settings;
  components::ReasoningComponentOptions reasoning_options;
  reasoning_options.dds = settings;
  components::PerceptionComponentOptions perception_options;
  perception_options.dds = settings;
  perception_options.input.path = testing::writeTestScene(dir);
  perception_options.fitter.iterations = 100;
  perception_options.support.samples = 40;
  components::PlannerComponent planner(planner_options, log, participant);
  components::ReasoningComponent reasoning(reasoning_options, log, participant);
  components::PerceptionComponent perception(perception_options, log, participant);

  std::mutex mutex;
  std::optional<std::uint64_t> planned, scheduled;
  std::atomic<int> plans_published_seen{-1}, schedules_published_seen{-1};
  Reader<cairn_msgs::msg::RemovalPlanPubSubType> plans(
      participant, settings.topic(kPlanTopic), kResultReaderProfile,
      [&](cairn_msgs::msg::RemovalPlan&& msg, const SampleMeta&) {
        plans_published_seen = static_cast<int>(reasoning.counters().plans_published);
        std::lock_guard<std::mutex> lock(mutex);
        planned = msg.header().scene_seq();
      });
  Reader<cairn_msgs::msg::GraspSchedulePubSubType> schedules(
      participant, settings.topic(kScheduleTopic), kResultReaderProfile,
      [&](cairn_msgs::msg::GraspSchedule&& msg, const SampleMeta&) {
        schedules_published_seen = static_cast<int>(planner.counters().schedules_published);
        std::lock_guard<std::mutex> lock(mutex);
        scheduled = msg.header().scene_seq();
      });
  planner.start();
  reasoning.start();
  perception.start();

  ASSERT_TRUE(testing::waitUntil(
      [&] {
        std::lock_guard<std::mutex> lock(mutex);
        return scheduled.has_value();
      },
      180s))
      << "no grasp schedule on the shared participant";
  perception.stop();
  reasoning.stop();
  planner.stop();

  const std::uint64_t published = perception.counters().last_sequence;
  ASSERT_NE(published, 0u);
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_EQ(planned, published);
  EXPECT_EQ(scheduled, published);
  // The callbacks ran inside the writes (the counters count a write once it returned).
  EXPECT_EQ(plans_published_seen, 0);
  EXPECT_EQ(schedules_published_seen, 0);
  EXPECT_EQ(reasoning.counters().plans_published, 1u);
  EXPECT_EQ(planner.counters().schedules_published, 1u);
  EXPECT_EQ(planner.counters().graphs_received, 1u);
}

TEST(SharedParticipantTest, AParticipantOfOtherSettingsIsRefusedNamingTheSetting) {
  Participant participant(testing::loopbackSettings(121), "test-shared-other");
  const components::Logger log("test");
  auto refusal = [&](const DdsSettings& dds) -> std::string {
    components::ReasoningComponentOptions options;
    options.dds = dds;
    try {
      components::ReasoningComponent reasoning(options, log, participant);
    } catch (const InputError& e) {
      return e.what();
    }
    return "accepted";
  };
  EXPECT_NE(refusal(testing::loopbackSettings(122)).find("dds.domain_id"), std::string::npos)
      << refusal(testing::loopbackSettings(122));
  DdsSettings udp = testing::loopbackSettings(121);
  udp.participant_profile = "cairn_udp";
  EXPECT_NE(refusal(udp).find("dds.participant_profile"), std::string::npos) << refusal(udp);
  DdsSettings peers = testing::loopbackSettings(121);
  peers.initial_peers = {"127.0.0.1"};
  EXPECT_NE(refusal(peers).find("dds.initial_peers"), std::string::npos) << refusal(peers);
  // The same settings are accepted: the component runs on the participant.
  EXPECT_EQ(refusal(testing::loopbackSettings(121)), "accepted");
}

}  // namespace
}  // namespace cairn::dds
