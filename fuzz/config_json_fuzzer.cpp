// The component config reader (cairn/dds/component_config.h) on any JSON document, and the
// validation of what it read.
#include "cairn/components/component_config.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto j = cairn::fuzz::jsonOf(data, size);
  if (!j) return 0;
  cairn::fuzz::expectValueOrInputError([&] {
    const cairn::components::ComponentConfig c =
        cairn::components::componentConfigFromJson(*j, "/nonexistent");
    std::string why;
    (void)c.dds.isValid(&why);
  });
  return 0;
}
