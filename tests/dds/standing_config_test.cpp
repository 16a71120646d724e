// The components' posterior: prob-rest by default, the paper's with "standing": false in the
// config file's perception.support section.
#include <gtest/gtest.h>

#include "cairn/components/component_config.h"
#include "cairn/core/error.h"

namespace cairn::dds {
namespace {

TEST(StandingConfig, ComponentsDefaultToProbRestAndTheConfigChoosesThePapers) {
  EXPECT_TRUE(
      components::componentConfigFromJson(nlohmann::json::object()).perception.support.standing);
  const nlohmann::json paper = {{"perception", {{"support", {{"standing", false}}}}}};
  EXPECT_FALSE(components::componentConfigFromJson(paper).perception.support.standing);
  const nlohmann::json bad = {{"perception", {{"support", {{"standing", "yes"}}}}}};
  EXPECT_THROW(components::componentConfigFromJson(bad), InputError);
}

}  // namespace
}  // namespace cairn::dds
