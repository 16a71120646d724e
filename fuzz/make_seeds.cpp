// cairn_fuzz_seeds OUT: writes the seed corpus of every fuzz target into OUT/<target>/ (made by
// the project, nothing committed): small valid inputs of each format, made with cairn's own
// writers from the plan checker's stack scene (boxes 2 and 3 stacked, can 4), so that the
// fuzzers start from inputs that pass every check and mutate their fields.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "cairn/core/json.h"
#include "cairn/dds/cloud_conversion.h"
#include "cairn/dds/dds_settings.h"
#include "cairn/dds/graph_wire.h"
#include "cairn/dds/plan_conversion.h"
#include "cairn/perception/pcd_io.h"
#include "cairn/recording/recorded_inputs.h"
#include "cairn/recording/recording_file.h"
#include "cairn/dds/schedule_conversion.h"
#include "cairn/reasoning/support_graph_io.h"
#include "cairn_msgs/msg/GraspSchedulePubSubTypes.h"
#include "cairn_msgs/msg/RemovalPlanPubSubTypes.h"
#include "cairn_msgs/msg/SupportGraphPubSubTypes.h"
#include "cairn_msgs/msg/TaskRequestPubSubTypes.h"
#include "checker/checker_scenes.h"
#include "sensor_msgs/msg/PointCloud2PubSubTypes.h"

namespace {

namespace fs = std::filesystem;
using namespace cairn;

fs::path g_out;

void put(const std::string& target, const std::string& name, const std::string& bytes) {
  fs::create_directories(g_out / target);
  std::ofstream(g_out / target / name, std::ios::binary)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string bytesOf(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

template <class PubSubType>
std::vector<std::uint8_t> serialize(const typename PubSubType::type& msg) {
  PubSubType type;
  auto* data = const_cast<typename PubSubType::type*>(&msg);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(data)());
  if (!type.serialize(data, &payload)) throw std::runtime_error("serialize failed");
  return std::vector<std::uint8_t>(payload.data, payload.data + payload.length);
}

std::string text(const std::vector<std::uint8_t>& b) { return std::string(b.begin(), b.end()); }

cairn::PointCloud smallCloud() {
  cairn::PointCloud c;
  c.width = 6;
  c.height = 4;
  for (int i = 0; i < 24; ++i) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    c.points.emplace_back(i == 7 ? nan : 0.01f * i, -0.02f * i, 0.8f + 0.001f * i);
    c.colors.push_back(0x102030u * static_cast<std::uint32_t>(i % 5));
    c.labels.push_back(i < 12 ? 1u : 2u + static_cast<std::uint32_t>(i % 2));
  }
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: cairn_fuzz_seeds OUT_DIR\n";
    return 2;
  }
  g_out = argv[1];
  const fs::path scratch = g_out / ".scratch";
  fs::create_directories(scratch);

  // PCD: the three encodings of one small organized cloud, and an old-style header.
  const cairn::PointCloud cloud = smallCloud();
  for (cairn::perception::PcdEncoding e :
       {cairn::perception::PcdEncoding::kAscii, cairn::perception::PcdEncoding::kBinary,
        cairn::perception::PcdEncoding::kBinaryCompressed}) {
    const fs::path p = scratch / "c.pcd";
    cairn::perception::writePcd(p.string(), cloud, e);
    put("pcd", std::string(toString(e)) + ".pcd", bytesOf(p));
  }
  put("pcd", "columns.pcd", "VERSION .5\nCOLUMNS x y z label\nSIZE 4 4 4 2\nTYPE F F F U\n"
                            "POINTS 2\nDATA ascii\n0.1 0.2 0.9 3\n0.2 0.1 1.1 4\n");

  // The stack scene through reasoning and planning.
  const cairn::perception::ProbabilisticScene scene = checker::testing::stackScene();
  cairn::reasoning::SupportGraphOptions go;
  go.samples = 8;
  go.seed = 3;
  go.threads = 1;
  const cairn::reasoning::SupportGraph graph = cairn::reasoning::estimateSupportGraph(scene, go);
  const cairn::reasoning::RemovalPlan plan = checker::testing::plan(
      scene, cairn::reasoning::RemovalTask::clear(),
      {checker::testing::removalStep(3), checker::testing::removalStep(2, {4}),
       checker::testing::removalStep(4)});
  cairn::reasoning::RemovalPlan retrieve =
      checker::testing::plan(scene, cairn::reasoning::RemovalTask::retrieve(2),
                             {checker::testing::removalStep(3), checker::testing::removalStep(2)});
  const planner::GraspSchedule schedule = checker::testing::stackSchedule(scene);

