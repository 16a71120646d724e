#pragma once
// The liveliness of the writers a component's reader depends on, from the reader's liveliness
// events (EndpointEvents::liveliness): a writer whose lease expired (process killed, network
// gone) counts as not alive and is logged "upstream_lost" (warn); one that left cleanly is
// simply no longer alive ("upstream_left", info); a new or returning one is "upstream_alive".
// Private to dds/src.

#include <string>

#include "cairn/components/log.h"

namespace cairn::components::detail {

class UpstreamLiveliness {
 public:
  /// `log` must outlive this; `topic` is named in the log lines.
  UpstreamLiveliness(const Logger& log, std::string topic) : log_(&log), topic_(std::move(topic)) {}

  /// Takes the reader's new counts and logs the change. Not synchronized: call it under the
  /// component's lock. @return true when a writer was lost (the caller counts it).
  bool update(int alive, int not_alive);

 private:
  const Logger* log_;
  std::string topic_;
  int alive_ = 0;
  int not_alive_ = 0;
};

}  // namespace cairn::components::detail
