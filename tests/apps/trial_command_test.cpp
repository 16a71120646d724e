// `cairn synth --weights` and `cairn trial` end to end: bad input exits 2 and says why; a small
// top-down set is generated and run through the trials, and the JSON is cairn-trials/1.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "apps/cli_fixture.h"

namespace cairn {
namespace {

using testing::readFile;

using TrialCommandTest = testing::CliTest;

TEST_F(TrialCommandTest, WeightsAndTrialsEndToEnd) {
  const std::string dir = (root_ / "set").string();
  EXPECT_EQ(run("synth --scenes 1 --weights tower=1 --out '" + dir + "'"), 2);
  EXPECT_NE(err().find("unknown structure \"tower\""), std::string::npos) << err();
  EXPECT_EQ(run("synth --scenes 1 --weights single=x --out '" + dir + "'"), 2);
  EXPECT_EQ(run("synth --scenes 1 --weights single=0,top-down=1 --out '" + dir + "'"), 2);
  EXPECT_NE(err().find("weight_single must be positive"), std::string::npos) << err();
  EXPECT_EQ(run("trial --dataset '" + dir + "'"), 2);  // nothing written on bad input
  EXPECT_NE(err().find("not a directory"), std::string::npos) << err();

  // Nearly only top-down structures (three objects each).
  ASSERT_EQ(run("synth --scenes 1 --seed 4 --objects 3 --weights single=0.01,stacked=0,bridge=0,"
                "leaning=0,top-down=1 --out '" +
                dir + "' --summary -"),
            0)
      << err();
  const nlohmann::json summary = nlohmann::json::parse(out());
  EXPECT_EQ(summary.at("total_objects"), 3);
  EXPECT_EQ(run("trial --dataset '" + dir + "' --policies prob,tower"), 2);
  EXPECT_NE(err().find("unknown policy \"tower\""), std::string::npos) << err();

  const std::string json = (root_ / "trials.json").string();
  const int code =
      run("trial --dataset '" + dir + "' --policies prob,height -m 50 --json '" + json + "'");
  EXPECT_TRUE(code == 0 || code == 1) << err();
  EXPECT_NE(err().find("trial: 1/1 synth000"), std::string::npos) << err();
  const nlohmann::json j = nlohmann::json::parse(readFile(json));
  EXPECT_EQ(j.at("format"), "cairn-trials/1");
  ASSERT_EQ(j.at("results").size(), 3u);  // prob with 2 and 1 hands, height
  EXPECT_EQ(j["results"][0]["policy"], "prob");
  EXPECT_EQ(j["results"][0]["hands"], 2);
  EXPECT_EQ(j["results"][2]["policy"], "height");
  for (const auto& r : j["results"]) {
    EXPECT_EQ(r.at("scenes"), 1);
    EXPECT_EQ(r.at("task"), "clear");
  }
  EXPECT_EQ(code == 1,
            j["results"][0]["collapses"].get<int>() + j["results"][1]["collapses"].get<int>() > 0);
  EXPECT_TRUE(j.at("scenes").contains("synth000"));
  EXPECT_EQ(run("trial --help"), 0);
}

}  // namespace
}  // namespace cairn
