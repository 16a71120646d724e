#pragma once
// The RTPS serialized-payload encapsulation identifiers (the payload's first two bytes, big
// endian; DDS-XTypes 1.3, 7.6.3.1.2) by name, for error messages. Private to dds/src.

#include <string>

namespace cairn::dds::detail {

/// "CDR little-endian", "XCDR2 little-endian", ... ; "unknown" for other values.
std::string encapsulationName(unsigned kind);

}  // namespace cairn::dds::detail
