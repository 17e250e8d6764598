// The engine's two checks (core/check.hpp): VFIX_THROW_UNLESS's message for
// bad input, VFIX_DEMAND aborting off the haptic thread with file:line,
// condition and message, and recording into the thread's latch on it.
#include <gtest/gtest.h>

#include <string>
#include <thread>

#include "core/check.hpp"
#include "loop/config.hpp"

namespace {

using vfix::InputError;
namespace check = vfix::check;

// A file name and a value as a loader would refuse them.
constexpr int kThrowLine = __LINE__ + 2;  // the line VFIX_THROW_UNLESS starts on
void load_units(const std::string& file, const std::string& units) {
  VFIX_THROW_UNLESS(units == "m" || units == "mm", file, ": field 'units': expected m or mm, got '",
                    units, "'");
}

TEST(ThrowUnless, TheMessageNamesTheFileTheFieldTheValueAndWhatWasExpected) {
  try {
    load_units("phantom.stl", "furlong");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "phantom.stl: field 'units': expected m or mm, got 'furlong'");
    // Where the engine refused it, for a bug report (not in what()).
    EXPECT_STREQ(e.file(), "tests/unit/loop/check_test.cpp");
    EXPECT_EQ(e.line(), kThrowLine);
  }
  EXPECT_NO_THROW(load_units("phantom.stl", "mm"));
}

TEST(ThrowUnless, IsAnInvalidArgumentSoEveryCommandAlreadyReportsIt) {
  // The commands catch std::exception (and the builders std::invalid_argument)
  // and print what(); an InputError reaches the user the same way.
  vfix::LoopConfig c;
  c.rate_hz = 50;
  try {
    vfix::validate(c);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "LoopConfig.rate_hz must be in [100, 20000] Hz, got 50");
    EXPECT_NE(dynamic_cast<const InputError*>(&e), nullptr);
  }
}

TEST(ThrowUnless, TheMessageIsBuiltOnlyOnFailure) {
  int built = 0;
  auto part = [&] {
    ++built;
    return std::string("x");
  };
  VFIX_THROW_UNLESS(true, part());
  EXPECT_EQ(built, 0);
  EXPECT_THROW(VFIX_THROW_UNLESS(false, part()), InputError);
  EXPECT_EQ(built, 1);
}

TEST(Demand, IsTrueAndBuildsNoMessageWhenTheConditionHolds) {
  int built = 0;
  auto part = [&] {
    ++built;
    return 1;
  };
  EXPECT_TRUE(VFIX_DEMAND(2 + 2 == 4, "never ", part()));
  EXPECT_TRUE(VFIX_DEMAND(true));
  EXPECT_EQ(built, 0);
}

using DemandDeathTest = ::testing::Test;

TEST_F(DemandDeathTest, OffTheHapticThreadItPrintsWhereAndAborts) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const unsigned count = 7, capacity = 4;
  EXPECT_DEATH((void)VFIX_DEMAND(count <= capacity, "count ", count, " > capacity ", capacity),
               "vfix: invariant failed at tests/unit/loop/check_test.cpp:[0-9]+: count <= capacity "
               "\\(count 7 > capacity 4\\)");
  // Without a message: the condition alone.
  EXPECT_DEATH((void)VFIX_DEMAND(count == 0),
               "vfix: invariant failed at tests/unit/loop/check_test.cpp:[0-9]+: count == 0");
}

TEST_F(DemandDeathTest, OnAnUnmarkedThreadToo) {
  // Only the thread HapticLoop marks records instead of aborting.
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEATH(
      {
        std::thread t([] { (void)VFIX_DEMAND(1 < 0, "from a worker"); });
        t.join();
      },
      "invariant failed at tests/unit/loop/check_test.cpp:[0-9]+: 1 < 0 \\(from a worker\\)");
}

TEST(Demand, OnAMarkedThreadItRecordsTheFirstFailureAndReturnsFalse) {
  check::Latch latch;
  bool first = true, second = true;
  int line = 0;
  std::thread haptic([&] {
    check::set_thread_latch(&latch);
    line = __LINE__ + 1;
    first = VFIX_DEMAND(0.5 > 1.0, "gain ", 0.5, " at node ", 3u, ", ", true);
    second = VFIX_DEMAND(false, "a later failure in the same tick");
    check::set_thread_latch(nullptr);
  });
  haptic.join();
  EXPECT_FALSE(first);
  EXPECT_FALSE(second);
  ASSERT_TRUE(latch.tripped());
  EXPECT_EQ(latch.failures(), 2u);
  ASSERT_NE(latch.site(), nullptr);
  EXPECT_STREQ(latch.site()->file, "tests/unit/loop/check_test.cpp");
  EXPECT_EQ(latch.site()->line, line);
  EXPECT_STREQ(latch.site()->condition, "0.5 > 1.0");
  EXPECT_EQ(latch.message(), "gain 0.5 at node 3, true");
  EXPECT_EQ(latch.text(), "invariant failed at tests/unit/loop/check_test.cpp:" +
                              std::to_string(line) + ": 0.5 > 1.0 (gain 0.5 at node 3, true)");
  latch.reset();
  EXPECT_FALSE(latch.tripped());
  EXPECT_EQ(latch.text(), "");
  // This thread is not marked: the latch is the haptic thread's only.
  EXPECT_EQ(check::thread_latch(), nullptr);
}

TEST(Demand, ALongMessageIsCutNotOverrun) {
  check::FixedText t;
  const std::string block(100, 'x');
  for (int i = 0; i < 5; ++i) t.append(block);
  EXPECT_EQ(t.view().size(), check::kMessageBytes);
  check::FixedText n;
  n.append(-12);
  n.append(' ');
  n.append(1.25);
  n.append(' ');
  n.append(static_cast<uint64_t>(18446744073709551615ull));
  n.append(' ');
  n.append(static_cast<const char*>(nullptr));
  EXPECT_EQ(n.view(), "-12 1.25 18446744073709551615 (null)");
}

}  // namespace
