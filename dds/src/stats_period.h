#pragma once
// The period of a component's "stats" log line from its stats_period_s option: 0 (or less)
// switches the line off, returned as a year. Private to dds/src.

#include <chrono>

namespace cairn::dds::detail {

inline std::chrono::steady_clock::duration statsPeriod(double seconds) {
  if (seconds <= 0) return std::chrono::hours(24 * 365);
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(seconds));
}

}  // namespace cairn::dds::detail
