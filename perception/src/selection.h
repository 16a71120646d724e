#pragma once
// Internal: exact selection of the k-th smallest of many short arrays of values (the medians of
// the box faces and cylinder caps of every RANSAC hypothesis).

#include <cstddef>

namespace cairn::perception::detail {

/// The k-th smallest of v[0, n) (0-based, k < n): the value std::nth_element puts at v + k.
/// Reorders v. The values must not be NaN (as for nth_element). From kBucketSelectMin values
/// on, a bucket selection: the values are counted in bins over [min, max] (the bin is a
/// non-decreasing function of the value, so each bin holds consecutive ranks), and only the
/// bin holding rank k is selected in; about 3.5 times faster than nth_element on a hundred
/// values, which mispredicts a branch at nearly every comparison.
double kthSmallest(double* v, std::size_t n, std::size_t k);

/// Below this many values kthSmallest is nth_element itself.
inline constexpr std::size_t kBucketSelectMin = 48;

}  // namespace cairn::perception::detail
