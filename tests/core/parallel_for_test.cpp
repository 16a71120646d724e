#include "cairn/core/parallel_for.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

namespace cairn {
namespace {

TEST(ParallelForTest, RunsEveryIndexOnceWithAnyThreadCount) {
  for (int threads : {0, 1, 2, 5}) {
    std::vector<std::atomic<int>> runs(37);
    parallelFor(runs.size(), threads, [&](std::size_t i) { ++runs[i]; });
    for (std::size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(runs[i].load(), 1) << i << " " << threads;
  }
}

TEST(ParallelForTest, OneThreadFollowsTheGivenOrder) {
  const std::vector<std::size_t> order = {3, 0, 2, 1};
  std::vector<std::size_t> seen;
  parallelFor(order.size(), 1, [&](std::size_t i) { seen.push_back(i); }, order);
  EXPECT_EQ(seen, order);
}

TEST(ParallelForTest, NothingToDo) {
  int calls = 0;
  parallelFor(0, 4, [&](std::size_t) { ++calls; });
  EXPECT_EQ(calls, 0);
}

TEST(ParallelForTest, RethrowsTheBodysExceptionAfterTheWorkersStop) {
  std::atomic<int> calls{0};
  EXPECT_THROW(parallelFor(100, 2,
                           [&](std::size_t i) {
                             ++calls;
                             if (i == 5) throw std::runtime_error("item 5");
                           }),
               std::runtime_error);
  EXPECT_GE(calls.load(), 1);
  EXPECT_LE(calls.load(), 100);
}

TEST(ParallelForTest, RejectsAnOrderOfTheWrongSize) {
  EXPECT_THROW(parallelFor(3, 1, [](std::size_t) {}, {0, 1}), std::logic_error);
}

}  // namespace
}  // namespace cairn
