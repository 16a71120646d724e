#pragma once
// The liveliness of one MANUAL_BY_TOPIC writer, asserted by a thread of its own every period
// (the QoS's announcement period, or a quarter of the lease without one) for as long as the
// writer exists: the writer is then alive exactly while its process runs, as AUTOMATIC
// liveliness promises, but its readers track it per writer. Fast DDS 2.9's readers do not for
// AUTOMATIC writers: any participant's liveliness message (WLPListener) or any AUTOMATIC
// writer's data asserts every AUTOMATIC writer the participant knows, and the messages of the
// reader's own participant are ignored, so a killed writer stayed alive while another process
// lived, and writers of the same participant (cairn bringup) expired 2 s after their last
// sample (docs/dds.md, "Liveliness"). Private to dds/src.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>

namespace eprosima::fastdds::dds {
class DataWriter;
}  // namespace eprosima::fastdds::dds

namespace cairn::dds::detail {

class LivelinessAssertion {
 public:
  /// Starts asserting `writer` (not owned; must outlive this) every `period` (> 0).
  LivelinessAssertion(eprosima::fastdds::dds::DataWriter* writer,
                      std::chrono::nanoseconds period);
  /// Stops and joins the thread; delete the writer after this.
  ~LivelinessAssertion();
  LivelinessAssertion(const LivelinessAssertion&) = delete;
  LivelinessAssertion& operator=(const LivelinessAssertion&) = delete;

  /// The period for a writer's liveliness QoS, or zero when the writer needs no assertion (not
  /// MANUAL_BY_TOPIC, or an infinite lease). Lease and announcement period in nanoseconds
  /// (negative: infinite).
  static std::chrono::nanoseconds periodFor(bool manual_by_topic, std::int64_t lease_ns,
                                            std::int64_t announcement_ns);

 private:
  void run();

  eprosima::fastdds::dds::DataWriter* writer_;
  std::chrono::nanoseconds period_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace cairn::dds::detail
