#include "selection.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>
#include <vector>

namespace {

using cairn::perception::detail::kBucketSelectMin;
using cairn::perception::detail::kthSmallest;

// The value nth_element selects.
double reference(std::vector<double> v, std::size_t k) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

void expectEveryRank(const std::vector<double>& values) {
  for (std::size_t k = 0; k < values.size(); ++k) {
    std::vector<double> v = values;
    EXPECT_EQ(kthSmallest(v.data(), v.size(), k), reference(values, k))
        << "rank " << k << " of " << values.size();
  }
}

TEST(KthSmallest, EqualsNthElementOnNoisyFaces) {
  std::mt19937_64 rng(7);
  // Face coordinates: a few millimetres of noise around a plane, 20 to 600 points.
  for (std::size_t n : {std::size_t{20}, kBucketSelectMin - 1, kBucketSelectMin, std::size_t{108},
                        std::size_t{333}, std::size_t{600}}) {
    std::normal_distribution<double> noise(0.734, 0.002);
    std::vector<double> v(n);
    for (double& x : v) x = noise(rng);
    expectEveryRank(v);
  }
}

TEST(KthSmallest, EqualsNthElementOnSkewedTiedAndExtremeValues) {
  std::mt19937_64 rng(11);
  std::exponential_distribution<double> skew(40.0);
  std::vector<double> skewed(200);
  for (double& x : skewed) x = skew(rng);
  expectEveryRank(skewed);  // most values in the first bins
  std::vector<double> outlier(150, 0.5);
  for (std::size_t i = 0; i < outlier.size(); ++i) outlier[i] += 1e-6 * static_cast<double>(i % 7);
  outlier[3] = 1e6;  // one far value: the others share a bin
  expectEveryRank(outlier);
  expectEveryRank(std::vector<double>(100, -2.25));  // all equal
  std::vector<double> two(90, 1.0);
  std::fill(two.begin(), two.begin() + 45, -1.0);
  expectEveryRank(two);
  std::vector<double> wide(64);
  for (std::size_t i = 0; i < wide.size(); ++i) {
    wide[i] = (i % 2 ? 1.5e308 : -1.5e308) / static_cast<double>(i + 1);
  }
  expectEveryRank(wide);  // hi - lo overflows: nth_element
  std::vector<double> infinite(80, 3.0);
  infinite[10] = std::numeric_limits<double>::infinity();
  infinite[20] = -std::numeric_limits<double>::infinity();
  expectEveryRank(infinite);
}

}  // namespace
