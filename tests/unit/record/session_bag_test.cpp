// A session's bag (`vfix run --record`, record/session_recorder.hpp): the
// exploration topics and the trial topics in one file. Each reader reads
// its own topics out of it, exactly, closed or recovered; the recorder
// takes both kinds from two threads at once (the TSan preset runs it) and,
// under simulated time, drops neither. (rosbag reads it as any bag: the
// writer is the exploration and trial bags', with a longer table.)
#include <gtest/gtest.h>

#include <thread>

#include "record/bag_reader.hpp"
#include "record/session_recorder.hpp"
#include "record/trial_bag.hpp"
#include "record_support.hpp"
#include "study/trial_bag_series.hpp"
#include "trial_support.hpp"

namespace vfix::record::test {
namespace {

double session_t(std::size_t i) { return 0.001 * static_cast<double>(i); }

TrialLayout session_layout() {
  TrialLayout l = trial_layout();
  l.script = "/scenes/demo.vfx";
  return l;
}

// `n` of each kind, the exploration sample of tick i right after it (the
// recorder interleaves them in whatever order the two rings drain).
void write_session(const std::filesystem::path& p, std::size_t n, bool close) {
  SessionBagWriter w;
  std::string error;
  ASSERT_TRUE(w.open(p, session_layout(), &error)) << error;
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_TRUE(w.add(trial_sample_at(i, session_t(i)), &error)) << error;
    ASSERT_TRUE(w.add(sample_at(i, session_t(i)), &error)) << error;
    if (i % 50 == 49) {
      ASSERT_TRUE(w.flush(&error)) << error;
    }
  }
  if (close) {
    ASSERT_TRUE(w.close(&error)) << error;
    EXPECT_EQ(w.flushed_ticks(), n);
    EXPECT_EQ(w.flushed_exploration(), n);
  }
}

void expect_both(const std::filesystem::path& p, std::size_t n, bool indexed) {
  BagReadError error;
  const auto explore = read_bag(p, &error);
  ASSERT_TRUE(explore) << error.text();
  EXPECT_EQ(explore->indexed, indexed);
  ASSERT_EQ(explore->samples.size(), n);
  for (std::size_t i = 0; i < n; ++i) {
    const ExplorationSample want = as_read(sample_at(i, session_t(i)));
    const ExplorationSample& got = explore->samples[i];
    EXPECT_NEAR(got.t, want.t, 1e-9) << i;
    EXPECT_EQ(got.tool_position_W, want.tool_position_W) << i;
    EXPECT_EQ(got.force_W, want.force_W) << i;
    EXPECT_EQ(got.in_contact, want.in_contact) << i;
    EXPECT_EQ(got.contact_W, want.contact_W) << i;
    EXPECT_EQ(got.normal_W, want.normal_W) << i;
  }
  // The trial topics are the exploration reader's "other" messages, and
  // the other way round: a tick is 5 + 2 fixtures stamped messages.
  EXPECT_GE(explore->other_messages, 7 * n);

  const auto trial = read_trial_bag(p, &error);
  ASSERT_TRUE(trial) << error.text();
  ASSERT_EQ(trial->ticks(), n);
  EXPECT_EQ(trial->fixture_labels, (std::vector<std::string>{"surface", "curve"}));
  for (std::size_t i = 0; i < n; ++i) {
    const TrialSample s = trial_sample_at(i, session_t(i));
    EXPECT_NEAR(trial->t[i], s.t, 1e-9) << i;
    EXPECT_EQ(trial->master_p[i], s.master_p) << i;
    EXPECT_EQ(trial->master_f[i], s.master_f) << i;
    EXPECT_EQ(trial->slave_p[i], s.slave_p) << i;
    EXPECT_EQ(trial->fixture_f[0][i], s.fixture_f[0]) << i;
    EXPECT_EQ(trial->fixture_f[1][i], s.fixture_f[1]) << i;
  }
  EXPECT_GE(trial->other_messages, 2 * n);  // at least pose and wrench per sample
  EXPECT_EQ(trial->script, "/scenes/demo.vfx");
  ASSERT_FALSE(trial->modes.empty());
  EXPECT_EQ(trial->modes.front().second, "free");
  EXPECT_EQ(trial->mode_at(0.0), "free");
  if (n > 150) {
    EXPECT_EQ(trial->mode_at(session_t(150)), "guided");
  }
}

TEST(SessionBag, EachReaderReadsItsOwnTopicsExactly) {
  ScratchDir dir;
  write_session(dir / "closed.bag", 240, true);
  expect_both(dir / "closed.bag", 240, true);
}

TEST(SessionBag, TheStudysTrialSeriesReadsIt) {
  // What `vfix study analyse` reads a trial's bag with takes a session's.
  ScratchDir dir;
  write_session(dir / "s.bag", 120, true);
  study::TrialData td;
  study::read_trial_series(dir / "s.bag", &td);
  EXPECT_TRUE(td.problems.empty()) << td.problems.front();
  ASSERT_EQ(td.series.t.size(), 120u);
  ASSERT_EQ(td.series.fixtures.size(), 2u);
  EXPECT_EQ(td.series.master_p_W[7].x(), trial_sample_at(7, session_t(7)).master_p[0]);
}

TEST(SessionBag, AKilledSessionsBagIsRecoveredByBothReaders) {
  ScratchDir dir;
  write_session(dir / "open.bag", 240, false);  // 4 whole flushes: 200 of each
  expect_both(dir / "open.bag", 200, false);
}

TEST(SessionBag, WithoutAScriptTheBagHasNoScriptTopic) {
  ScratchDir dir;
  SessionBagWriter w;
  std::string error;
  ASSERT_TRUE(w.open(dir / "s.bag", trial_layout(), &error)) << error;
  ASSERT_TRUE(w.add(trial_sample_at(0, 0.0), &error)) << error;
  ASSERT_TRUE(w.close(&error)) << error;
  BagReadError re;
  const auto trial = read_trial_bag(dir / "s.bag", &re);
  ASSERT_TRUE(trial) << re.text();
  EXPECT_EQ(trial->ticks(), 1u);
  EXPECT_EQ(trial->script, "");
  EXPECT_EQ(trial->other_messages, 0u);
}

TEST(SessionRecorderThread, TwoProducersUnderSimulatedTimeDropNothing) {
  // The haptic thread pushes ticks, the exploration log's thread samples,
  // as fast as they can into small rings: with wait_when_full every one
  // of both reaches the bag, in order.
  ScratchDir dir;
  const auto p = dir / "sim.bag";
  std::string error;
  RecorderOptions o;
  // The recorder thread drains every 10 ms: 128 slots refilled a dozen
  // times is a dozen waits and some 120 ms.
  o.ring_capacity = 128;
  o.wait_when_full = true;
  auto rec = SessionRecorder::start(p, session_layout(), o, &error);
  ASSERT_TRUE(rec) << error;
  constexpr std::size_t kN = 1500;
  std::thread haptic([&] {
    for (std::size_t i = 0; i < kN; ++i) EXPECT_TRUE(rec->push(trial_sample_at(i, session_t(i))));
  });
  std::thread log([&] {
    for (std::size_t i = 0; i < kN; ++i) EXPECT_TRUE(rec->push(sample_at(i, session_t(i))));
  });
  haptic.join();
  log.join();
  ASSERT_TRUE(rec->stop(&error)) << error;
  EXPECT_EQ(rec->ticks_dropped(), 0u);
  EXPECT_EQ(rec->exploration_dropped(), 0u);
  EXPECT_GT(rec->waits(), 0u) << "2 x 1500 pushes into 128 slots without waiting";
  EXPECT_EQ(rec->ticks_written(), kN);
  EXPECT_EQ(rec->exploration_written(), kN);
  EXPECT_EQ(rec->status().written, 2 * kN);
  expect_both(p, kN, true);
}

TEST(SessionRecorderThread, WithoutWaitingAFullRingDropsAndCountsItsOwnKind) {
  ScratchDir dir;
  std::string error;
  RecorderOptions o;
  o.ring_capacity = 4;
  auto rec = SessionRecorder::start(dir / "drop.bag", session_layout(), o, &error);
  ASSERT_TRUE(rec) << error;
  // The recorder thread drains every few ms: 200 pushes in a row overrun 4 slots.
  std::size_t refused = 0;
  for (std::size_t i = 0; i < 200; ++i) refused += !rec->push(sample_at(i, session_t(i)));
  ASSERT_TRUE(rec->stop(&error)) << error;
  EXPECT_GT(refused, 0u);
  EXPECT_EQ(rec->exploration_dropped(), refused);
  EXPECT_EQ(rec->ticks_dropped(), 0u);
  EXPECT_EQ(rec->exploration_written(), 200 - refused);
  EXPECT_EQ(rec->ticks_written(), 0u);
}

}  // namespace
}  // namespace vfix::record::test
