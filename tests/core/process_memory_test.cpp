#include "cairn/core/process_memory.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <memory>

TEST(ProcessMemory, KeepFreedMemoryIsAcceptedByGlibc) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "ASan's allocator replaces glibc's malloc; its mallopt() changes nothing";
#elif defined(__GLIBC__)
  EXPECT_TRUE(cairn::keepFreedMemory());
  // Allocation still works after the change, small and large.
  for (std::size_t n : {std::size_t{64}, std::size_t{8} << 20}) {
    std::unique_ptr<char[]> block(new char[n]);
    std::memset(block.get(), 1, n);
    EXPECT_EQ(block[n - 1], 1);
  }
#else
  EXPECT_FALSE(cairn::keepFreedMemory());
#endif
}
