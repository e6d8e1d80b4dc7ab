#include "cutaway/parallel.h"

#include <gtest/gtest.h>

#include <numeric>
#include <stdexcept>
#include <thread>
#include <vector>

using namespace cutaway;

TEST(ParallelFor, VisitsEveryIndexOnce) {
  for (std::size_t n : {0u, 1u, 7u, 1000u, 100000u}) {
    std::vector<int> hits(n, 0);
    parallelFor(n, [&](std::size_t i) { ++hits[i]; }, 16);
    EXPECT_EQ(std::count(hits.begin(), hits.end(), 1), std::ptrdiff_t(n)) << n;
  }
}

TEST(ParallelFor, RethrowsTheFirstErrorAndStaysUsable) {
  EXPECT_THROW(parallelFor(10000, [](std::size_t i) {
    if (i == 5000) throw std::runtime_error("boom");
  }), std::runtime_error);
  std::atomic<std::size_t> sum{0};
  parallelFor(1000, [&](std::size_t i) { sum += i; });
  EXPECT_EQ(sum.load(), 999u * 1000u / 2);
}

TEST(ParallelFor, NestedAndConcurrentCallsComplete) {
  // A nested call runs serially on its caller; two threads calling at once both finish.
  std::vector<std::atomic<int>> cells(64 * 64);
  parallelFor(64, [&](std::size_t i) { parallelFor(64, [&](std::size_t j) { ++cells[i * 64 + j]; }); });
  for (auto& c : cells) EXPECT_EQ(c.load(), 1);
  std::vector<std::size_t> a(50000), b(50000);
  std::thread other([&] {
    for (int r = 0; r < 20; ++r) parallelFor(a.size(), [&](std::size_t i) { a[i] += i; }, 64);
  });
  for (int r = 0; r < 20; ++r) parallelFor(b.size(), [&](std::size_t i) { b[i] += 2 * i; }, 64);
  other.join();
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i], 20 * i);
    ASSERT_EQ(b[i], 40 * i);
  }
}
