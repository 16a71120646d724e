// 5. Two hosts: cairn-perception and cairn-reasoning in two network namespaces joined by a veth
//    pair (10.77.0.1 <-> 10.77.0.2), with UDP only (the namespaces share /dev/shm, so the shared
//    memory transport would bypass the network) and unicast discovery through dds.initial_peers
//    (--peer). They discover each other and complete a run: the graph published in one namespace
//    is planned in the other. Needs root (CAP_SYS_ADMIN / CAP_NET_ADMIN) and iproute2; skipped
//    with a message otherwise.
//    The same with DDS Security on (make_test_pki.sh's PKI, each component its own identity and
//    grants; authentication handshakes and encrypted discovery and data over the veth pair);
//    skipped also when openssl is not installed.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "process_harness.h"

namespace cairn::dds {
namespace {

using namespace std::chrono_literals;
using testing::isEvent;
using testing::Process;

constexpr auto kLong = 180s;  // generous: fitting on a loaded 2-core machine can be slow

std::string ipBinary() {
  for (const char* p : {"/usr/sbin/ip", "/sbin/ip", "/usr/bin/ip", "/bin/ip"}) {
    if (::access(p, X_OK) == 0) return p;
  }
  return {};
}

// Runs `command` quietly through the shell; true on exit status 0.
bool run(const std::string& command) {
  return std::system((command + " >/dev/null 2>&1").c_str()) == 0;
}

// Two network namespaces joined by a veth pair, removed on destruction. Names carry the pid, so
// concurrent runs do not collide; the addresses may repeat, each pair being isolated.
class NamespacePair {
 public:
  NamespacePair() {
    const std::string tag = std::to_string(::getpid());
    a_ = "cairn_" + tag + "_a";
    b_ = "cairn_" + tag + "_b";
    const std::string va = "cv" + tag + "a", vb = "cv" + tag + "b";  // at most 15 characters
    const std::string ip = ipBinary();
    if (ip.empty()) {
      why_ = "iproute2 (ip) is not installed";
      return;
    }
    if (!run(ip + " netns add " + a_)) {
      why_ = "network namespaces are not permitted here ('ip netns add' failed: needs root or "
             "CAP_SYS_ADMIN, and a kernel with network namespaces)";
      return;
    }
    created_a_ = true;
    created_b_ = run(ip + " netns add " + b_);
    const std::string inA = ip + " -n " + a_ + " ", inB = ip + " -n " + b_ + " ";
    const bool ok = created_b_ &&
                    run(ip + " link add " + va + " type veth peer name " + vb) &&
                    run(ip + " link set " + va + " netns " + a_) &&
                    run(ip + " link set " + vb + " netns " + b_) &&
                    run(inA + "addr add " + kAddressA + "/24 dev " + va) &&
                    run(inB + "addr add " + kAddressB + "/24 dev " + vb) &&
                    run(inA + "link set lo up") && run(inB + "link set lo up") &&
                    run(inA + "link set " + va + " up") && run(inB + "link set " + vb + " up");
    if (!ok) why_ = "could not set up the veth pair between the namespaces (ip link / addr failed)";
  }
  ~NamespacePair() {
    const std::string ip = ipBinary();
    if (created_a_) run(ip + " netns del " + a_);  // deletes the veth pair with it
    if (created_b_) run(ip + " netns del " + b_);
  }
  NamespacePair(const NamespacePair&) = delete;
  NamespacePair& operator=(const NamespacePair&) = delete;

  bool ok() const { return why_.empty(); }
  const std::string& why() const { return why_; }
  const std::string& a() const { return a_; }
  const std::string& b() const { return b_; }

  static constexpr const char* kAddressA = "10.77.0.1";
  static constexpr const char* kAddressB = "10.77.0.2";

