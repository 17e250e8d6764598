#include "plugin/host.hpp"
#include "plugin/log_queue.hpp"

#include "support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <charconv>
#include <cstdio>
#include <thread>
#include <vector>

namespace vfix::plugin {
namespace {

using ::testing::ElementsAre;
using ::testing::Pair;

using Lines = std::vector<std::pair<int32_t, std::string>>;

Lines drain_all(LogQueue& q) {
  Lines out;
  q.drain([&](int32_t level, std::string_view text) { out.emplace_back(level, text); });
  return out;
}

TEST(LogQueue, FirstInFirstOut) {
  LogQueue q(8);
  EXPECT_TRUE(q.push(VFIX_LOG_INFO, "one"));
  EXPECT_TRUE(q.push(VFIX_LOG_WARN, std::string_view("two")));
  EXPECT_TRUE(q.push(VFIX_LOG_ERROR, nullptr));
  EXPECT_THAT(drain_all(q), ElementsAre(Pair(VFIX_LOG_INFO, "one"), Pair(VFIX_LOG_WARN, "two"),
                                        Pair(VFIX_LOG_ERROR, "(null)")));
  EXPECT_THAT(drain_all(q), ElementsAre());
}

TEST(LogQueue, CapacityIsAPowerOfTwo) {
  EXPECT_EQ(LogQueue(5).capacity(), 8u);
  EXPECT_EQ(LogQueue(0).capacity(), 2u);
  EXPECT_EQ(LogQueue(256).capacity(), 256u);
}

TEST(LogQueue, TruncatesAt255BytesOnACharacterBoundary) {
  LogQueue q(4);
  const std::string long_line(300, 'x');
  q.push(VFIX_LOG_INFO, long_line.c_str());
  // 254 bytes, then a two-byte 'é' that would end at byte 256: cut before it.
  const std::string accented = std::string(254, 'a') + "\u00e9" + "tail";
  q.push(VFIX_LOG_INFO, accented);
  const Lines lines = drain_all(q);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].second, std::string(255, 'x'));
  EXPECT_EQ(lines[1].second, std::string(254, 'a'));
}

TEST(LogQueue, ReadsNoFurtherThanTheLimit) {
  // An unterminated buffer: strnlen must stop at 256 bytes.
  std::vector<char> buffer(256, 'y');
  LogQueue q(2);
  q.push(VFIX_LOG_INFO, buffer.data());
  const Lines lines = drain_all(q);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].second.size(), LogQueue::kMaxText);
}

TEST(LogQueue, DropsAndCountsWhenFull) {
  LogQueue q(4);
  int accepted = 0;
  for (int i = 0; i < 6; ++i) accepted += q.push(VFIX_LOG_INFO, std::to_string(i)) ? 1 : 0;
  EXPECT_EQ(accepted, 4);
  EXPECT_EQ(q.dropped(), 2u);
  EXPECT_THAT(drain_all(q),
              ElementsAre(Pair(VFIX_LOG_INFO, "0"), Pair(VFIX_LOG_INFO, "1"),
                          Pair(VFIX_LOG_INFO, "2"), Pair(VFIX_LOG_INFO, "3"),
                          Pair(VFIX_LOG_WARN, "2 log lines dropped: the log queue was full")));
  EXPECT_THAT(drain_all(q), ElementsAre());  // reported once
  EXPECT_TRUE(q.push(VFIX_LOG_INFO, "again"));
  EXPECT_THAT(drain_all(q), ElementsAre(Pair(VFIX_LOG_INFO, "again")));
}

TEST(LogQueue, DrainReturnsTheCountAndWrapsAround) {
  LogQueue q(4);
  for (int round = 0; round < 5; ++round) {
    for (int i = 0; i < 3; ++i) ASSERT_TRUE(q.push(VFIX_LOG_DEBUG, "m"));
    EXPECT_EQ(q.drain([](int32_t, std::string_view) {}), 3u);
  }
  EXPECT_EQ(q.dropped(), 0u);
}

TEST(LogQueue, PushDoesNotAllocate) {
  LogQueue q(64);
  const std::string line(200, 'z');
  test::AllocationCounter counter;
  for (int i = 0; i < 100; ++i) q.push(VFIX_LOG_INFO, line.c_str());  // full after 64: dropped
  EXPECT_EQ(counter.count(), 0);
}

TEST(Host, CStructAndClock) {
  Host host(16);
  const vfix_host* h = host.c_host();
  EXPECT_EQ(h->struct_size, sizeof(vfix_host));
  EXPECT_EQ(h->abi_version, VFIX_ABI_VERSION);
  h->log(h, VFIX_LOG_WARN, "from a plugin");
  h->log(h, 42, "level clamped");
  h->log(h, -3, "low level clamped");
  Lines lines;
  EXPECT_EQ(host.drain([&](int32_t l, std::string_view t) { lines.emplace_back(l, t); }), 3u);
  EXPECT_THAT(lines, ElementsAre(Pair(VFIX_LOG_WARN, "from a plugin"),
                                 Pair(VFIX_LOG_ERROR, "level clamped"),
                                 Pair(VFIX_LOG_DEBUG, "low level clamped")));
  const double t0 = h->now(h);
  std::this_thread::sleep_for(std::chrono::milliseconds(2));
  const double t1 = h->now(h);
  EXPECT_GE(t0, 0.0);
  EXPECT_GT(t1, t0);
  EXPECT_GE(t1 - t0, 0.002);
}

// Several plugin threads log through the C callback while the main thread
// drains: nothing is lost but what is counted as dropped, nothing is torn,
// and each producer's lines arrive in the order it wrote them.
TEST(LogQueueStress, ManyProducersOneDrainer) {
  constexpr int kProducers = 4;
  constexpr int kLinesEach = 20000;
  Host host(256);
  const vfix_host* h = host.c_host();
  std::atomic<int> running{kProducers};
  std::vector<std::thread> producers;
  for (int p = 0; p < kProducers; ++p) {
    producers.emplace_back([h, p, &running] {
      char line[64];
      for (int i = 0; i < kLinesEach; ++i) {
        std::snprintf(line, sizeof line, "producer %d line %d", p, i);
        h->log(h, VFIX_LOG_INFO, line);
      }
      running.fetch_sub(1, std::memory_order_release);
    });
  }

  std::vector<int> last(kProducers, -1);
  long received = 0;
  long torn = 0;
  long out_of_order = 0;
  auto sink = [&](int32_t level, std::string_view text) {
    if (level == VFIX_LOG_WARN) return;  // the dropped-lines report
    int p = -1;
    int i = -1;
    if (std::sscanf(std::string(text).c_str(), "producer %d line %d", &p, &i) != 2 || p < 0 ||
        p >= kProducers || std::string(text) != "producer " + std::to_string(p) + " line " +
                                                    std::to_string(i)) {
      ++torn;
      return;
    }
    if (i <= last[static_cast<std::size_t>(p)]) ++out_of_order;
    last[static_cast<std::size_t>(p)] = i;
    ++received;
  };
  while (running.load(std::memory_order_acquire) > 0) host.drain(sink);
  for (auto& t : producers) t.join();
  host.drain(sink);

  EXPECT_EQ(torn, 0);
  EXPECT_EQ(out_of_order, 0);
  EXPECT_EQ(received + static_cast<long>(host.log_queue().dropped()),
            static_cast<long>(kProducers) * kLinesEach);
  EXPECT_GT(received, 0);
}

}  // namespace
}  // namespace vfix::plugin
