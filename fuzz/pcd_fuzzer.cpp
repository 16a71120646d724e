// The PCD reader (ascii, binary, binary_compressed; cairn/perception/pcd_io.h) on any bytes.
#include "cairn/perception/pcd_io.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = cairn::fuzz::fileWith(data, size, ".pcd");
  cairn::fuzz::expectValueOrInputError([&] {
    const cairn::PointCloud c = cairn::perception::readPcd(path);
    // What the reader promises: width x height points, colours / labels empty or parallel.
    if (static_cast<std::uint64_t>(c.width) * c.height != c.points.size() ||
        (!c.colors.empty() && c.colors.size() != c.points.size()) ||
        (!c.labels.empty() && c.labels.size() != c.points.size())) {
      __builtin_trap();
    }
  });
  return 0;
}