 private:
  std::string a_, b_, why_;
  bool created_a_ = false, created_b_ = false;
};

// `ip netns exec NS BINARY ARGS...`: ip execs the binary in the namespace (same pid, so signals
// reach the component).
std::vector<std::string> inNamespace(const std::string& ns, const std::string& binary,
                                     std::vector<std::string> args) {
  std::vector<std::string> a = {"netns", "exec", ns, binary};
  a.insert(a.end(), args.begin(), args.end());
  return a;
}

// Why the two-host tests cannot run here (empty when they can).
std::string whyNoTwoHosts() {
  if (testing::binDir().empty()) return "CAIRN_BIN_DIR is not set (run through ctest)";
  if (::geteuid() != 0) {
    return "two-host test skipped: network namespaces need root (running as uid " +
           std::to_string(::geteuid()) + ")";
  }
  return {};
}

// Reasoning in namespace A, perception in B (each with `config_a` / `config_b` as --config when
// not empty); the graph published in B must be planned in A. `dir` holds the logs.
void completeARunAcross(const NamespacePair& hosts, const std::string& dir,
                        const std::string& domain, const std::string& config_a,
                        const std::string& config_b, bool secure) {
  const std::string scene = testing::exampleOrTestScene(dir);
  const std::vector<std::string> dds = {"--domain",      domain,     "--profile",
                                        "cairn_lan_udp", "--prefix", testing::testPrefix()};
  auto with = [&](const std::string& config, std::vector<std::string> extra) {
    std::vector<std::string> a = dds;
    if (!config.empty()) a.insert(a.begin(), {"--config", config});
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  // Host A runs reasoning and knows host B's address; host B runs perception and knows A's.
  Process reasoning(ipBinary(),
                    inNamespace(hosts.a(), testing::binDir() + "/cairn-reasoning",
                                with(config_a, {"--peer", NamespacePair::kAddressB})),
                    dir + "/reasoning.log");
  Process perception(ipBinary(),
                     inNamespace(hosts.b(), testing::binDir() + "/cairn-perception",
                                 with(config_b, {"--peer", NamespacePair::kAddressA, "--pcd", scene,
                                                 "--iterations", "100", "--samples", "40"})),
                     dir + "/perception.log");

  const auto published = perception.waitForLog(isEvent("graph_published"), kLong);
  ASSERT_FALSE(published.is_null()) << "no graph published; see " << dir;
  const auto seq = published["scene_seq"].get<std::uint64_t>();
  const auto planned = reasoning.waitForLog(
      [&](const nlohmann::json& l) {
        return l.value("event", "") == "plan_published" &&
               l.value("scene_seq", std::uint64_t{0}) == seq;
      },
      kLong);
  ASSERT_FALSE(planned.is_null()) << "reasoning (namespace " << hosts.a()
                                  << ") planned no graph of perception (namespace " << hosts.b()
                                  << "); see " << dir;
  EXPECT_TRUE(planned["complete"].get<bool>());
  // Discovery went both ways: perception saw reasoning's graph reader.
  EXPECT_FALSE(perception.waitForLog(isEvent("graph_subscribers"), 1s).is_null());
  for (const Process* p : {&perception, &reasoning}) {
    const auto started = p->waitForLog(isEvent("started"), 1s);
    EXPECT_EQ(started.value("security", false), secure) << p->logPath();
  }

  perception.signal(SIGTERM);
  reasoning.signal(SIGTERM);
  EXPECT_EQ(perception.wait(30s), 0);
  EXPECT_EQ(reasoning.wait(30s), 0);
  const auto stopped = reasoning.waitForLog(isEvent("stopped"), 1s);
  ASSERT_FALSE(stopped.is_null());
  EXPECT_EQ(stopped["plans_published"], 1);
  EXPECT_EQ(stopped["graphs_rejected"], 0);
}

TEST(TwoHostsTest, ComponentsInTwoNetworkNamespacesCompleteARun) {
  const std::string why = whyNoTwoHosts();
  if (!why.empty()) GTEST_SKIP() << why;
  NamespacePair hosts;
  if (!hosts.ok()) GTEST_SKIP() << "two-host test skipped: " << hosts.why();
  completeARunAcross(hosts, testing::tempDir("two_hosts"), "106", "", "", false);
}

TEST(TwoHostsTest, SecureComponentsInTwoNetworkNamespacesCompleteARun) {
  const std::string why = whyNoTwoHosts();
  if (!why.empty()) GTEST_SKIP() << why;
  if (std::system("command -v openssl >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "secure two-host test skipped: openssl is not installed (needed to make the "
                    "test PKI)";
  }
  NamespacePair hosts;
  if (!hosts.ok()) GTEST_SKIP() << "two-host test skipped: " << hosts.why();
  const std::string dir = testing::tempDir("two_hosts_secure");
  const std::string pki = dir + "/pki";
  ASSERT_TRUE(run("bash " + std::string(CAIRN_SOURCE_DIR) + "/scripts/make_test_pki.sh " + pki +
                  " perception reasoning"))
      << "make_test_pki.sh failed";
  // A config per identity with only its "dds.security" (the rest comes from the command line).
  auto configOf = [&](const std::string& identity) {
    std::ifstream in(pki + "/" + identity + ".json");
    const nlohmann::json c = {{"dds", {{"security", nlohmann::json::parse(in)}}}};
    const std::string path = dir + "/" + identity + ".config.json";
    std::ofstream(path) << c.dump(2);
    return path;
  };
  completeARunAcross(hosts, dir, "109", configOf("reasoning"), configOf("perception"), true);
}

}  // namespace
}  // namespace cairn::dds
