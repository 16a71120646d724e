#include "selection.h"

#include <algorithm>
#include <cmath>

#include "fit_kernels.h"

namespace cairn::perception::detail {

double kthSmallest(double* v, std::size_t n, std::size_t k) {
  auto select = [](double* u, std::size_t m, std::size_t rank) {
    std::nth_element(u, u + rank, u + m);
    return u[rank];
  };
  if (n < kBucketSelectMin) return select(v, n, k);
  double lo_lanes[kMinMaxLanes], hi_lanes[kMinMaxLanes];
  laneMinMax(v, n, lo_lanes, hi_lanes);
  const double lo = *std::min_element(lo_lanes, lo_lanes + kMinMaxLanes);
  const double hi = *std::max_element(hi_lanes, hi_lanes + kMinMaxLanes);
  if (!(hi > lo) || !std::isfinite(hi - lo)) return select(v, n, k);  // all equal, or infinite
  constexpr int kBins = 128;
  // (x - lo) * scale is in [0, kBins) for x in [lo, hi] (the clamp only guards the rounding),
  // and both operations are monotone: the bin never decreases with the value.
  const double scale = (kBins - 0.5) / (hi - lo);
  auto bin = [lo, scale](double x) {
    return std::min(kBins - 1, static_cast<int>((x - lo) * scale));
  };
  int count[kBins] = {};
  for (std::size_t i = 0; i < n; ++i) ++count[bin(v[i])];
  int b = 0;
  std::size_t below = 0;  // the values in the bins before b
  while (below + static_cast<std::size_t>(count[b]) <= k) {
    below += static_cast<std::size_t>(count[b++]);
  }
  // The bin's values to the front (each write goes to a position already read).
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (bin(v[i]) == b) v[m++] = v[i];
  return select(v, m, k - below);
}

}  // namespace cairn::perception::detail
