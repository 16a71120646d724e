// cairn bringup with DDS Security on: a config whose dds.security is the test PKI's "bringup"
// identity (scripts/make_test_pki.sh; granted every topic, since bringup runs every component
// and the observer under one identity; governance: no unauthenticated participants, everything
// encrypted) completes the example run: the support graph, the removal plan and the grasp
// schedule arrive at bringup's observer, and every component started with security on, on
// bringup's one participant.
// Skipped with a message where the test PKI cannot be made (openssl missing or failing).
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "process_harness.h"

namespace cairn::dds {
namespace {

using namespace std::chrono_literals;
using testing::Process;

constexpr int kDomain = 114;

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(BringupSecurityTest, ExampleRunCompletesWithSecurityOn) {
  if (testing::binDir().empty()) GTEST_SKIP() << "CAIRN_BIN_DIR is not set (run through ctest)";
  if (std::system("command -v openssl >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "bringup security test skipped: openssl is not installed (needed to make the "
                    "test PKI)";
  }
  const std::string dir = testing::tempDir("bringup_security");
  const std::string pki = dir + "/pki";
  const std::string script = std::string(CAIRN_SOURCE_DIR) + "/scripts/make_test_pki.sh";
  if (std::system(("bash " + script + " " + pki + " bringup >" + dir + "/pki.log 2>&1").c_str()) !=
      0) {
    GTEST_SKIP() << "bringup security test skipped: make_test_pki.sh could not make the test PKI "
                    "(see "
                 << dir << "/pki.log)";
  }
  std::ifstream security_in(pki + "/bringup.json");
  ASSERT_TRUE(security_in.good()) << "make_test_pki.sh wrote no " << pki << "/bringup.json";
  const nlohmann::json security = nlohmann::json::parse(security_in);

  // Loopback, this test's domain and topic prefix, security on; a cheaper fit and sampling on
  // the small synthetic scene (the run's content is not what this test is about).
  const nlohmann::json config = {
      {"dds",
       {{"domain_id", kDomain},
        {"participant_profile", "cairn_loopback"},
        {"topic_prefix", testing::testPrefix()},
        {"security", security}}},
      {"perception", {{"fitter", {{"iterations", 100}}}, {"support", {{"samples", 40}}}}}};
  const std::string config_path = dir + "/bringup.config.json";
  std::ofstream(config_path) << config.dump(2);
  const std::string scene = testing::writeTestScene(dir);
  const std::string components_log = dir + "/components.log";

  Process bringup(
      testing::binDir() + "/cairn",
      {"bringup", config_path, "--pcd", scene, "--timeout", "400", "--log", components_log},
      dir + "/bringup.log");
  const int code = bringup.wait(450s);
  const std::string out = readText(bringup.logPath() + ".out");
  ASSERT_EQ(code, 0) << "cairn bringup failed; see " << dir << "\n" << out;

  EXPECT_NE(out.find("DDS Security on"), std::string::npos) << out;
  // The graph, then the plan and the schedule of its scene (the sequence number the graph
  // carries), as bringup's observer printed them.
  const std::string graph_line = "support graph  scene ";
  const std::size_t at = out.find(graph_line);
  ASSERT_NE(at, std::string::npos) << out;
  const std::string seq = out.substr(
      at + graph_line.size(), out.find(' ', at + graph_line.size()) - at - graph_line.size());
  ASSERT_FALSE(seq.empty()) << out;
  EXPECT_NE(out.find("removal plan   scene " + seq + " "), std::string::npos) << out;
  EXPECT_NE(out.find("grasp schedule scene " + seq + " "), std::string::npos) << out;
  EXPECT_NE(out.find("1 graph(s) published, 1 plan(s) published, 1 schedule(s) published"),
            std::string::npos)
      << out;

  // Every component ran on bringup's one participant, made with security on.
  int secure_starts = 0;
  std::istringstream lines(readText(components_log));
  for (std::string line; std::getline(lines, line);) {
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_object() && j.value("event", "") == "started") {
      EXPECT_TRUE(j.value("security", false)) << line;
      EXPECT_EQ(j.value("participant", ""), "cairn-bringup") << line;
      ++secure_starts;
    }
  }
  EXPECT_EQ(secure_starts, 3) << "perception, reasoning and planner each log one start";
}

}  // namespace
}  // namespace cairn::dds
