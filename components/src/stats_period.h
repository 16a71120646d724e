#pragma once
// The period of a component's "stats" log line from its stats_period_s option (0 or less
// switches the line off, returned as a year) and the timer of the line. Private to dds/src.

#include <chrono>

namespace cairn::components::detail {

inline std::chrono::steady_clock::duration statsPeriod(double seconds) {
  if (seconds <= 0) return std::chrono::hours(24 * 365);
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(seconds));
}

/// When a component's next "stats" line is due (its worker loop asks on every wake-up).
class StatsTimer {
 public:
  using Clock = std::chrono::steady_clock;
  explicit StatsTimer(double seconds)
      : period_(statsPeriod(seconds)), next_(Clock::now() + period_) {}
  /// The time the next line is due (a wake-up time for the worker's wait).
  Clock::time_point next() const { return next_; }
  /// True when the line is due at `now`; the next one is then due a period after `now`.
  bool due(Clock::time_point now) {
    if (now < next_) return false;
    next_ = now + period_;
    return true;
  }

 private:
  Clock::duration period_;
  Clock::time_point next_;
};

}  // namespace cairn::components::detail
