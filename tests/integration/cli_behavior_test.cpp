// `vfix run --behavior/--switch`: every bundled mode runs from the command
// line on the simulated devices, switches happen from the main thread, and
// mistakes are usage errors that say what was expected.
#include <gtest/gtest.h>

#include <string>

#include "run_vfix.hpp"

namespace {

using vfix::test::json_number;
using vfix::test::Result;
using vfix::test::run;

const std::string kAssets = VFIX_ASSETS;

// The default scene's models and devices: the a-priori phantom for the
// fixtures and behaviours, the deformed one under the slave.
std::string scene() {
  return "run --no-rt --json --model surface=" + kAssets +
         "/phantom.stl,units=mm --model tissue=" + kAssets +
         "/phantom-deformed.ply,units=mm --fixture surface_following"
         " --set sim_slave.environment=tissue --set 'sim_slave.initial_position=(30,30,16)mm'"
         " --set sim_master.trajectory=line --set 'sim_master.point_a=(20,30,13)mm'"
         " --set 'sim_master.point_b=(40,30,13)mm' ";
}

class EachMode : public ::testing::TestWithParam<const char*> {};

TEST_P(EachMode, RunsFromTheCommandLine) {
  const std::string mode = GetParam();
  const Result r = run(scene() + "--seconds 1 --behavior " + mode);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\"final\": \"" + mode + "\""), std::string::npos) << r.out;
  EXPECT_EQ(json_number(r.out, "entered"), 1) << r.out;
  EXPECT_EQ(json_number(r.out, "outputs_refused"), 0) << r.out;
  EXPECT_GT(json_number(r.out, "ticks"), 500) << r.out;
}

INSTANTIATE_TEST_SUITE_P(Bundled, EachMode,
                         ::testing::Values("position_following", "model_mediated", "force_bias",
                                           "palpation_overlay", "autonomous_scan"));

TEST(VfixModes, SwitchesAtTheTimesGiven) {
  const Result r = run(scene() +
                       "--seconds 1.5 --behavior model_mediated --behavior position_following "
                       "--switch 0.5=position_following --ramp 0.2");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(json_number(r.out, "entered"), 2) << r.out;
  EXPECT_NE(r.out.find("\"final\": \"position_following\""), std::string::npos) << r.out;
  // The first mode's ramp in from zero and the switch's: 2 x 0.2 s, at most
  // 400 ticks (fewer when a loaded machine made the loop skip deadlines).
  EXPECT_GT(json_number(r.out, "ramp_ticks"), 100) << r.out;
  EXPECT_LE(json_number(r.out, "ramp_ticks"), 400) << r.out;
}

TEST(VfixModes, MistakesAreUsageErrors) {
  Result r = run("run --seconds 0.1 --behavior model_mediatd");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("no behavior plugin named 'model_mediatd' (did you mean "
                       "'model_mediated'?)"),
            std::string::npos)
      << r.out;
  r = run("run --seconds 0.1 --behavior position_following --switch 1=force_bias");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("'force_bias' is not one of this run's --behavior modes"),
            std::string::npos)
      << r.out;
  r = run("run --seconds 0.1 --behavior position_following --switch soon=position_following");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("'soon' is not a time in seconds"), std::string::npos) << r.out;
  r = run("run --seconds 0.1 --slave none --behavior autonomous_scan");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("behavior 'autonomous_scan' needs a slave"), std::string::npos) << r.out;
  r = run("run --seconds 0.1 --behavior force_bias --behavior force_bias");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("given twice"), std::string::npos) << r.out;
  r = run("run --seconds 0.1 --behavior model_mediated --set model_mediated.surface=nope");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("model_mediated.surface: the scene has no surface model named 'nope'"),
            std::string::npos)
      << r.out;
}

// The plugin guide's behaviour example, built from docs/examples/press_down.
TEST(VfixModes, TheGuidesExampleRuns) {
  const Result r = run(std::string("run --no-rt --json --seconds 0.8 --plugins ") +
                       VFIX_GUIDE_PLUGIN_DIR + " --behavior press_down --set press_down.push=0.4N");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(json_number(r.out, "entered"), 1) << r.out;
  // The hand at rest and no fixtures: the force is the push, once ramped in.
  EXPECT_NEAR(json_number(r.out, "master_force_max_N"), 0.4, 1e-9) << r.out;
}

}  // namespace
