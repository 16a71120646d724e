// The scene readers: cairn-probabilistic-scene/1 (probabilisticSceneFromJson) and the plain
// scene (sceneFromJson) on any JSON document.
#include "cairn/core/json.h"
#include "cairn/perception/probabilistic_scene.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto j = cairn::fuzz::jsonOf(data, size);
  if (!j) return 0;
  cairn::fuzz::expectValueOrInputError([&] { cairn::perception::probabilisticSceneFromJson(*j); });
  cairn::fuzz::expectValueOrInputError([&] { cairn::sceneFromJson(*j); });
  return 0;
}
