#include "encapsulation.h"

namespace cairn::dds::detail {

std::string encapsulationName(unsigned kind) {
  switch (kind) {
    case 0x0000:
      return "CDR big-endian";
    case 0x0001:
      return "CDR little-endian";
    case 0x0002:
      return "PL_CDR big-endian";
    case 0x0003:
      return "PL_CDR little-endian";
    case 0x0006:
      return "XCDR2 big-endian";
    case 0x0007:
      return "XCDR2 little-endian";
    case 0x0008:
      return "XCDR2 delimited big-endian";
    case 0x0009:
      return "XCDR2 delimited little-endian";
    case 0x000a:
      return "XCDR2 parameter list big-endian";
    case 0x000b:
      return "XCDR2 parameter list little-endian";
    default:
      return "unknown";
  }
}

}  // namespace cairn::dds::detail
