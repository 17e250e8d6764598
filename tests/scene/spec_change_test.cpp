// A live view page's parameter change on a spec (scene/spec_params.hpp):
// the running spec copied with one value changed, checked by the plugin's
// ParamSet in the DSL's words; the instances the page is shown. The words
// a session answers with, and the build and swap, are tested through
// `vfix run --view-allow-changes` (tests/view/view_test.cpp).
#include <gtest/gtest.h>

#include "plugin/registry.hpp"
#include "scene/spec_params.hpp"
#include "specs.hpp"

namespace {

using namespace vfix;

class SpecChange : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { registry_.scan_directory(VFIX_BUILD_PLUGIN_DIR); }
  static plugin::Registry registry_;
};
plugin::Registry SpecChange::registry_;

const ParamValue* find(const PluginSpec& p, const std::string& name) {
  for (const ParamValue& v : p.params)
    if (v.name == name) return &v;
  return nullptr;
}

TEST_F(SpecChange, OneValueChangedTheRestKept) {
  SceneSpec spec = scenetest::demo_spec();
  const SceneSpec before = spec;
  std::string error, what;
  bool changed = false;
  ASSERT_TRUE(change_spec_param(spec, registry_, "on_surface.stiffness", "0.8 N/mm", &error, &what,
                                &changed))
      << error;
  EXPECT_TRUE(changed);
  EXPECT_EQ(what, "fixture on_surface: stiffness = 800 N/m (was 1000 N/m)");
  const ParamValue* k = find(spec.fixtures[0].plugin, "stiffness");
  ASSERT_NE(k, nullptr);
  EXPECT_EQ(k->number, 800.0);
  // Only that: the script's own value of the instance and everything else as it was.
  EXPECT_EQ(find(spec.fixtures[0].plugin, "normal_force")->number, 0.7);
  EXPECT_EQ(spec.fixtures[1].plugin, before.fixtures[1].plugin);
  EXPECT_EQ(spec.modes[0].plugin, before.modes[0].plugin);
  // A value the spec already has: nothing changes.
  ASSERT_TRUE(change_spec_param(spec, registry_, "on_surface.normal_force", "0.7 N", &error, &what,
                                &changed));
  EXPECT_FALSE(changed);
  EXPECT_EQ(what, "fixture on_surface: normal_force = 0.7 N (unchanged)");
  // A mode's behaviour, by the mode's name.
  ASSERT_TRUE(change_spec_param(spec, registry_, "scan.width", "5 mm", &error, &what, &changed))
      << error;
  EXPECT_EQ(find(spec.modes[1].plugin, "width")->number, 0.005);
}

TEST_F(SpecChange, RefusalsNameTheInstanceAndLeaveTheSpec) {
  const SceneSpec before = scenetest::demo_spec();
  auto refused = [&](const std::string& target, const std::string& value) {
    SceneSpec spec = before;
    std::string error;
    EXPECT_FALSE(change_spec_param(spec, registry_, target, value, &error, nullptr, nullptr));
    EXPECT_EQ(spec.fixtures[0].plugin, before.fixtures[0].plugin) << "untouched";
    return error;
  };
  EXPECT_EQ(refused("on_surface.stiffness", "800"),
            "fixture on_surface: surface_following.stiffness: 800 needs a unit: a stiffness, e.g. "
            "800 N/m");
  EXPECT_EQ(refused("on_surface.stiffness", "inf N/m"),
            "fixture on_surface: surface_following.stiffness: a number must be finite; inf is not "
            "a value");
  EXPECT_EQ(refused("on_surface.surface", "tissue"),
            "fixture on_surface: surface_following.surface names one of the script's models: "
            "change it in the script");
  EXPECT_EQ(refused("nothing_like_it.k", "1 N/m"),
            "no fixture, mode or device named 'nothing_like_it' in the running scene (it has "
            "master, slave, fixture on_surface, fixture on_path, mode follow, mode scan, mode free)");
  EXPECT_EQ(refused("stiffness", "1 N/m"),
            "expected INSTANCE.PARAMETER (e.g. on_surface.stiffness), got 'stiffness'");
  SceneSpec named = before;
  named.nodes[2].name = "guide";
  std::string error;
  EXPECT_FALSE(change_spec_param(named, registry_, "guide.stiffness", "1 N/m", &error, nullptr, nullptr));
  EXPECT_EQ(error, "fixture guide is a composition of fixtures, not a plugin instance: change the "
                   "parameters of the fixtures in it");
}

TEST_F(SpecChange, InstancesListEveryParameterAtItsValue) {
  const std::vector<InstanceParams> all = instance_params(scenetest::demo_spec(), registry_);
  ASSERT_EQ(all.size(), 7u);  // master, slave, 2 fixtures, 3 modes
  EXPECT_EQ(all[0].name, "master");
  EXPECT_EQ(all[2].name, "on_surface");
  EXPECT_EQ(all[2].role, "fixture");
  EXPECT_EQ(all[4].name, "follow");
  EXPECT_EQ(all[4].role, "behavior");
  EXPECT_EQ(all[4].plugin, "model_mediated");
  const ShownParam* k = nullptr;
  for (const ShownParam& p : all[2].params)
    if (p.value.name == "stiffness") k = &p;
  ASSERT_NE(k, nullptr);
  EXPECT_EQ(k->text, "1000 N/m");  // the schema's default: the spec does not set it
  EXPECT_EQ(k->range, "[0, 5000] N/m");
  const ShownParam* a = nullptr;
  for (const ShownParam& p : all[0].params)
    if (p.value.name == "point_a") a = &p;
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->text, "(0.02, 0.03, 0.013) m");
}

}  // namespace
