// The live view's warnings (engine/cli/live_warnings.hpp): each said once
// per episode, in the end-of-run report's words, from counters as the
// session reads them while the loop runs.
#include "cli/live_warnings.hpp"

#include <gtest/gtest.h>

#include <string>

namespace vfix::cli {
namespace {

FixtureActivity::Priority starving(uint64_t ticks) {
  FixtureActivity::Priority p;
  p.text = "priority(new_fixture, on_surface)";
  p.children = {"new_fixture", "on_surface"};
  p.evaluations = ticks;
  p.chosen = {ticks, 0};
  p.chosen_inert = {0, 0};
  return p;
}

TEST(LiveWarnings, AStarvedPriorityIsSaidOnceAfterASecondOfTicksInTheReportsWords) {
  LiveWarnings w(LiveWarningOptions{});  // 1 kHz, after 1 s
  LiveReadings r;
  r.priorities.priorities.push_back(starving(500));
  EXPECT_TRUE(w.poll(0.5, r).empty()) << "half a second proves nothing yet";
  r.priorities.priorities[0] = starving(1000);
  const std::vector<std::string> said = w.poll(1.0, r);
  FixtureActivity report;
  report.priorities.push_back(starving(1000));
  ASSERT_EQ(said.size(), 1u);
  EXPECT_EQ(said[0], fixture_warnings(report)[0]);
  EXPECT_NE(said[0].find("'new_fixture' was chosen on 100 % of ticks, so 'on_surface' never"),
            std::string::npos);
  // Its figures change as the run goes on; it is not said again.
  r.priorities.priorities[0] = starving(5000);
  r.priorities.priorities[0].chosen[0] = 4990;
  EXPECT_TRUE(w.poll(5.0, r).empty());
}

TEST(LiveWarnings, AtTheEndAShortRunsStarvationIsSaidAsTheReportSaysIt) {
  LiveWarnings w(LiveWarningOptions{});
  LiveReadings r;
  r.priorities.priorities.push_back(starving(300));
  EXPECT_TRUE(w.poll(0.3, r).empty());
  EXPECT_EQ(w.poll(0.31, r, true).size(), 1u);
  EXPECT_TRUE(w.poll(0.32, r, true).empty());
}

TEST(LiveWarnings, APluginsRtCountsRisingAreItsEndOfRunLineOncePerEpisode) {
  LiveWarningOptions o;
  o.quiet_s = 5;
  LiveWarnings w(o);
  LiveReadings r;
  PluginRt p{"fixture", "my_wall", "faulty_realtime_alloc", {}};
  r.rt.push_back(p);
  EXPECT_TRUE(w.poll(0, r).empty());
  r.rt[0].counts.allocations = 3;
  r.rt[0].counts.frees = 3;
  std::vector<std::string> said = w.poll(0.25, r);
  ASSERT_EQ(said.size(), 1u);
  EXPECT_EQ(said[0],
            "plugin 'faulty_realtime_alloc' (fixture my_wall) allocated 3 times, freed 3 times on "
            "the haptic thread; fix it or pass --allow-rt-violations");
  RtAttribution a;
  a.plugins.push_back(r.rt[0]);
  EXPECT_EQ(said[0], rt_violation_lines(a, false)[0]);
  // Rising on every look: the same episode.
  for (int i = 2; i < 20; ++i) {
    r.rt[0].counts.allocations += 3;
    EXPECT_TRUE(w.poll(0.25 * i, r).empty()) << i;
  }
  // Quiet for more than 5 s, then again: a new episode.
  EXPECT_TRUE(w.poll(11, r).empty());
  r.rt[0].counts.allocations += 1;
  said = w.poll(11.25, r);
  ASSERT_EQ(said.size(), 1u);
  EXPECT_NE(said[0].find("allocated 58 times"), std::string::npos) << said[0];
}

TEST(LiveWarnings, MissesAndALinksTripsAndRejects) {
  LiveWarnings w(LiveWarningOptions{});
  LiveReadings r;
  DeviceLink l{"slave", "cartesian_slave", {}};
  r.links.push_back(l);
  r.misses = 2;
  std::vector<std::string> said = w.poll(1, r);
  ASSERT_EQ(said.size(), 1u);
  EXPECT_EQ(said[0].rfind("deadline misses: 2 so far", 0), 0u) << said[0];
  r.links[0].stats.silent_trips = 1;
  r.links[0].stats.rejected[VFIX_REJECT_CHECKSUM] = 4;
  said = w.poll(2, r);
  ASSERT_EQ(said.size(), 2u);
  EXPECT_EQ(said[0].rfind("link slave (cartesian_slave): 1 silent trips", 0), 0u) << said[0];
  EXPECT_EQ(said[1], "link slave (cartesian_slave): 4 rejected (4 bad checksum)");
  EXPECT_TRUE(w.poll(3, r).empty()) << "nothing rose";
  // Under --sim-time there are no deadlines to miss.
  LiveWarningOptions sim;
  sim.free_run = true;
  LiveWarnings w2(sim);
  LiveReadings m;
  m.misses = 5;
  EXPECT_TRUE(w2.poll(1, m).empty());
}

}  // namespace
}  // namespace vfix::cli
