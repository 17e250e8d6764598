// A device's scene check ("vfix.device-check/1", <vfix/device_check.h>)
// as the compiler uses it: asked for each device and stand-in with the
// button bits its rules wait for, a refusal is an error at each rule it
// refuses (or at the device when no one rule is), with the plugin's reason
// under it; a device without the table, or one that accepts, passes.
#include <gtest/gtest.h>

#include <string>

#include "dsl/compile.hpp"
#include "support.hpp"

namespace vfix::dsl {
namespace {

// The bundled plugins and the test devices with a scene check.
const plugin::Registry& registry() {
  static const plugin::Registry* r = [] {
    auto* reg = new plugin::Registry;
    reg->scan_directory(VFIX_BUILD_PLUGIN_DIR);
    reg->scan_directory(std::string(VFIX_TEST_PLUGIN_DIR) + "/check");
    return reg;
  }();
  return *r;
}

CompileResult compile(const std::string& device, const std::string& rules,
                      const std::string& extra = {}) {
  const std::string text = device + "\n" + extra +
                           "mode a = position_following()\n"
                           "mode b = position_following()\n"
                           "start a\n" +
                           rules;
  CompileOptions options;
  options.check_files = false;
  return compile_text(text, test::source_dir() / "scripts" / "check.vfx", registry(), options);
}

std::vector<const Diagnostic*> errors(const CompileResult& r) {
  std::vector<const Diagnostic*> out;
  for (const Diagnostic& d : r.diagnostics)
    if (d.severity == Severity::kError) out.push_back(&d);
  return out;
}

TEST(DeviceCheck, ARefusedPedalIsAnErrorAtItsRuleWithThePluginsReason) {
  const CompileResult r = compile("device master = check_pedals()",
                                  "on timer(1 s) -> b\n"
                                  "on pedal(\"coag\") -> b\n");
  ASSERT_FALSE(r.ok());
  const auto e = errors(r);
  ASSERT_EQ(e.size(), 1u) << r.render();
  EXPECT_EQ(e[0]->line, 6u) << r.render();
  EXPECT_EQ(e[0]->column, 4u) << r.render();
  EXPECT_EQ(e[0]->summary, "device master (check_pedals) refuses pedal(\"coag\")");
  EXPECT_EQ(e[0]->detail,
            "pedal(\"coag\") on check_pedals: pedal_source \"none\" carries no coag; add "
            "pedal_source: \"wire\"");
  EXPECT_NE(r.render().find("check.vfx:6:4: error: device master (check_pedals) refuses"),
            std::string::npos)
      << r.render();
}

TEST(DeviceCheck, EveryRefusedRuleIsReportedAndButtonNamesTheSameBit) {
  const CompileResult r = compile("device master = check_pedals()",
                                  "on pedal(\"coag\") -> b\n"
                                  "on pedal(\"clutch\") -> a\n"
                                  "on button(master, 1) in b -> a\n");
  const auto e = errors(r);
  ASSERT_EQ(e.size(), 2u) << r.render();
  EXPECT_EQ(e[0]->line, 5u);
  EXPECT_EQ(e[1]->line, 7u);
  EXPECT_EQ(e[1]->summary, "device master (check_pedals) refuses button(master, 1)");
}

TEST(DeviceCheck, TheValuesThatMakeItWorkPass) {
  const CompileResult r = compile("device master = check_pedals(pedal_source: \"wire\")",
                                  "on pedal(\"coag\") -> b\n");
  EXPECT_TRUE(r.ok()) << r.render();
}

TEST(DeviceCheck, ACombinationNoOneRuleIsRefusedForIsAnErrorAtTheDevice) {
  const CompileResult r = compile("device master = check_pedals()",
                                  "on pedal(\"camera\") -> b\n"
                                  "on pedal(\"bicoag\") -> a\n");
  const auto e = errors(r);
  ASSERT_EQ(e.size(), 1u) << r.render();
  EXPECT_EQ(e[0]->line, 1u);
  EXPECT_EQ(e[0]->column, 17u);
  EXPECT_EQ(e[0]->summary, "device master (check_pedals) refuses this scene");
  EXPECT_EQ(e[0]->detail, "check_pedals cannot see camera and bicoag in one scene");
}

TEST(DeviceCheck, ValuesRefusedWithoutAnyRuleAreAnErrorAtTheDevice) {
  const CompileResult r = compile("device master = check_pedals(refuse_values: true)", "");
  const auto e = errors(r);
  ASSERT_EQ(e.size(), 1u) << r.render();
  EXPECT_EQ(e[0]->line, 1u);
  EXPECT_NE(e[0]->detail.find("refuse_values: true"), std::string::npos);
}

TEST(DeviceCheck, AnOverLongReasonIsCutToTheHostsBuffer) {
  const CompileResult r = compile("device master = check_pedals(long_reason: true)",
                                  "on pedal(\"coag\") -> b\n");
  const auto e = errors(r);
  ASSERT_EQ(e.size(), 1u) << r.render();
  EXPECT_EQ(e[0]->detail.rfind("coag: xxx", 0), 0u);
  EXPECT_EQ(e[0]->detail.size(), 1023u);
  EXPECT_EQ(e[0]->detail.find("END"), std::string::npos);
}

TEST(DeviceCheck, ATableThatAcceptsAndADeviceWithoutOnePass) {
  const std::string rules = "on pedal(\"coag\") -> b\non pedal(\"gripper\") -> a\n";
  EXPECT_TRUE(compile("device master = check_accepts()", rules).ok());
  const CompileResult sim = compile("device master = sim_master()", rules);
  EXPECT_TRUE(sim.ok()) << sim.render();
}

TEST(DeviceCheck, AStandInIsAskedToo) {
  const CompileResult r = compile("device master = check_accepts()", "on pedal(\"coag\") -> b\n",
                                  "simulate master = check_pedals()\n");
  const auto e = errors(r);
  ASSERT_EQ(e.size(), 1u) << r.render();
  EXPECT_EQ(e[0]->summary, "simulate master (check_pedals) refuses pedal(\"coag\")");
}

TEST(DeviceCheck, ASlavesButtonsAreTheSlaves) {
  // pedal() is the master's: a checking slave is asked with its own bits.
  const CompileResult r = compile("device master = sim_master()",
                                  "on pedal(\"coag\") -> b\non button(slave, 1) -> a\n",
                                  "device slave = check_pedals()\n");
  const auto e = errors(r);
  ASSERT_EQ(e.size(), 1u) << r.render();
  EXPECT_EQ(e[0]->summary, "device slave (check_pedals) refuses button(slave, 1)");
}

TEST(DeviceCheck, AnUnusableTableIsRefusedByTheLoader) {
  bool found = false;
  for (const plugin::Refusal& f : registry().refusals())
    found = found || (f.file.find("check_null_table") != std::string::npos &&
                      f.reason.find("vfix.device-check/1: check_scene is null") != std::string::npos);
  EXPECT_TRUE(found);
  EXPECT_EQ(registry().find(VFIX_KIND_DEVICE, "check_null_table"), nullptr);
}

// The dVRK's MTM over a stock sawSocketStreamer sees no pedal: a pedal rule
// needs pedal_link "ros", and the gripper is refused on either link.
TEST(DeviceCheck, DvrkMtmRefusesPedalsWithoutTheRosLink) {
  const CompileResult r = compile("device master = dvrk_mtm(arm: \"MTMR\")",
                                  "on pedal(\"coag\") -> b\non pedal(\"operator\") -> a\n");
  const auto e = errors(r);
  ASSERT_EQ(e.size(), 2u) << r.render();
  EXPECT_EQ(e[0]->summary, "device master (dvrk_mtm) refuses pedal(\"coag\")");
  EXPECT_EQ(e[0]->detail,
            "pedal(\"coag\") on master dvrk_mtm: a stock sawSocketStreamer sends every button as "
            "{\"Button\":null} (cisst's prmEventButton has no JSON), so no press can be seen; add "
            "pedal_link: \"ros\" to the device (the console's /footpedals/coag over ROS 1)");
  EXPECT_NE(e[1]->detail.find("/console/operator_present"), std::string::npos) << r.render();

  const CompileResult ros = compile("device master = dvrk_mtm(arm: \"MTMR\", pedal_link: \"ros\")",
                                    "on pedal(\"coag\") -> b\non pedal(\"clutch\") -> a\n"
                                    "on pedal(\"camera\") -> a\non pedal(\"bicoag\") -> a\n"
                                    "on pedal(\"operator\") -> a\n");
  EXPECT_TRUE(ros.ok()) << ros.render();

  const CompileResult gripper = compile(
      "device master = dvrk_mtm(arm: \"MTMR\", pedal_link: \"ros\")", "on pedal(\"gripper\") -> b\n");
  const auto g = errors(gripper);
  ASSERT_EQ(g.size(), 1u) << gripper.render();
  EXPECT_NE(g[0]->detail.find("gripper"), std::string::npos);
  EXPECT_NE(g[0]->detail.find("can never fire"), std::string::npos);

  // No rule on its buttons: nothing to refuse.
  EXPECT_TRUE(compile("device master = dvrk_mtm()", "on timer(1 s) -> b\n").ok());
  // A pedal_link create would refuse is refused now, at the device.
  const CompileResult typo = compile("device master = dvrk_mtm(pedal_link: \"ROS\")", "");
  const auto t = errors(typo);
  ASSERT_EQ(t.size(), 1u) << typo.render();
  EXPECT_EQ(t[0]->line, 1u);
  EXPECT_EQ(t[0]->detail, "dvrk_mtm: pedal_link: 'ROS': expected \"none\" or \"ros\"");
}

}  // namespace
}  // namespace vfix::dsl
