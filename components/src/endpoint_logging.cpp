#include "endpoint_logging.h"

namespace cairn::components::detail {

dds::EndpointEvents loggedEndpointEvents(const Logger& log, const std::string& endpoint,
                                         const std::string& matched_event) {
  dds::EndpointEvents events;
  const Logger* l = &log;
  if (!matched_event.empty()) {
    events.matched = [l, matched_event](int n) { l->info(matched_event, {{"matched", n}}); };
  }
  events.incompatible_qos = [l, event = endpoint + "_incompatible_qos"](const std::string& p) {
    l->warn(event, {{"policy", p}});
  };
  return events;
}

}  // namespace cairn::components::detail