  put("scene_json", "probabilistic.json", toJson(scene).dump());
  put("scene_json", "scene.json", toJson(scene.bestScene()).dump());
  put("graph_json", "with_samples.json", toJson(graph, true).dump());
  put("graph_json", "edges_only.json", toJson(graph, false).dump());
  put("plan_json", "clear.json", toJson(plan).dump());
  put("plan_json", "retrieve.json", toJson(retrieve).dump());
  put("schedule_json", "stack.json", planner::toJson(schedule).dump());
  put("schedule_intake", "stack.json", planner::toJson(schedule).dump());
  put("config_json", "all.json", R"({"dds": {"domain_id": 7, "topic_prefix": "cairn"},
 "perception": {"input": {"pcd": "scene.pcd"}, "rate_hz": 0, "labels": "mosd",
   "gravity": [0, 9.81, 0], "first_sequence": 5,
   "fitter": {"iterations": 300, "beta": 0.05, "inlier_threshold": 0.008, "scoring_points": 500,
              "min_points": 30, "seed": 1, "threads": 0},
   "support": {"samples": 200, "seed": 1, "method": "steq-sp", "threads": 0}, "stats_period_s": 30},
 "reasoning": {"task": {"kind": "retrieve", "target": 3}, "model": "support-edges",
   "planner": {"hands": 2, "epsilon": 0.1, "exact_max_objects": 10, "best_first_budget": 60000,
               "max_brace_candidates": 8}, "stats_period_s": 30},
 "planner": {"motion_planner": "RRTConnect", "seed": 1, "iteration_budget": 20000,
   "time_budget_s": 2, "sigma": 2, "lift_height": 0.1, "max_planned_candidates": 6,
   "stats_period_s": 30}})");
  put("config_json", "topic.json",
      R"({"perception": {"input": {"topic": "rt/camera/points", "silence_timeout_s": 5}}})");

  // DDS samples as they travel (encapsulation + CDR).
  dds::MessageHeader header;
  header.stamp_ns = 1765950000000000001LL;
  header.scene_seq = 1;
  header.source = "stack";
  std::vector<unsigned char> wire(dds::graphWireSize(graph, header));
  wire.resize(dds::writeGraphWire(graph, header, wire.data(), wire.size()));
  put("dds_graph", "stack.bin", std::string(wire.begin(), wire.end()));
  put("dds_cloud", "small.bin",
      text(serialize<sensor_msgs::msg::PointCloud2PubSubType>(dds::toMsg(cloud, header))));
  dds::TaskRequest request;
  request.header = header;
  request.request_id = 9;
  request.task = cairn::reasoning::RemovalTask::retrieve(3);
  put("dds_request", "retrieve.bin",
      text(serialize<cairn_msgs::msg::TaskRequestPubSubType>(dds::toMsg(request))));
  request.task = cairn::reasoning::RemovalTask::clear();
  put("dds_request", "clear.bin",
      text(serialize<cairn_msgs::msg::TaskRequestPubSubType>(dds::toMsg(request))));

  // A recording of the graph, the plan and the schedule, as `cairn record` writes it.
  recording::RecordingHeader rh;
  rh.created = "2026-12-25T00:00:00Z";
  rh.topics = {"rt/cairn/support_graph", "rt/cairn/removal_plan", "rt/cairn/grasp_schedule"};
  const fs::path rec = scratch / "r.rec";
  {
    recording::RecordingWriter w(rec.string(), rh);
    auto sample = [&](const char* topic, const char* type, std::vector<std::uint8_t> payload,
                      std::int64_t t) {
      recording::RecordedSample s;
      s.topic = dds::DdsSettings{}.topic(topic);
      s.type_name = type;
      s.receive_time_ns = t;
      s.source_time_ns = t - 1000;
      s.payload = std::move(payload);
      w.write(s);
    };
    const std::int64_t t = header.stamp_ns;
    sample(dds::kGraphTopic, recording::kGraphType,
           serialize<cairn_msgs::msg::SupportGraphPubSubType>(dds::toMsg(graph, header)), t + 1);
    sample(dds::kPlanTopic, recording::kPlanType,
           serialize<cairn_msgs::msg::RemovalPlanPubSubType>(dds::toMsg(plan, header, 7)), t + 2);
    sample(dds::kScheduleTopic, recording::kScheduleType,
           serialize<cairn_msgs::msg::GraspSchedulePubSubType>(
               dds::toMsg(schedule, header, 7)),
           t + 3);
    w.close();
  }
  put("recording", "stack.rec", bytesOf(rec));
  fs::remove_all(scratch);
  std::cout << "cairn_fuzz_seeds: wrote the seed corpora under " << g_out << "\n";
  return 0;
}
