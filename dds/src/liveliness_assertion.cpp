#include "liveliness_assertion.h"

#include <fastdds/dds/publisher/DataWriter.hpp>

namespace cairn::dds::detail {

LivelinessAssertion::LivelinessAssertion(eprosima::fastdds::dds::DataWriter* writer,
                                         std::chrono::nanoseconds period)
    : writer_(writer), period_(period) {
  writer_->assert_liveliness();  // alive from the start, before the first period
  thread_ = std::thread([this] { run(); });
}

LivelinessAssertion::~LivelinessAssertion() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

std::chrono::nanoseconds LivelinessAssertion::periodFor(bool manual_by_topic,
                                                        std::int64_t lease_ns,
                                                        std::int64_t announcement_ns) {
  if (!manual_by_topic || lease_ns <= 0) return std::chrono::nanoseconds(0);
  if (announcement_ns > 0 && announcement_ns < lease_ns) {
    return std::chrono::nanoseconds(announcement_ns);
  }
  return std::chrono::nanoseconds(lease_ns / 4);
}

void LivelinessAssertion::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  auto next = std::chrono::steady_clock::now() + period_;
  while (!cv_.wait_until(lock, next, [this] { return stopping_; })) {
    // A heartbeat with the liveliness flag to every matched reader (RTPS 8.4.2.2.3).
    writer_->assert_liveliness();
    next += period_;
    const auto now = std::chrono::steady_clock::now();
    if (next < now) next = now + period_;  // a stalled machine: no burst of catch-up asserts
  }
}

}  // namespace cairn::dds::detail
