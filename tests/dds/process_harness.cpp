#include "process_harness.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "cairn/perception/pcd_io.h"
#include "cairn/synthetic/camera.h"
#include "cairn/synthetic/renderer.h"
#include "cairn/synthetic/scene_builder.h"

namespace cairn::dds::testing {

namespace fs = std::filesystem;

std::string binDir() {
  const char* dir = std::getenv("CAIRN_BIN_DIR");
  return dir ? dir : "";
}

std::string tempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("cairn_dds_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

std::string testPrefix() { return "cairn_test_" + std::to_string(::getpid()); }

DdsSettings loopbackSettings(int domain_id) {
  DdsSettings s;
  s.domain_id = domain_id;
  s.topic_prefix = testPrefix();
  s.participant_profile = "cairn_loopback";
  return s;
}

Process::Process(const std::string& binary, const std::vector<std::string>& args,
                 std::string log_path)
    : log_path_(std::move(log_path)) {
  std::vector<std::string> argv_store{binary};
  argv_store.insert(argv_store.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_store) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string out_path = log_path_ + ".out";
  pid_ = ::fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    const int err = ::open(log_path_.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    const int out = ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (err >= 0) ::dup2(err, 2);
    if (out >= 0) ::dup2(out, 1);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
}

Process::~Process() {
  if (running()) {
    ::kill(pid_, SIGKILL);
    wait(std::chrono::seconds(10));
  }
}

void Process::signal(int sig) {
  if (!exited_) ::kill(pid_, sig);
}

bool Process::running() {
  if (exited_) return false;
  int status = 0;
  const int r = ::waitpid(pid_, &status, WNOHANG);
  if (r == pid_) {
    exited_ = true;
    status_ = status;
    return false;
  }
  return true;
}

int Process::wait(std::chrono::milliseconds timeout) {
  if (!waitUntil([&] { return !running(); }, timeout)) return -1;
  if (WIFEXITED(status_)) return WEXITSTATUS(status_);
  if (WIFSIGNALED(status_)) return 128 + WTERMSIG(status_);
  return -1;
}

std::vector<nlohmann::json> Process::logLines() const {
  std::vector<nlohmann::json> lines;
  std::ifstream in(log_path_);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line.front() != '{') continue;
    try {
      lines.push_back(nlohmann::json::parse(line));
    } catch (const nlohmann::json::exception&) {
      // A partly written last line: skip it.
    }
  }
  return lines;
}

nlohmann::json Process::waitForLog(const std::function<bool(const nlohmann::json&)>& pred,
                                   std::chrono::milliseconds timeout) const {
  nlohmann::json found;
  waitUntil(
      [&] {
        for (const auto& l : logLines()) {
          if (pred(l)) {
            found = l;
            return true;
          }
        }
        return false;
      },
      timeout);
  return found;
}

int Process::countEvent(const std::string& event) const {
  int n = 0;
  for (const auto& l : logLines()) n += l.value("event", "") == event;
  return n;
}

std::function<bool(const nlohmann::json&)> isEvent(const std::string& event) {
  return [event](const nlohmann::json& l) { return l.value("event", "") == event; };
}

PointCloud testSceneCloud() {
  synthetic::SceneBuilder b(1.0, 0.7);
  const int bottom = b.addBoxOnTable({0.16, 0.12, 0.08}, -0.05, 0.0, 0.2);
  b.addBoxOn(bottom, {0.08, 0.08, 0.06}, 0.0, 0.0, 0.1);
  b.addSphereOnTable(0.04, 0.15, -0.1);
  const Eigen::Isometry3d X_WC =
      synthetic::lookAt(Eigen::Vector3d(0.0, -0.7, 0.55), Eigen::Vector3d(0.0, 0.0, 0.05));
  synthetic::RenderOptions options;
  options.seed = 11;
  return synthetic::renderScene(b.scene(), X_WC, synthetic::CameraIntrinsics{}, options);
}

std::string writeTestScene(const std::string& dir) {
  const std::string path = (fs::path(dir) / "test_scene.pcd").string();
  perception::writePcd(path, testSceneCloud(), perception::PcdEncoding::kBinaryCompressed);
  return path;
}

std::string exampleOrTestScene(const std::string& dir) {
  const fs::path example = fs::path(CAIRN_SOURCE_DIR) / "examples" / "scene.pcd";
  if (fs::is_regular_file(example)) return example.string();
  return writeTestScene(dir);
}

bool waitUntil(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return true;
}

}  // namespace cairn::dds::testing
