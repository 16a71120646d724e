// One limit per quantity: the DDS edge's message limits default to the hard limits of
// cairn/core/limits.h that the file readers and the CLI use, and a config may lower them but not
// raise them (max_samples was 10^6 for a peer's graph while -m and a graph file stopped at 10^5).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "cairn/core/error.h"
#include "cairn/core/limits.h"
#include "cairn/dds/dds_settings.h"
#include "cairn/dds/message_limits.h"

namespace cairn::dds {
namespace {

TEST(MessageLimitsTest, DefaultsAreTheHardLimits) {
  const MessageLimits l;
  EXPECT_TRUE(l.isValid(nullptr));
  EXPECT_EQ(l.max_points, limits::kMaxCloudPoints);
  EXPECT_EQ(l.max_objects, limits::kMaxObjects);
  EXPECT_EQ(l.max_edges, limits::kMaxEdges);
  EXPECT_EQ(l.max_steps, limits::kMaxSteps);
  EXPECT_EQ(l.max_samples, limits::kMaxSamples);
}

TEST(MessageLimitsTest, AConfigMayLowerButNotRaiseThem) {
  MessageLimits lower;
  lower.max_samples = 1000;
  lower.max_objects = 64;
  EXPECT_TRUE(lower.isValid(nullptr));

  MessageLimits raised;
  raised.max_samples = 1'000'000;
  std::string why;
  EXPECT_FALSE(raised.isValid(&why));
  EXPECT_EQ(why,
            "message limits: max_samples 1000000 exceeds the limit of 100000 "
            "(cairn::limits::kMaxSamples)");
  raised = MessageLimits{};
  raised.max_points = limits::kMaxCloudPoints + 1;
  EXPECT_FALSE(raised.isValid(&why));
  EXPECT_NE(why.find("kMaxCloudPoints"), std::string::npos) << why;

  // The same through a component config's "dds" object.
  const nlohmann::json config = {{"limits", {{"max_samples", 1'000'000}}}};
  try {
    ddsSettingsFromJson(config);
    ADD_FAILURE() << "a raised limit was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("max_samples 1000000 exceeds the limit of 100000"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace cairn::dds
