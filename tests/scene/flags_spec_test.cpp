// `vfix run`'s flags as a SceneSpec (cli/spec_from_flags.hpp), built by the
// same builder as a script: --switch T=NAME is a timer rule that switches
// modes, run here by the RuleRunner against the scene in simulated time.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cli/args.hpp"
#include "cli/spec_from_flags.hpp"
#include "loop/tick.hpp"
#include "scene/rules.hpp"
#include "scene/scene_build.hpp"
#include "scene/telemetry.hpp"

namespace vfix::scenetest {
namespace {

// The `vfix run` options spec_from_flags reads (cmd_run.cpp declares them
// all; these are the scene's).
std::optional<cli::Args> parse(std::vector<std::string> words, std::string* error) {
  static const std::vector<cli::OptionSpec> specs = {
      {"master", true, false, ""},  {"slave", true, false, ""},   {"fixture", true, true, ""},
      {"behavior", true, true, ""}, {"switch", true, true, ""},   {"ramp", true, false, ""},
      {"combine", true, false, ""}, {"model", true, true, ""},    {"curve", true, true, ""},
      {"set", true, true, ""},      {"watchdog", true, false, ""}, {"rate", true, false, ""},
  };
  words.insert(words.begin(), {"vfix", "run"});
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  return cli::Args::parse(static_cast<int>(argv.size()), argv.data(), 2, specs, error);
}

class FlagsSpec : public ::testing::Test {
 protected:
  void SetUp() override { registry.scan_directory(VFIX_BUILD_PLUGIN_DIR); }
  std::optional<SceneSpec> spec(std::vector<std::string> words, std::string* error) {
    auto args = parse(std::move(words), error);
    EXPECT_TRUE(args) << *error;
    if (!args) return std::nullopt;
    return cli::spec_from_flags(*args, registry, error);
  }
  plugin::Registry registry;
};

const std::string kAssets = VFIX_ASSETS_DIR;

std::vector<std::string> scene_flags() {
  return {"--model",    "surface=" + kAssets + "/phantom.stl,units=mm",
          "--model",    "tissue=" + kAssets + "/phantom-deformed.ply,units=mm",
          "--fixture",  "surface_following",
          "--behavior", "model_mediated",
          "--behavior", "position_following",
          "--switch",   "0.3=position_following",
          "--ramp",     "0.1",
          "--combine",  "priority",
          "--set",      "sim_slave.environment=tissue",
          "--set",      "sim_slave.initial_position=(30,30,16)mm",
          "--set",      "model_mediated.force=0.6N"};
}

TEST_F(FlagsSpec, TheFlagsSceneAsASpec) {
  std::string error;
  const std::optional<SceneSpec> s = spec(scene_flags(), &error);
  ASSERT_TRUE(s) << error;
  ASSERT_TRUE(s->master && s->slave);
  EXPECT_EQ(s->master->plugin.plugin, "sim_master");
  ASSERT_EQ(s->slave->plugin.params.size(), 2u);
  EXPECT_EQ(s->slave->plugin.params[0].text, "tissue");
  EXPECT_EQ(s->slave->plugin.params[1].vec, (std::array<double, 3>{0.030, 0.030, 0.016}));
  ASSERT_EQ(s->surfaces.size(), 2u);
  EXPECT_DOUBLE_EQ(s->surfaces[0].source.metres_per_unit, 1e-3);
  // One leaf, and the combining node every mode renders.
  ASSERT_EQ(s->nodes.size(), 2u);
  EXPECT_EQ(s->nodes[1].op, CompositionNode::Op::kPriority);
  ASSERT_EQ(s->modes.size(), 2u);
  EXPECT_EQ(s->modes[0].fixtures, 1u);
  ASSERT_EQ(s->modes[0].plugin.params.size(), 1u);
  EXPECT_EQ(s->modes[0].plugin.params[0].name, "force");
  EXPECT_DOUBLE_EQ(s->modes[0].plugin.params[0].number, 0.6);
  EXPECT_DOUBLE_EQ(s->ramp_s, 0.1);
  ASSERT_EQ(s->rules.size(), 1u);
  const auto* timer = std::get_if<TimerEvent>(&s->rules[0].trigger);
  ASSERT_NE(timer, nullptr);
  EXPECT_DOUBLE_EQ(timer->t_s, 0.3);
  ASSERT_EQ(s->rules[0].actions.size(), 1u);
  EXPECT_EQ(std::get<SwitchAction>(s->rules[0].actions[0]).mode, "position_following");
}

TEST_F(FlagsSpec, SwitchStillSwitches) {
  std::string error;
  const std::optional<SceneSpec> s = spec(scene_flags(), &error);
  ASSERT_TRUE(s) << error;
  Telemetry telemetry;
  BuildError build;
  std::optional<BuiltScene> built = build_scene(*s, registry, &telemetry, &build);
  ASSERT_TRUE(built) << build.message;
  ASSERT_TRUE(built->devices->activate(&build)) << build.message;
  SceneGeneration& g = *built->generation;
  RuleRunner rules(s->rules, *g.modes(), g.models(), {});
  TeleopScene& scene = g.scene();
  scene.on_start();
  uint32_t active_at_250 = ModeSet::kNone;
  for (uint64_t k = 0; k < 600; ++k) {  // 0.6 s at 1 kHz, the rules every 10 ms
    const TickContext ctx{k, 0.001 * static_cast<double>(k), 0.001};
    scene.read(ctx);
    scene.evaluate(ctx);
    scene.write(ctx);
    if (k % 10 == 9) rules.step(telemetry);
    if (k == 250) active_at_250 = g.modes()->active();
  }
  EXPECT_EQ(active_at_250, 0u) << "model_mediated first";
  EXPECT_EQ(g.modes()->active(), 1u) << "position_following after 0.3 s";
  EXPECT_EQ(rules.fire_counts(), std::vector<uint64_t>{1});
  EXPECT_EQ(scene.stats().mode_entries, 2u);
}

TEST_F(FlagsSpec, MistakesAreTheOldUsageErrors) {
  std::string error;
  EXPECT_FALSE(spec({"--fixture", "wal"}, &error));
  EXPECT_EQ(error, "no fixture plugin named 'wal' (did you mean 'wall'?)");
  EXPECT_FALSE(spec({"--behavior", "position_following", "--switch", "1=force_bias"}, &error));
  EXPECT_NE(error.find("'force_bias' is not one of this run's --behavior modes"),
            std::string::npos);
  EXPECT_FALSE(spec({"--fixture", "wall", "--set", "wall.stiffness=1e9N/m"}, &error));
  EXPECT_NE(error.find("wall.stiffness"), std::string::npos) << error;
  EXPECT_FALSE(spec({"--fixture", "wall", "--set", "floor.stiffness=1N/m"}, &error));
  EXPECT_NE(error.find("no plugin or role named 'floor'"), std::string::npos) << error;
  EXPECT_FALSE(spec({"--combine", "max"}, &error));
  EXPECT_NE(error.find("expected sum or priority"), std::string::npos) << error;
}

}  // namespace
}  // namespace vfix::scenetest
