// The reasoning component's validation of a received support graph sample: the payload bytes
// (encapsulation + CDR) read by readGraphWire, as the component's reader does.
#include "cairn/dds/graph_wire.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static cairn::dds::GraphMessage out;  // reused across inputs, as the component reuses it
  static cairn::dds::GraphWireScratch scratch;
  cairn::fuzz::expectValueOrInputError(
      [&] { cairn::dds::readGraphWire(data, size, cairn::dds::MessageLimits{}, &out, &scratch); });
  return 0;
}
