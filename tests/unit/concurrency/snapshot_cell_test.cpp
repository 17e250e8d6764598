#include "core/snapshot.hpp"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <thread>

#include "sanitizer_build.hpp"

namespace {

using vfix::SnapshotCell;

// Counts live instances, so reclamation is checked exactly.
struct Tracked {
  static inline std::atomic<int> live{0};
  explicit Tracked(int v) : value(v) { ++live; }
  ~Tracked() { --live; }
  Tracked(const Tracked&) = delete;
  Tracked& operator=(const Tracked&) = delete;
  int value;
};

std::unique_ptr<const Tracked> make(int v) { return std::make_unique<const Tracked>(v); }

// acquire() is null only after its invariant failed on a haptic thread (a
// reader without a slot); these readers have theirs.
template <class Reader>
auto* pinned(Reader& r) {
  auto* p = r.acquire();
  if (p == nullptr) std::abort();
  return p;
}

TEST(SnapshotCell, ReaderSeesInitialThenPublished) {
  {
    SnapshotCell<Tracked> cell(make(1));
    auto r = cell.reader();
    EXPECT_EQ(pinned(r)->value, 1);
    r.release();
    cell.publish(make(2));
    EXPECT_EQ(pinned(r)->value, 2);
    r.release();
    EXPECT_EQ(cell.retired_count(), 0u) << "nothing held: publish reclaimed the old one";
    EXPECT_EQ(Tracked::live.load(), 1);
  }
  EXPECT_EQ(Tracked::live.load(), 0) << "the destructor frees the current snapshot";
}

TEST(SnapshotCell, HeldSnapshotSurvivesSeveralPublishes) {
  {
    SnapshotCell<Tracked> cell(make(10));
    auto r = cell.reader();
    const Tracked* held = pinned(r);
    cell.publish(make(11));
    cell.publish(make(12));
    cell.publish(make(13));
    EXPECT_EQ(held->value, 10) << "still valid while acquired";
    EXPECT_EQ(cell.retired_count(), 1u) << "11 and 12 were never held: freed; 10 is held";
    EXPECT_EQ(Tracked::live.load(), 2);
    EXPECT_EQ(cell.reclaim(), 0u) << "still held";
    r.release();
    EXPECT_EQ(cell.reclaim(), 1u);
    EXPECT_EQ(cell.retired_count(), 0u);
    EXPECT_EQ(Tracked::live.load(), 1);
  }
  EXPECT_EQ(Tracked::live.load(), 0);
}

TEST(SnapshotCell, AcquiringAgainDropsThePreviousSnapshot) {
  SnapshotCell<Tracked> cell(make(1));
  auto r = cell.reader();
  r.acquire();
  cell.publish(make(2));
  EXPECT_EQ(cell.retired_count(), 1u);
  EXPECT_EQ(pinned(r)->value, 2);
  EXPECT_EQ(cell.reclaim(), 1u) << "a reader holds one snapshot at a time";
  r.release();
}

TEST(SnapshotCell, GuardReleasesAtScopeEnd) {
  SnapshotCell<Tracked> cell(make(1));
  auto r = cell.reader();
  {
    auto g = r.guard();
    EXPECT_EQ(g->value, 1);
    EXPECT_EQ((*g).value, 1);
    cell.publish(make(2));
    EXPECT_EQ(cell.retired_count(), 1u);
  }
  EXPECT_EQ(cell.reclaim(), 1u);
}

TEST(SnapshotCell, ReaderSlotsAreLimitedAndReusable) {
  SnapshotCell<Tracked> cell(make(1), 2);
  EXPECT_EQ(cell.max_readers(), 2u);
  auto a = cell.reader();
  {
    auto b = cell.reader();
    EXPECT_THROW(cell.reader(), std::length_error);
  }
  auto c = cell.reader();  // b's slot came back
  EXPECT_TRUE(c.valid());
  auto moved = std::move(a);
  EXPECT_FALSE(a.valid());  // NOLINT(bugprone-use-after-move): checking the moved-from state
  EXPECT_EQ(pinned(moved)->value, 1);
  moved.release();
}

TEST(SnapshotCell, RejectsNullSnapshotsAndZeroReaders) {
  EXPECT_THROW(SnapshotCell<Tracked>(nullptr), std::invalid_argument);
  EXPECT_THROW(SnapshotCell<Tracked>(make(1), 0), std::invalid_argument);
  SnapshotCell<Tracked> cell(make(1));
  EXPECT_THROW(cell.publish(nullptr), std::invalid_argument);
  EXPECT_EQ(cell.writer_current()->value, 1);
}

// Using a reader that holds no slot (moved from) is the engine's bug: off
// the haptic thread it aborts and says where (core/check.hpp), in Release
// too; it was an assert, so a Release build dereferenced null.
TEST(SnapshotCellDeathTest, AnUnregisteredReaderAbortsWithTheCheck) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  SnapshotCell<Tracked> cell(make(1));
  auto a = cell.reader();
  auto b = std::move(a);
  EXPECT_DEATH((void)a.acquire(),  // NOLINT(bugprone-use-after-move): the bug under test
               "invariant failed at engine/core/snapshot.hpp:[0-9]+: slot_ != nullptr \\(acquire\\(\\)");
  EXPECT_DEATH(a.release(), "invariant failed at engine/core/snapshot.hpp:[0-9]+: slot_ != nullptr "
                            "\\(release\\(\\)");
  EXPECT_EQ(pinned(b)->value, 1);
  b.release();
}

