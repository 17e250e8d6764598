#include "plugin/names.hpp"
#include "plugin/suggest.hpp"

#include <gtest/gtest.h>

namespace vfix::plugin {
namespace {

TEST(PluginNames, SnakeCase) {
  for (const char* ok : {"wall", "surface_following", "k2", "a_b_c", "x1_y2"})
    EXPECT_TRUE(is_snake_case(ok)) << ok;
  for (const char* bad : {"", "Wall", "_wall", "wall_", "a__b", "2k", "curve-following", "a b",
                          "caf\u00e9"})
    EXPECT_FALSE(is_snake_case(bad)) << bad;
}

TEST(PluginNames, SemanticVersion) {
  for (const char* ok : {"0.0.0", "1.2.3", "10.20.30", "1.0.0-rc.1", "1.0.0-alpha-beta",
                         "1.0.0+build.5", "1.0.0-rc.1+sha.abc", "1.0.0-0a"})
    EXPECT_TRUE(is_semver(ok)) << ok;
  for (const char* bad : {"", "1", "1.0", "1.0.0.0", "01.0.0", "1.02.0", "1.0.0-", "1.0.0+",
                          "1.0.0-01", "1.0.0-a..b", "v1.0.0", "1.0.x", "1.0.0 "})
    EXPECT_FALSE(is_semver(bad)) << bad;
}

TEST(PluginNames, KindsTypesAndInterfaces) {
  EXPECT_EQ(kind_name(VFIX_KIND_FIXTURE), "fixture");
  EXPECT_EQ(kind_name(VFIX_KIND_BEHAVIOR), "behavior");
  EXPECT_EQ(kind_name(VFIX_KIND_DEVICE), "device");
  EXPECT_EQ(kind_name(42), "unknown");
  EXPECT_EQ(param_type_name(VFIX_PARAM_VEC3), "vec3");
  EXPECT_EQ(param_type_name(0), "unknown");
  EXPECT_EQ(interface_id(VFIX_KIND_FIXTURE), "vfix.fixture/1");
  EXPECT_EQ(interface_id(VFIX_KIND_DEVICE), "vfix.device/2");
  EXPECT_EQ(interface_id(VFIX_KIND_DEVICE, 1), "vfix.device/1");  // an ABI 1 device, adapted
  EXPECT_EQ(interface_id(VFIX_KIND_BEHAVIOR), "vfix.behavior/1");
  EXPECT_TRUE(interface_id(42).empty());
  EXPECT_EQ(interface_size(VFIX_KIND_DEVICE), sizeof(vfix_device_api));
  EXPECT_EQ(interface_size(VFIX_KIND_BEHAVIOR), sizeof(vfix_behavior_api));
  EXPECT_EQ(interface_size(42), 0u);
}

TEST(Suggest, EditDistance) {
  EXPECT_EQ(edit_distance("", ""), 0u);
  EXPECT_EQ(edit_distance("wall", "wall"), 0u);
  EXPECT_EQ(edit_distance("wal", "wall"), 1u);
  EXPECT_EQ(edit_distance("wlal", "wall"), 1u);  // a transposition costs one
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
}

TEST(Suggest, ClosestFirstThenPrefixes) {
  const std::vector<std::string_view> names{"surface_following", "curve_following", "palpation",
                                            "stiffness", "stiff"};
  EXPECT_EQ(suggest_names("curve_folowing", names), std::vector<std::string>{"curve_following"});
  EXPECT_EQ(suggest_names("stifness", names), (std::vector<std::string>{"stiffness"}));
  EXPECT_EQ(suggest_names("surface", names), std::vector<std::string>{"surface_following"});
  EXPECT_EQ(suggest_names("stif", names), (std::vector<std::string>{"stiff", "stiffness"}));
  EXPECT_TRUE(suggest_names("zzz", names).empty());
  EXPECT_TRUE(suggest_names("palpation", names).empty());  // an exact match is not a suggestion
}

TEST(Suggest, Sentence) {
  EXPECT_EQ(did_you_mean({}), "");
  EXPECT_EQ(did_you_mean({"a"}), " (did you mean 'a'?)");
  EXPECT_EQ(did_you_mean({"a", "b"}), " (did you mean 'a' or 'b'?)");
  EXPECT_EQ(did_you_mean({"a", "b", "c"}), " (did you mean 'a', 'b' or 'c'?)");
}

}  // namespace
}  // namespace vfix::plugin
