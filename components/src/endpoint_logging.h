#pragma once
// The components' standard logging of an endpoint's events: "<matched_event>" (info, with the
// matched count) when the number of matched peers changes, "<endpoint>_incompatible_qos" (warn,
// with the policy) when a peer does not match. Private to dds/src.

#include <string>

#include "cairn/components/log.h"
#include "cairn/dds/participant.h"

namespace cairn::components::detail {

/// Events for one endpoint named `endpoint` ("graph", "plan", ...). `log` must outlive the
/// endpoint made with them. An empty `matched_event` logs no matched changes.
dds::EndpointEvents loggedEndpointEvents(const Logger& log, const std::string& endpoint,
                                         const std::string& matched_event);

}  // namespace cairn::components::detail