// A snapshot whose contents verify themselves: a freed, reused or torn one
// fails the checksum (and under ASan a use-after-free aborts outright).
struct Model {
  static constexpr int kWords = 30;
  uint64_t seq = 0;
  std::array<uint64_t, kWords> words{};
  uint64_t checksum = 0;

  explicit Model(uint64_t s) : seq(s) {
    uint64_t x = s * 0x9e3779b97f4a7c15ull + 1;
    uint64_t sum = s;
    for (auto& w : words) {
      x ^= x << 13;
      x ^= x >> 7;
      x ^= x << 17;
      w = x;
      sum = sum * 31 + w;
    }
    checksum = sum;
  }
  bool intact() const {
    uint64_t sum = seq;
    for (uint64_t w : words) sum = sum * 31 + w;
    return sum == checksum;
  }
  // Mark freed memory so a late reader would see garbage even without ASan.
  ~Model() { checksum = ~checksum; }
};

TEST(SnapshotCell, StressWriterAndTwoReaders) {
  const uint64_t publishes = vfix::test::scaled(200'000);
  SnapshotCell<Model> cell(std::make_unique<const Model>(0), 2);
  std::array<SnapshotCell<Model>::Reader, 2> readers{cell.reader(), cell.reader()};
  std::atomic<bool> done{false};
  std::atomic<uint64_t> published{0};
  std::atomic<int> started{0};
  std::array<uint64_t, 2> bad{}, went_back{}, acquires{}, held_across{};

  auto read_loop = [&](int id) {
    auto& r = readers[static_cast<std::size_t>(id)];
    uint64_t last_seq = 0;
    uint64_t n = 0;
    ++started;
    // do-while: at least one acquire even if the writer is already done.
    do {
      const Model* m = pinned(r);
      if (!m->intact()) ++bad[static_cast<std::size_t>(id)];
      if (m->seq < last_seq) ++went_back[static_cast<std::size_t>(id)];
      last_seq = m->seq;
      if (++n % 64 == 0) {
        // Hold across the writer's next publishes, then check again.
        const uint64_t seen = m->seq;
        for (int spin = 0; spin < 100'000 && published.load() < seen + 3; ++spin) {
        }
        if (!m->intact() || m->seq != seen) ++bad[static_cast<std::size_t>(id)];
        ++held_across[static_cast<std::size_t>(id)];
      }
      r.release();
    } while (!done.load(std::memory_order_relaxed));
    acquires[static_cast<std::size_t>(id)] = n;
  };
  std::thread t0(read_loop, 0), t1(read_loop, 1);

  // Publish only once both readers run, so that they overlap the writer.
  while (started.load() < 2) std::this_thread::yield();
  std::size_t max_retired = 0;
  for (uint64_t s = 1; s <= publishes; ++s) {
    cell.publish(std::make_unique<const Model>(s));
    published.store(s);
    if (cell.retired_count() > max_retired) max_retired = cell.retired_count();
  }
  done = true;
  t0.join();
  t1.join();

  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(bad[static_cast<std::size_t>(i)], 0u) << "reader " << i << " saw a broken snapshot";
    EXPECT_EQ(went_back[static_cast<std::size_t>(i)], 0u) << "reader " << i << " went back in time";
    EXPECT_GT(acquires[static_cast<std::size_t>(i)], 0u);
  }
  if (readers[0].fallbacks() + readers[1].fallbacks() == 0) {
    EXPECT_LE(max_retired, 2u) << "at most one retired snapshot survives per reader";
  }
  cell.reclaim();
  EXPECT_EQ(cell.retired_count(), 0u) << "readers idle: everything reclaimable";
  EXPECT_EQ(cell.writer_current()->seq, publishes);
}

}  // namespace
