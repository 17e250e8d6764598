#include "core/spsc_ring.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <thread>

#include "sanitizer_build.hpp"

namespace {

using vfix::SpscRing;

TEST(SpscRing, CapacityRoundsUpToPowerOfTwo) {
  EXPECT_EQ(SpscRing<int>(1).capacity(), 1u);
  EXPECT_EQ(SpscRing<int>(2).capacity(), 2u);
  EXPECT_EQ(SpscRing<int>(5).capacity(), 8u);
  EXPECT_EQ(SpscRing<int>(1024).capacity(), 1024u);
  EXPECT_EQ(SpscRing<int>(1025).capacity(), 2048u);
  EXPECT_THROW(SpscRing<int>(0), std::invalid_argument);
}

TEST(SpscRing, EmptyAndFull) {
  SpscRing<int> ring(4);
  int out = -1;
  EXPECT_FALSE(ring.try_pop(out));
  EXPECT_EQ(out, -1) << "a failed pop leaves the output untouched";
  EXPECT_EQ(ring.size_approx(), 0u);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(ring.try_push(i));
  EXPECT_EQ(ring.size_approx(), 4u);
  EXPECT_FALSE(ring.try_push(99)) << "full at capacity";
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(ring.try_pop(out));
    EXPECT_EQ(out, i);
  }
  EXPECT_FALSE(ring.try_pop(out));
  EXPECT_EQ(ring.size_approx(), 0u);
}

TEST(SpscRing, WrapsAroundInOrder) {
  SpscRing<uint64_t> ring(4);
  uint64_t next_in = 0, next_out = 0;
  // 3 in, 2 out per round: the indices pass the end of the array many times
  // and the fill level walks up to full and is drained again.
  for (int round = 0; round < 1000; ++round) {
    for (int i = 0; i < 3; ++i)
      if (ring.try_push(next_in)) ++next_in;
    for (int i = 0; i < 2; ++i) {
      uint64_t v = 0;
      if (ring.try_pop(v)) {
        ASSERT_EQ(v, next_out);
        ++next_out;
      }
    }
    ASSERT_LE(ring.size_approx(), ring.capacity());
    ASSERT_EQ(ring.size_approx(), next_in - next_out);
  }
  uint64_t v = 0;
  while (ring.try_pop(v)) ASSERT_EQ(v, next_out++);
  EXPECT_EQ(next_in, next_out);
  EXPECT_GT(next_in, 1000u);
}

struct Item {
  uint64_t seq;
  uint64_t check;  // derived from seq: a torn or stale slot shows up here
};
constexpr uint64_t kMix = 0x9e3779b97f4a7c15ull;

TEST(SpscRing, TwoThreadStressKeepsOrderAndCompleteness) {
  const uint64_t n = vfix::test::scaled(4'000'000);
  // Small, so that the producer keeps hitting full and the consumer empty.
  SpscRing<Item> ring(256);
  std::thread producer([&] {
    for (uint64_t i = 0; i < n;) {
      if (ring.try_push(Item{i, i * kMix})) ++i;
      else std::this_thread::yield();
    }
  });
  uint64_t expected = 0;
  uint64_t bad = 0;
  while (expected < n) {
    Item it{};
    if (!ring.try_pop(it)) {
      std::this_thread::yield();
      continue;
    }
    if (it.seq != expected || it.check != it.seq * kMix) ++bad;
    expected = it.seq + 1;
  }
  producer.join();
  Item extra{};
  EXPECT_FALSE(ring.try_pop(extra)) << "nothing beyond what was pushed";
  EXPECT_EQ(bad, 0u);
  EXPECT_EQ(expected, n);
}

}  // namespace
