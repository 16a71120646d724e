#include "standing_excuse.h"

#include "cairn/reasoning/standing_draw.h"

namespace cairn::reasoning::detail {

ExcuseProbabilities excuseProbabilities(const std::vector<std::pair<int, int>>& at_rest,
                                        int analysed, double eps) {
  ExcuseProbabilities out;
  for (const auto& [id, k] : at_rest) {
    const double r = static_cast<double>(k) / analysed;  // P(o at rest as drawn)
    // eps = 0: 1 when r = 0 (0 / 0 taken as its limit), else 0.
    const double p = r <= 0.0 ? 1.0 : eps / (eps + (1.0 - eps) * r);
    if (p > 0.0) out.emplace_back(id, p);
  }
  return out;
}

std::vector<int> excusedObjects(const ExcuseProbabilities& p, std::uint64_t seed, int draw) {
  std::vector<int> out;
  for (const auto& [id, probability] : p) {
    // The 53 high bits of the stream's seed (SplitMix64-mixed) as a uniform in [0, 1).
    const double u = static_cast<double>(objectRedrawSeed(seed, draw, id, 0) >> 11) * 0x1.0p-53;
    if (probability >= 1.0 || u < probability) out.push_back(id);
  }
  return out;
}

}  // namespace cairn::reasoning::detail
