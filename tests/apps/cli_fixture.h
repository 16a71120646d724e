#pragma once
// The fixture of the command-line tests: the `cairn` binary as a real process (found through
// CAIRN_BIN_DIR, set by CTest; the test skips with a message where it is not built), a fresh
// scratch directory per test, and the exit code, stdout and stderr of each run.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace cairn::testing {

/// The whole content of a file ("" if it cannot be read).
inline std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class CliTest : public ::testing::Test {
 protected:
  /// Finds the binary (or skips) and makes the scratch directory. Subclasses that override
  /// SetUp call it first and return when IsSkipped().
  void SetUp() override {
    const char* dir = std::getenv("CAIRN_BIN_DIR");
    binary_ = dir == nullptr ? std::string() : std::string(dir) + "/cairn";
    if (binary_.empty() || !std::filesystem::exists(binary_)) {
      GTEST_SKIP() << "the cairn binary is not built (CAIRN_BIN_DIR=" << binary_ << ")";
    }
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = std::filesystem::temp_directory_path() /
            ("cairn_cli_test_" + std::to_string(::getpid()) + "_" + info->test_suite_name() +
             "_" + info->name());
    std::filesystem::remove_all(root_);
    std::filesystem::create_directories(root_);
  }
  void TearDown() override {
    if (!root_.empty()) std::filesystem::remove_all(root_);
  }

  /// A file of the scratch directory: its path, and quoted for the shell.
  std::string file(const std::string& name) const { return (root_ / name).string(); }
  std::string path(const std::string& name) const { return "'" + file(name) + "'"; }
  void write(const std::string& name, const nlohmann::json& j) const {
    std::ofstream(root_ / name) << j.dump(1);
  }
  void writeText(const std::string& name, const std::string& text) const {
    std::ofstream(root_ / name, std::ios::binary) << text;
  }
  nlohmann::json json(const std::string& name) const {
    return nlohmann::json::parse(readFile(root_ / name));
  }

  /// Runs `cairn ARGS` (ARGS as the shell reads them) with stdout and stderr to files; returns
  /// the exit code (-1 if it did not exit normally).
  int run(const std::string& args) {
    const std::string command =
        "'" + binary_ + "' " + args + " > " + path("out.txt") + " 2> " + path("err.txt");
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string out() const { return readFile(root_ / "out.txt"); }
  std::string err() const { return readFile(root_ / "err.txt"); }

  std::string binary_;
  std::filesystem::path root_;
};

}  // namespace cairn::testing
