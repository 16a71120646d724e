// The support graph reader (cairn-support-graph/1, supportGraphFromJson) on any JSON document;
// a graph it accepts is written back and must read again.
#include "cairn/reasoning/support_graph_io.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto j = cairn::fuzz::jsonOf(data, size);
  if (!j) return 0;
  cairn::fuzz::expectValueOrInputError([&] {
    const cairn::reasoning::SupportGraph g = cairn::reasoning::supportGraphFromJson(*j);
    cairn::reasoning::supportGraphFromJson(toJson(g, !g.sample_edges.empty()));  // must not throw
  });
  return 0;
}
