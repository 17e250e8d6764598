// The run report's per-fixture activity (issue 21): each fixture's engaged
// ticks and force, each priority's choices, summed over scene generations,
// and the warnings about a priority child that starves the ones after it.
#include "cli/scene_report.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>

namespace vfix::cli {
namespace {

FixtureActivity starving(uint64_t ticks, uint64_t inert) {
  FixtureActivity a;
  a.ticks = ticks;
  FixtureStats s;
  s.active_ticks = ticks;
  s.chosen_ticks = ticks;
  s.inert_ticks = inert;
  a.fixtures.push_back({"new_fixture", s});
  a.fixtures.push_back({"on_surface", FixtureStats{}});
  FixtureActivity::Priority p;
  p.text = "priority(new_fixture, on_surface)";
  p.children = {"new_fixture", "on_surface"};
  p.evaluations = ticks;
  p.chosen = {ticks, 0};
  p.chosen_inert = {inert, 0};
  a.priorities.push_back(p);
  return a;
}

TEST(FixtureReport, APriorityChildChosenOnEveryTickStarvesTheNextAndIsNamed) {
  const auto w = fixture_warnings(starving(1000, 0));
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0],
            "priority(new_fixture, on_surface): 'new_fixture' was chosen on 100 % of ticks, so "
            "'on_surface' never rendered. Is 'new_fixture' returning an element outside its "
            "region? A fixture that does not apply returns no element.");
}

TEST(FixtureReport, InertElementsThatWinAPriorityAreTheExactFailure) {
  const auto w = fixture_warnings(starving(1000, 1000));
  ASSERT_EQ(w.size(), 2u);
  EXPECT_NE(w[1].find("'new_fixture' was chosen with inert elements (every gain and bias zero) "
                      "on 1000 ticks (100 %)"),
            std::string::npos)
      << w[1];
  EXPECT_NE(w[1].find("kept 'on_surface' from rendering"), std::string::npos) << w[1];
}

TEST(FixtureReport, ShareNearlyEveryTickAndSharedPrioritiesAreQuiet) {
  // 99.5 % with the later child never chosen: still starving.
  FixtureActivity a = starving(1000, 0);
  a.priorities[0].chosen = {995, 0};
  ASSERT_EQ(fixture_warnings(a).size(), 1u);
  EXPECT_NE(fixture_warnings(a)[0].find("chosen on 99.5 % of ticks"), std::string::npos);
  // The demo's kind: both children take turns. Nothing to say.
  a.priorities[0].chosen = {476, 524};
  EXPECT_TRUE(fixture_warnings(a).empty());
  // Always the first, but the second did render at times: not starved.
  a.priorities[0].chosen = {999, 1};
  EXPECT_TRUE(fixture_warnings(a).empty());
  // The last child may be chosen always: it starves nobody.
  a.priorities[0].chosen = {0, 1000};
  EXPECT_TRUE(fixture_warnings(a).empty());
  // Never evaluated (a mode that does not render it): nothing.
  a.priorities[0].evaluations = 0;
  a.priorities[0].chosen = {0, 0};
  EXPECT_TRUE(fixture_warnings(a).empty());
}

TEST(FixtureReport, GenerationsAddUpByNameAndText) {
  FixtureActivity total;
  accumulate(total, starving(600, 0));
  FixtureActivity next = starving(400, 0);
  next.fixtures[0].stats.force_sum = 8;
  next.fixtures[0].stats.force_max = 0.25;
  next.priorities[0].chosen = {300, 100};
  FixtureActivity::Fixture extra{"on_path", FixtureStats{}};
  extra.stats.active_ticks = 7;
  next.fixtures.push_back(extra);
  accumulate(total, next);
  EXPECT_EQ(total.ticks, 1000u);
  ASSERT_EQ(total.fixtures.size(), 3u);
  EXPECT_EQ(total.fixtures[0].stats.active_ticks, 1000u);
  EXPECT_EQ(total.fixtures[0].stats.force_max, 0.25);
  EXPECT_EQ(total.fixtures[2].name, "on_path");
  ASSERT_EQ(total.priorities.size(), 1u);
  EXPECT_EQ(total.priorities[0].evaluations, 1000u);
  EXPECT_EQ(total.priorities[0].chosen[0], 900u);
  EXPECT_EQ(total.priorities[0].chosen[1], 100u);
  EXPECT_TRUE(fixture_warnings(total).empty()) << "on_surface rendered in the second generation";
}

TEST(FixtureReport, TextAndJsonCarryTheActivityAndTheWarnings) {
  FixtureActivity a = starving(1000, 1000);
  a.fixtures[0].stats.force_sum = 0;
  SceneStats s;
  s.ticks = 1000;
  const std::string text = format_scene_text(s, 5.0, {}, nullptr, &a);
  EXPECT_NE(text.find("    new_fixture  engaged 1000 of 1000 ticks (100 %), rendered 1000, force "
                      "mean 0.000 N, max 0.000 N, inert 1000 ticks\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("  priority(new_fixture, on_surface)\n                   chose new_fixture "
                      "100 %, on_surface 0 %, none 0 % of 1000 ticks\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("  warning: priority(new_fixture, on_surface): 'new_fixture' was chosen"),
            std::string::npos)
      << text;
  JsonWriter w;
  write_scene_json(w, s, 5.0, {}, nullptr, &a);
  const auto j = nlohmann::json::parse(w.str());
  ASSERT_EQ(j["fixtures"].size(), 2u);
  EXPECT_EQ(j["fixtures"][0]["name"], "new_fixture");
  EXPECT_EQ(j["fixtures"][0]["engaged_ticks"], 1000);
  EXPECT_EQ(j["fixtures"][0]["inert_ticks"], 1000);
  EXPECT_EQ(j["priorities"][0]["children"][1]["chosen_ticks"], 0);
  ASSERT_EQ(j["warnings"].size(), 2u);
  // Without activity the report is as before.
  EXPECT_EQ(format_scene_text(s, 5.0, {}, nullptr).find("fixtures "), std::string::npos);
}

TEST(FixtureReport, PercentagesNeverRoundToAllOrNothing) {
  EXPECT_EQ(percent_text(0, 10), "0 %");
  EXPECT_EQ(percent_text(10, 10), "100 %");
  EXPECT_EQ(percent_text(9999, 10000), "99.99 %");
  EXPECT_EQ(percent_text(1, 100000), "0.01 %");
  EXPECT_EQ(percent_text(476, 1000), "47.6 %");
  EXPECT_EQ(percent_text(3, 0), "0 %");
}

}  // namespace
}  // namespace vfix::cli
