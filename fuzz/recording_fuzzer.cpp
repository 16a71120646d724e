// The recording reader (cairn-recording/1) on any bytes, and what check-plan --log takes out of
// a recording it accepts (the CDR samples decoded and converted).
#include "cairn/recording/recorded_inputs.h"
#include "cairn/recording/recording_file.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = cairn::fuzz::fileWith(data, size, ".rec");
  cairn::fuzz::expectValueOrInputError([&] {
    const cairn::recording::Recording r = cairn::recording::readRecording(path);
    cairn::recording::checkInputsFromRecording(r);
  });
  return 0;
}
