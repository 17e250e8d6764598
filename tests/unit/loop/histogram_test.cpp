#include "loop/histogram.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

namespace {

using vfix::LatencyHistogram;

TEST(LatencyHistogram, BucketsTileTheRangeWithinOnePercent) {
  // Every value falls in a bucket that contains it, and above the exact
  // range a bucket is at most 1/128 of its lower edge wide.
  for (uint64_t v = 0; v < 5000; ++v) {
    const std::size_t i = LatencyHistogram::index_of(v);
    ASSERT_LE(LatencyHistogram::lower_of(i), v);
    ASSERT_LT(v, LatencyHistogram::upper_of(i));
  }
  for (double v = 128; v < 1e10; v *= 1.0137) {
    const auto u = static_cast<uint64_t>(v);
    const std::size_t i = LatencyHistogram::index_of(u);
    ASSERT_LE(LatencyHistogram::lower_of(i), u);
    ASSERT_LT(u, LatencyHistogram::upper_of(i));
    const double width = double(LatencyHistogram::upper_of(i) - LatencyHistogram::lower_of(i));
    ASSERT_LE(width / double(LatencyHistogram::lower_of(i)), 1.0 / 128 + 1e-12);
  }
  for (std::size_t i = 0; i + 1 < LatencyHistogram::bucket_count(); ++i)
    ASSERT_EQ(LatencyHistogram::upper_of(i), LatencyHistogram::lower_of(i + 1)) << "no gaps";
  EXPECT_EQ(LatencyHistogram::index_of(LatencyHistogram::kHighestNs) + 1, LatencyHistogram::bucket_count());
  EXPECT_LT(LatencyHistogram::bucket_count(), 4000u) << "small enough to preallocate per phase";
}

TEST(LatencyHistogram, EmptyIsAllZero) {
  LatencyHistogram h;
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.percentile_ns(0.5), 0);
  const vfix::LatencyStats s = h.stats();
  EXPECT_EQ(s.count, 0u);
  EXPECT_EQ(s.max_s, 0.0);
  EXPECT_TRUE(h.nonempty_buckets().empty());
}

TEST(LatencyHistogram, PercentilesOfAUniformDistribution) {
  LatencyHistogram h;
  // 1 us .. 10 ms in 1 us steps.
  for (int64_t us = 1; us <= 10000; ++us) h.record(us * 1000);
  EXPECT_EQ(h.count(), 10000u);
  EXPECT_EQ(h.min_ns(), 1000);
  EXPECT_EQ(h.max_ns(), 10'000'000);
  EXPECT_DOUBLE_EQ(h.mean_ns(), 5000.5 * 1000);
  const auto near = [](int64_t got, double want) { return std::abs(double(got) - want) <= 0.01 * want; };
  EXPECT_TRUE(near(h.percentile_ns(0.5), 5'000'000)) << h.percentile_ns(0.5);
  EXPECT_TRUE(near(h.percentile_ns(0.99), 9'900'000)) << h.percentile_ns(0.99);
  EXPECT_TRUE(near(h.percentile_ns(0.999), 9'990'000)) << h.percentile_ns(0.999);
  EXPECT_EQ(h.percentile_ns(1.0), 10'000'000);
  EXPECT_EQ(h.percentile_ns(0.0), 1000);
  const vfix::LatencyStats s = h.stats();
  EXPECT_NEAR(s.p50_s, 5e-3, 5e-5);
  EXPECT_DOUBLE_EQ(s.max_s, 10e-3);
  EXPECT_DOUBLE_EQ(s.min_s, 1e-6);
}

TEST(LatencyHistogram, SmallValuesAreExact) {
  LatencyHistogram h;
  for (int i = 0; i < 99; ++i) h.record(10);
  h.record(50);
  EXPECT_EQ(h.percentile_ns(0.5), 10);
  EXPECT_EQ(h.percentile_ns(0.99), 10);
  EXPECT_EQ(h.percentile_ns(0.995), 50);
}

TEST(LatencyHistogram, ClampsOutOfRangeValues) {
  LatencyHistogram h;
  h.record(-5);
  h.record(LatencyHistogram::kHighestNs * 3);
  EXPECT_EQ(h.min_ns(), 0);
  EXPECT_EQ(h.max_ns(), LatencyHistogram::kHighestNs);
  EXPECT_EQ(h.count(), 2u);
}

TEST(LatencyHistogram, NonemptyBucketsAddUpAndResetClears) {
  LatencyHistogram h;
  for (int i = 0; i < 1000; ++i) h.record(1000 + (i % 37) * 250);
  uint64_t total = 0;
  double prev = -1;
  for (const auto& b : h.nonempty_buckets()) {
    EXPECT_GT(b.count, 0u);
    EXPECT_LT(b.lower_s, b.upper_s);
    EXPECT_GT(b.lower_s, prev) << "ascending";
    prev = b.lower_s;
    total += b.count;
  }
  EXPECT_EQ(total, 1000u);
  h.reset();
  EXPECT_EQ(h.count(), 0u);
  EXPECT_TRUE(h.nonempty_buckets().empty());
}

}  // namespace
