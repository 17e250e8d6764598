// sdk::Params::vector under a writer that never pauses: every read gives
// the three components of one set(), and the torn-read counter (what the
// reader would count if it ever found no stable copy) stays at zero. The
// TSan preset runs it (label concurrency).
#include <vfix/sdk.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

namespace {

constexpr auto kParams = vfix::sdk::schema(
    vfix::sdk::vec3("offset", "m", 0, 0, 0, -1e9, 1e9, "A runtime vector."));

TEST(SdkParams, AVectorIsNeverTornWhileTheWriterRunsFlatOut) {
  vfix_param_value init{};
  vfix::sdk::Params params(kParams.data(), 1, &init);
  std::atomic<bool> stop{false};
  std::atomic<uint64_t> reads{0}, torn{0};
  auto reader = [&] {
    uint64_t bad = 0;
    while (!stop.load(std::memory_order_relaxed)) {
      const vfix::Vec3 v = params.vector(0);
      // set() writes (k, -k, 2k): components of two sets never match so.
      if (v.y() != -v.x() || v.z() != 2 * v.x()) ++bad;
      reads.fetch_add(1, std::memory_order_relaxed);
    }
    torn += bad;
  };
  std::thread r1(reader), r2(reader);
  char error[128];
  // At least 20000 sets, and on until both readers have read a lot
  // meanwhile (they may start late on a loaded machine).
  int k = 0;
  for (k = 1; k <= 20000 || (reads.load(std::memory_order_relaxed) < 200000 && k < 20000000); ++k) {
    vfix_param_value v{};
    v.vec[0] = k;
    v.vec[1] = -k;
    v.vec[2] = 2.0 * k;
    if (!params.set(0, v, error, sizeof error)) {
      ADD_FAILURE() << error;
      break;
    }
  }
  stop = true;
  r1.join();
  r2.join();
  EXPECT_GE(reads.load(), 200000u) << "the readers never overlapped the writer";
  EXPECT_EQ(torn.load(), 0u);
  EXPECT_EQ(params.torn_reads(), 0u);
  const double last = k - 1;
  EXPECT_EQ(params.vector(0), vfix::Vec3(last, -last, 2 * last));
}

TEST(SdkParams, ASetIsSeenWholeByTheNextRead) {
  vfix_param_value init{};
  vfix::sdk::Params params(kParams.data(), 1, &init);
  vfix_param_value v{};
  v.vec[0] = 1;
  v.vec[1] = 2;
  v.vec[2] = 3;
  char error[128];
  ASSERT_TRUE(params.set(0, v, error, sizeof error)) << error;
  EXPECT_EQ(params.vector(0), vfix::Vec3(1, 2, 3));
  v.vec[1] = 2e9;  // out of range: refused, the value unchanged
  EXPECT_FALSE(params.set(0, v, error, sizeof error));
  EXPECT_EQ(params.vector(0), vfix::Vec3(1, 2, 3));
  EXPECT_EQ(params.torn_reads(), 0u);
}

}  // namespace
