#include "option_checks.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "cairn/core/error.h"
#include "cairn/core/limits.h"

namespace cairn::cli {

const CLI::Validator& unsignedInteger() {
  static const CLI::Validator check(
      [](std::string& value) -> std::string {
        const auto first = value.find_first_not_of(" \t");
        if (first != std::string::npos && value[first] == '-') {
          return "must be a non-negative integer (0 .. 2^64-1), not " + value;
        }
        return {};
      },
      "UINT");
  return check;
}

void requireTarget(int target) {
  throwInputErrorUnless(target == -1 || target >= 2,
                        "--target " + std::to_string(target) +
                            ": not an object id (objects are 2, 3, ...; 1 is the table; leave "
                            "--target out to clear the table)");
}

void requireSamples(long long samples, const std::string& option) {
  throwInputErrorUnless(samples >= 1, option + " must be at least 1");
  limits::requireAtMost(static_cast<std::uint64_t>(samples), limits::kMaxSamples, "kMaxSamples",
                        option);
}

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace cairn::cli
