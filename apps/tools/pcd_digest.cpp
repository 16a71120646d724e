// cairn_pcd_digest FILE...: one line per PCD file with what the reader made of it: width, height,
// points, and FNV-1a digests of the point, colour and label arrays (or the reader's error). Two
// builds of the reader load the same clouds when their outputs are identical
// (scripts/compare_pcd_loads.sh).
#include <cstdint>
#include <cstdio>
#include <exception>
#include <string>

#include "cairn/perception/pcd_io.h"

namespace {

std::uint64_t fnv1a(const void* data, std::size_t size) {
  std::uint64_t h = 1469598103934665603ull;
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

}  // namespace

int main(int argc, char** argv) {
  int failures = 0;
  for (int i = 1; i < argc; ++i) {
    try {
      const cairn::PointCloud c = cairn::perception::readPcd(argv[i]);
      std::printf("%s %u %u %zu %016llx %016llx %016llx\n", argv[i], c.width, c.height,
                  c.points.size(),
                  static_cast<unsigned long long>(
                      fnv1a(c.points.data(), c.points.size() * sizeof(c.points[0]))),
                  static_cast<unsigned long long>(fnv1a(c.colors.data(), c.colors.size() * 4)),
                  static_cast<unsigned long long>(fnv1a(c.labels.data(), c.labels.size() * 4)));
    } catch (const std::exception& e) {
      std::printf("%s error: %s\n", argv[i], e.what());
      ++failures;
    }
  }
  return failures == 0 ? 0 : 1;
}
