// 7. DDS Security on (scripts/make_test_pki.sh's test PKI; governance: no unauthenticated
//    participants, everything encrypted): cairn-perception and cairn-reasoning complete a run seen
//    by an authenticated observer, while an unauthenticated participant on the same domain and
//    topics neither receives the graph or the plan nor injects a plan (or a graph) that anyone
//    takes. Skipped with a message when openssl is not installed.
//    Permissions are per identity (make_test_pki.sh): an authenticated identity not granted the
//    plan topic cannot make a plan writer, and one that forges itself a grant (a permissions
//    document signed by another CA) is refused by the others: cairn-planner never receives its
//    plans.
#include <gtest/gtest.h>
#include <signal.h>

#include <cstdlib>
#include <fstream>
#include <mutex>
#include <thread>

#include "cairn/dds/participant.h"
#include "cairn_msgs/msg/RemovalPlanPubSubTypes.h"
#include "cairn_msgs/msg/SupportGraphPubSubTypes.h"
#include "process_harness.h"

namespace cairn::dds {
namespace {

using namespace std::chrono_literals;
using testing::isEvent;
using testing::Process;
using testing::waitUntil;

constexpr auto kLong = 180s;  // generous: fitting on a loaded 2-core machine can be slow
constexpr int kDomain = 107;
constexpr std::uint64_t kInjectedSeq = 4'242'424'242;
constexpr std::uint32_t kInjectedRequest = 4242;

// Graph and plan readers on one participant, keeping the raw messages.
class Listener {
 public:
  Listener(const DdsSettings& settings, const std::string& name)
      : participant_(settings, name),
        graphs_(participant_, settings.topic(kGraphTopic), kResultReaderProfile,
                [this](cairn_msgs::msg::SupportGraph&& m, const SampleMeta&) {
                  std::lock_guard<std::mutex> lock(mutex_);
                  graphs_seen_.push_back(std::move(m));
                }),
        plans_(participant_, settings.topic(kPlanTopic), kResultReaderProfile,
               [this](cairn_msgs::msg::RemovalPlan&& m, const SampleMeta&) {
                 std::lock_guard<std::mutex> lock(mutex_);
                 plans_seen_.push_back(std::move(m));
               }) {}
  std::vector<cairn_msgs::msg::SupportGraph> graphs() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return graphs_seen_;
  }
  std::vector<cairn_msgs::msg::RemovalPlan> plans() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return plans_seen_;
  }
  Participant& participant() { return participant_; }
  int graphWritersMatched() const { return graphs_.matched(); }
  int planWritersMatched() const { return plans_.matched(); }

 private:
  Participant participant_;
  mutable std::mutex mutex_;
  std::vector<cairn_msgs::msg::SupportGraph> graphs_seen_;
  std::vector<cairn_msgs::msg::RemovalPlan> plans_seen_;
  Reader<cairn_msgs::msg::SupportGraphPubSubType> graphs_;
  Reader<cairn_msgs::msg::RemovalPlanPubSubType> plans_;
};

nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

// The security settings of `identity` in the PKI at `pki` (its <identity>.json).
SecuritySettings securityOf(const std::string& pki, const std::string& identity) {
  return ddsSettingsFromJson({{"security", readJson(pki + "/" + identity + ".json")}}).security;
}

// A component config: loopback, this test's domain and prefix, security of `identity`.
std::string writeConfig(const std::string& dir, const std::string& pki,
                        const std::string& identity) {
  const std::string path = dir + "/" + identity + ".config.json";
  nlohmann::json c = {{"dds",
                       {{"domain_id", kDomain},
                        {"participant_profile", "cairn_loopback"},
                        {"topic_prefix", testing::testPrefix()},
                        {"security", readJson(pki + "/" + identity + ".json")}}}};
  std::ofstream(path) << c.dump(2);
  return path;
}

