#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

#include "eaae/core/parallel.hpp"

namespace eaae {
namespace {

TEST(ThreadPool, RunsEveryIndexOnceLoopAfterLoop) {
  ThreadPool pool(3);
  EXPECT_EQ(pool.threads(), 3);
  for (int loop = 0; loop < 200; ++loop) {
    const int n = loop % 17;
    std::vector<std::atomic<int>> hits(static_cast<size_t>(n));
    pool.ParallelFor(n, [&](int i) { hits[static_cast<size_t>(i)]++; });
    for (int i = 0; i < n; ++i)
      ASSERT_EQ(hits[static_cast<size_t>(i)].load(), 1) << loop << " " << i;
  }
}

TEST(ThreadPool, RethrowsAndStaysUsable) {
  ThreadPool pool(2);
  std::atomic<int> ran{0};
  EXPECT_THROW(pool.ParallelFor(50,
                                [&](int i) {
                                  ++ran;
                                  if (i == 7) throw std::runtime_error("seven");
                                }),
               std::runtime_error);
  EXPECT_EQ(ran.load(), 50);  // the other calls still ran
  int sum = 0;
  ThreadPool one(1);
  one.ParallelFor(4, [&](int i) { sum += i; });  // the caller alone, in order
  EXPECT_EQ(sum, 6);
  std::atomic<int> again{0};
  pool.ParallelFor(10, [&](int) { ++again; });
  EXPECT_EQ(again.load(), 10);
  EXPECT_THROW(ThreadPool(0), std::exception);
}

TEST(ThreadPool, LoopsFromSeveralThreadsTakeTurns) {
  ThreadPool pool(2);
  std::atomic<long> total{0};
  ParallelFor(4, 4, [&](int) {
    for (int k = 0; k < 50; ++k) pool.ParallelFor(8, [&](int i) { total += i; });
  });
  EXPECT_EQ(total.load(), 4L * 50 * 28);
}

}  // namespace
}  // namespace eaae
