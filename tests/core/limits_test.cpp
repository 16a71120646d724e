// The checked reads of cairn/core/json_read.h and cairn/core/limits.h: integers are read without
// narrowing, limits name themselves, directories are refused as input files, and an OutputFile
// leaves an existing file alone until it commits.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <fstream>
#include <sstream>

#include "cairn/core/error.h"
#include "cairn/core/json_read.h"
#include "cairn/core/limits.h"
#include "cairn/core/output_file.h"

namespace cairn {
namespace {

namespace fs = std::filesystem;

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class ScratchDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("cairn_limits_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST(JsonIntegerTest, ReadsWithoutNarrowing) {
  EXPECT_EQ(jsonInteger(nlohmann::json(4), "x", 0, 10), 4);
  // 4294967300 = 2^32 + 4 was read as 4 by a narrowing get<int>().
  const std::string big = errorOf([] { jsonObjectId(nlohmann::json(4294967300ull), "step.remove"); });
  EXPECT_NE(big.find("step.remove = 4294967300 is outside [2, 2147483647]"), std::string::npos)
      << big;
  EXPECT_NE(errorOf([] { jsonInteger(nlohmann::json(1ull << 40), "step", 0, 100000); })
                .find("1099511627776 is outside"),
            std::string::npos);
  EXPECT_NE(errorOf([] { jsonInteger(nlohmann::json(2.0), "n", 0, 10); }).find("not an integer"),
            std::string::npos);
  EXPECT_NE(errorOf([] { jsonInteger(nlohmann::json(18446744073709551615ull), "n", 0, 10); })
                .find("is outside"),
            std::string::npos);
  EXPECT_NE(errorOf([] { jsonObjectId(nlohmann::json(1), "id"); }).find("outside [2,"),
            std::string::npos);
  EXPECT_NE(errorOf([] { jsonUnsigned(nlohmann::json(-1), "seed"); }).find("seed = -1"),
            std::string::npos);
  EXPECT_EQ(jsonUnsigned(nlohmann::json(18446744073709551615ull), "seed"),
            18446744073709551615ull);
}

TEST(LimitsTest, MessagesNameTheValueAndTheLimit) {
  EXPECT_NO_THROW(limits::requireAtMost(5, 5, "kMaxSamples", "-m"));
  const std::string e = errorOf([] { limits::requireAtMost(6, 5, "kMaxSamples", "-m"); });
  EXPECT_EQ(e, "-m: 6 exceeds the limit of 5 (cairn::limits::kMaxSamples)");
  const nlohmann::json three = {1, 2, 3};
  EXPECT_NO_THROW(requireJsonSizeAtMost(three, 3, "kMaxSteps", "plan.steps"));
  EXPECT_NE(errorOf([&] { requireJsonSizeAtMost(three, 2, "kMaxSteps", "plan.steps"); })
                .find("plan.steps has 3 entries, more than the limit of 2"),
            std::string::npos);
}

TEST_F(ScratchDir, DirectoriesAndMissingFilesAreInputErrors) {
  const std::string d = dir_.string();
  EXPECT_NE(errorOf([&] { readJsonFile(d); }).find("is a directory"), std::string::npos);
  EXPECT_NE(errorOf([&] { readJsonFile(d + "/nope.json"); }).find("no such file"),
            std::string::npos);
  std::ofstream(dir_ / "bad.json") << "{\"a\": ";
  EXPECT_NE(errorOf([&] { readJsonFile(d + "/bad.json"); }).find("not valid JSON"),
            std::string::npos);
  std::ofstream(dir_ / "big.txt") << std::string(100, 'x');
  EXPECT_NE(errorOf([&] { readInputFile(d + "/big.txt", 99, "kMaxJsonFileBytes"); })
                .find("100 exceeds the limit of 99 (cairn::limits::kMaxJsonFileBytes)"),
            std::string::npos);
  EXPECT_EQ(readInputFile(d + "/big.txt", 100, "kMaxJsonFileBytes").size(), 100u);
}

TEST_F(ScratchDir, OutputFileReplacesOnlyOnCommit) {
  const fs::path target = dir_ / "out.json";
  std::ofstream(target) << "old";
  {
    OutputFile f(target.string());
    f.stream() << "half of the new";
    // Abandoned (as when the writer throws): the old content stays, no temporary is left.
  }
  EXPECT_EQ(readAll(target), "old");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
  {
    OutputFile f(target.string());
    f.stream() << "new";
    f.commit();
  }
  EXPECT_EQ(readAll(target), "new");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
  EXPECT_NE(errorOf([&] { OutputFile f(dir_.string()); }).find("is a directory"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { OutputFile f((dir_ / "no" / "x.json").string()); })
                .find("cannot open for writing"),
            std::string::npos);
}

}  // namespace
}  // namespace cairn