TEST(SecurityTest, UnauthenticatedParticipantNeitherReceivesNorInjects) {
  if (testing::binDir().empty()) GTEST_SKIP() << "CAIRN_BIN_DIR is not set (run through ctest)";
  if (std::system("command -v openssl >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "security test skipped: openssl is not installed (needed to make the test PKI)";
  }
  const std::string dir = testing::tempDir("security");
  const std::string pki = dir + "/pki";
  const std::string script = std::string(CAIRN_SOURCE_DIR) + "/scripts/make_test_pki.sh";
  ASSERT_EQ(std::system(("bash " + script + " " + pki +
                         " perception reasoning observer >" + dir + "/pki.log 2>&1")
                            .c_str()),
            0)
      << "make_test_pki.sh failed; see " << dir << "/pki.log";

  DdsSettings secure = testing::loopbackSettings(kDomain);
  secure.security = securityOf(pki, "observer");
  Listener authenticated(secure, "test-authenticated-observer");
  Listener intruder(testing::loopbackSettings(kDomain), "test-unauthenticated");
  const std::string scene = testing::writeTestScene(dir);
  const std::string bin = testing::binDir();
  Process reasoning(bin + "/cairn-reasoning", {"--config", writeConfig(dir, pki, "reasoning")},
                    dir + "/reasoning.log");
  Process perception(bin + "/cairn-perception",
                     {"--config", writeConfig(dir, pki, "perception"), "--pcd", scene,
                      "--iterations", "100", "--samples", "40"},
                     dir + "/perception.log");

  // The authenticated observer gets the graph and its plan: security is on and working.
  ASSERT_TRUE(waitUntil([&] { return !authenticated.plans().empty(); }, kLong))
      << "no plan reached the authenticated observer; see " << dir;
  ASSERT_TRUE(waitUntil([&] { return !authenticated.graphs().empty(); }, kLong));
  const auto started = perception.waitForLog(isEvent("started"), 1s);
  EXPECT_TRUE(started.value("security", false));

  // The intruder has been listening all along (its readers are TRANSIENT_LOCAL: it would get
  // the latest graph and plan on matching): nothing matched, nothing arrived.
  EXPECT_EQ(intruder.graphWritersMatched(), 0);
  EXPECT_EQ(intruder.planWritersMatched(), 0);
  EXPECT_TRUE(intruder.graphs().empty()) << "an unauthenticated participant received a graph";
  EXPECT_TRUE(intruder.plans().empty()) << "an unauthenticated participant received a plan";

  // Now it tries to inject a plan and a graph (copies of the real ones with a new sequence
  // number and request id), repeatedly. Its writers match only its own readers.
  Participant& ip = intruder.participant();
  Writer<cairn_msgs::msg::RemovalPlanPubSubType> inject_plan(ip, ip.settings().topic(kPlanTopic),
                                                             kResultWriterProfile);
  Writer<cairn_msgs::msg::SupportGraphPubSubType> inject_graph(
      ip, ip.settings().topic(kGraphTopic), kResultWriterProfile);
  auto plan = authenticated.plans().front();
  plan.header().scene_seq(kInjectedSeq);
  plan.request_id(kInjectedRequest);
  auto graph = authenticated.graphs().front();
  graph.header().scene_seq(kInjectedSeq);
  for (int i = 0; i < 20; ++i) {
    inject_plan.write(plan);
    inject_graph.write(graph);
    std::this_thread::sleep_for(250ms);
  }
  EXPECT_LE(inject_plan.matched(), 1);  // its own plan reader at most
  EXPECT_LE(inject_graph.matched(), 1);
  for (const auto& g : intruder.graphs()) EXPECT_EQ(g.header().scene_seq(), kInjectedSeq);
  for (const auto& p : intruder.plans()) EXPECT_EQ(p.header().scene_seq(), kInjectedSeq);
  for (const auto& p : authenticated.plans()) {
    EXPECT_NE(p.header().scene_seq(), kInjectedSeq) << "an injected plan was received";
    EXPECT_NE(p.request_id(), kInjectedRequest) << "an injected plan was received";
  }
  EXPECT_EQ(authenticated.plans().size(), 1u);

  perception.signal(SIGTERM);
  reasoning.signal(SIGTERM);
  EXPECT_EQ(perception.wait(30s), 0);
  EXPECT_EQ(reasoning.wait(30s), 0);
  const auto stopped = reasoning.waitForLog(isEvent("stopped"), 1s);
  ASSERT_FALSE(stopped.is_null());
  EXPECT_EQ(stopped["graphs_received"], 1) << "reasoning took the injected graph";
  EXPECT_EQ(stopped["plans_published"], 1);
}

// Signs `xml` (a permissions document) as S/MIME with the CA in `ca_dir`; returns the path.
std::string signWith(const std::string& ca_dir, const std::string& xml, const std::string& name) {
  const std::string in = ca_dir + "/" + name + ".xml";
  const std::string out = ca_dir + "/" + name + ".smime";
  std::ofstream(in) << xml;
  const std::string cmd = "openssl smime -sign -in " + in + " -text -out " + out + " -signer " +
                          ca_dir + "/ca_cert.pem -inkey " + ca_dir + "/ca_key.pem 2>/dev/null";
  return std::system(cmd.c_str()) == 0 ? out : std::string();
}

TEST(SecurityTest, AnIdentityNotGrantedThePlanTopicCannotInjectAPlan) {
  if (testing::binDir().empty()) GTEST_SKIP() << "CAIRN_BIN_DIR is not set (run through ctest)";
  if (std::system("command -v openssl >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "security test skipped: openssl is not installed (needed to make the test PKI)";
  }
  const std::string dir = testing::tempDir("security_permissions");
  const std::string pki = dir + "/pki";
  const std::string forged_ca = dir + "/forged";
  const std::string script = std::string(CAIRN_SOURCE_DIR) + "/scripts/make_test_pki.sh";
  // rogue: a valid certificate of the real CA, granted only to subscribe to the results.
  ASSERT_EQ(std::system(("bash " + script + " " + pki + " reasoning planner observer rogue >" +
                         dir + "/pki.log 2>&1 && bash " + script + " " + forged_ca + " rogue >>" +
                         dir + "/pki.log 2>&1")
                            .c_str()),
            0)
      << "make_test_pki.sh failed; see " << dir << "/pki.log";
  {
    std::ifstream in(pki + "/permissions.xml");
    const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto grant = doc.find("CN=rogue,");
    ASSERT_NE(grant, std::string::npos);
    const auto end = doc.find("</grant>", grant);
    EXPECT_EQ(doc.substr(grant, end - grant).find("<publish>"), std::string::npos)
        << "the rogue identity may publish something";
  }
  // The forged grant: the rogue may publish and subscribe to every topic, signed by a CA of
  // its own (its participant uses that CA as its permissions CA, so it passes its own checks).
  const std::string forged = signWith(forged_ca, R"(<?xml version="1.0" encoding="UTF-8"?>
<dds><permissions><grant name="rogue_forged">
  <subject_name>CN=rogue,O=cairn test,C=XX</subject_name>
  <validity><not_before>2020-01-01T00:00:00</not_before><not_after>2035-01-01T00:00:00</not_after></validity>
  <allow_rule><domains><id_range><min>0</min><max>230</max></id_range></domains>
    <publish><topics><topic>*</topic></topics></publish>
    <subscribe><topics><topic>*</topic></topics></subscribe></allow_rule>
  <default>DENY</default>
</grant></permissions></dds>
)",
                                      "forged_permissions");
  ASSERT_FALSE(forged.empty()) << "openssl could not sign the forged permissions";

  constexpr int kPermissionsDomain = kDomain + 1;
  auto settingsOf = [&](const std::string& identity) {
    DdsSettings s = testing::loopbackSettings(kPermissionsDomain);
    s.security = securityOf(pki, identity);
    return s;
  };
  const std::string planner_config = dir + "/planner.config.json";
  {
    nlohmann::json c = {{"dds",
                         {{"domain_id", kPermissionsDomain},
                          {"participant_profile", "cairn_loopback"},
                          {"topic_prefix", testing::testPrefix()},
                          {"security", readJson(pki + "/planner.json")}}}};
    std::ofstream(planner_config) << c.dump(2);
  }
  Process planner(testing::binDir() + "/cairn-planner", {"--config", planner_config},
                  dir + "/planner.log");
  ASSERT_FALSE(planner.waitForLog(isEvent("started"), kLong).is_null())
      << "cairn-planner did not start; see " << dir;
  Listener observer(settingsOf("observer"), "test-observer");

  // Positive control: reasoning's identity may publish plans; the planner and the observer get
  // one. So plans do flow between these identities.
  Participant legit(settingsOf("reasoning"), "test-legit-reasoning");
  Writer<cairn_msgs::msg::RemovalPlanPubSubType> legit_plans(
      legit, legit.settings().topic(kPlanTopic), kResultWriterProfile);
  ASSERT_TRUE(legit_plans.waitForMatched(2, kLong))
      << "the reasoning identity's plan writer did not match the planner and the observer";
  cairn_msgs::msg::RemovalPlan plan;
  plan.header().scene_seq(1);
  plan.request_id(1);
  legit_plans.write(plan);
  ASSERT_TRUE(waitUntil([&] { return observer.plans().size() == 1; }, kLong));

  // 1. The rogue, authenticated, with the real permissions: Fast DDS refuses it a plan writer
  //    (its grant has no publish rule), while it may read plans (admitted, not deaf).
  Listener rogue(settingsOf("rogue"), "test-rogue");
  EXPECT_THROW(Writer<cairn_msgs::msg::RemovalPlanPubSubType>(
                   rogue.participant(), rogue.participant().settings().topic(kPlanTopic),
                   kResultWriterProfile),
               DdsError);
  EXPECT_TRUE(waitUntil([&] { return rogue.plans().size() == 1; }, kLong))
      << "the rogue identity, granted to subscribe, did not receive the plan";

  // 2. The rogue with a forged grant: its own checks pass, so it has a plan writer, but the
  //    others verify its permissions with the real CA and do not admit it.
  DdsSettings forged_settings = settingsOf("rogue");
  forged_settings.security.permissions_ca = forged_ca + "/ca_cert.pem";
  forged_settings.security.permissions = forged;
  forged_settings.security.governance = forged_ca + "/governance.smime";  // same rules, its CA
  Participant forger(forged_settings, "test-forged-rogue");
  Writer<cairn_msgs::msg::RemovalPlanPubSubType> inject(forger, forger.settings().topic(kPlanTopic),
                                                        kResultWriterProfile);
  plan.header().scene_seq(kInjectedSeq);
  plan.request_id(kInjectedRequest);
  for (int i = 0; i < 20; ++i) {
    inject.write(plan);
    std::this_thread::sleep_for(250ms);
  }
  EXPECT_EQ(inject.matched(), 0) << "the forged plan writer matched a reader";
  for (const auto& p : observer.plans()) {
    EXPECT_NE(p.header().scene_seq(), kInjectedSeq) << "the observer received an injected plan";
  }
  for (const auto& p : rogue.plans()) EXPECT_NE(p.header().scene_seq(), kInjectedSeq);
  EXPECT_EQ(observer.plans().size(), 1u);

  planner.signal(SIGTERM);
  EXPECT_EQ(planner.wait(30s), 0);
  const auto stopped = planner.waitForLog(isEvent("stopped"), 1s);
  ASSERT_FALSE(stopped.is_null());
  EXPECT_EQ(stopped["plans_received"], 1) << "the planner received an injected plan";
}

}  // namespace
}  // namespace cairn::dds
