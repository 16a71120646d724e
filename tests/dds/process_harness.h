#pragma once
// Helpers for the DDS tests with real processes on loopback: starting the components (the
// build-dir binaries in $CAIRN_BIN_DIR), reading their JSON log lines, a synthetic test scene,
// and DDS settings on a per-test domain.

#include <chrono>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cairn/dds/dds_settings.h"
#include "cairn/perception/point_cloud_scene.h"

namespace cairn::dds::testing {

/// The directory of the component binaries ($CAIRN_BIN_DIR, set by tests/CMakeLists.txt).
std::string binDir();

/// A fresh directory under the system temp dir for this test.
std::string tempDir(const std::string& name);

/// The topic prefix of this test process: "cairn_test_<pid>". Several engineers (and several
/// build trees) run these tests on one host at once, on the same domain ids; with the default
/// prefix a test's observer would receive the graphs and plans of another run's components.
std::string testPrefix();

/// DDS settings for the tests: loopback participant profile, the given domain, testPrefix().
DdsSettings loopbackSettings(int domain_id);

/// A child process; stderr (the JSON log lines) goes to `log_path`, stdout to `log_path`.out.
class Process {
 public:
  Process(const std::string& binary, const std::vector<std::string>& args, std::string log_path);
  ~Process();  ///< SIGKILLs the child if it still runs
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  /// Sends `signal`.
  void signal(int signal);
  /// Whether the child still runs (reaps it when it has exited).
  bool running();
  /// Waits for the exit; the exit code, 128 + signal when killed, or -1 on timeout.
  int wait(std::chrono::milliseconds timeout);
  /// The log lines so far (JSON objects; other lines are skipped).
  std::vector<nlohmann::json> logLines() const;
  /// Waits until some log line satisfies `pred`; returns it (null json on timeout).
  nlohmann::json waitForLog(const std::function<bool(const nlohmann::json&)>& pred,
                            std::chrono::milliseconds timeout) const;
  /// Number of log lines with "event" == `event`.
  int countEvent(const std::string& event) const;
  const std::string& logPath() const { return log_path_; }
  int pid() const { return pid_; }

 private:
  int pid_ = -1;
  int status_ = 0;
  bool exited_ = false;
  std::string log_path_;
};

/// Predicate: the line's "event" is `event`.
std::function<bool(const nlohmann::json&)> isEvent(const std::string& event);

/// A small labelled table-top scene (mOSD labels): a box with a smaller box on it and a ball,
/// rendered by the synthetic Kinect (fixed seed). Frame C, metres.
PointCloud testSceneCloud();

/// Writes testSceneCloud() as a PCD file into `dir`; returns its path.
std::string writeTestScene(const std::string& dir);

/// The scene to run end-to-end tests on: examples/scene.pcd when the repository has it,
/// otherwise the synthetic test scene written into `dir`.
std::string exampleOrTestScene(const std::string& dir);

/// Waits until `pred()` holds, polling; false on timeout.
bool waitUntil(const std::function<bool()>& pred, std::chrono::milliseconds timeout);

}  // namespace cairn::dds::testing
