#include "cairn/core/validation.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "cairn/core/precondition.h"

namespace cairn {
namespace {

TEST(ValidationTest, FailStoresTheReasonAndReturnsFalse) {
  std::string why;
  EXPECT_FALSE(fail(&why, "samples must be >= 1"));
  EXPECT_EQ(why, "samples must be >= 1");
  EXPECT_FALSE(fail(nullptr, "ignored"));
}

TEST(ValidationTest, RequirePreconditionThrowsLogicErrorNamingIt) {
  EXPECT_NO_THROW(requirePrecondition(true, "i < size()"));
  try {
    requirePrecondition(false, "i < size()");
    FAIL() << "no exception";
  } catch (const std::logic_error& e) {
    EXPECT_EQ(std::string(e.what()), "precondition violated: i < size()");
  }
}

}  // namespace
}  // namespace cairn
