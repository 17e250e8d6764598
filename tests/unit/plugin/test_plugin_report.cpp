#include "plugin/report.hpp"

#include "support.hpp"

#include <gtest/gtest.h>

namespace vfix::plugin {
namespace {

using test::broken;
using test::good;

class ReportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(registry_.load_file(good("testplugin_device.so")));
    ASSERT_TRUE(registry_.load_file(good("testplugin_wall.so")));
    ASSERT_FALSE(registry_.load_file(broken("broken_null_entry.so")));
  }
  Registry registry_;
};

TEST_F(ReportTest, TextTableThenParametersThenRefusals) {
  const std::string text = format_plugins_text(registry_);
  const std::string wall = good("testplugin_wall.so").string();
  const std::string device = good("testplugin_device.so").string();
  // The summary: fixture first, columns aligned.
  const std::string summary = "KIND     NAME         VERSION  FILE\n"
                              "fixture  test_wall    1.2.3    " + wall + "\n"
                              "device   test_device  0.4.0    " + device + "\n";
  EXPECT_EQ(text.substr(0, summary.size()), summary) << text;

  const std::string wall_params =
      "\nfixture test_wall 1.2.3: A horizontal plane the tool cannot enter.\n"
      "  PARAMETER  TYPE    UNIT   DEFAULT  RANGE      DOC\n"
      "  stiffness  real    N/m    500      [0, 5000]  Spring pushing the tool out of the wall. "
      "[runtime]\n"
      "  damping    real    N*s/m  0        [0, 100]   Damper against motion into the wall. "
      "[runtime]\n"
      "  height     real    m      0        [-1, 1]    Height of the plane in the world frame.\n"
      "  enabled    bool    -      true     -          Whether the wall acts at all. [runtime]\n"
      "  label      string  -      \"wall\"   -          A name for logs.\n";
  EXPECT_NE(text.find(wall_params), std::string::npos) << text;
  EXPECT_NE(text.find("\ndevice test_device 0.4.0: A simulated master that records its "
                      "commands.\n"),
            std::string::npos)
      << text;

  const std::string refused = "\nrefused (1):\n  " + broken("broken_null_entry.so").string() +
                              ": vfix_get_entry returned NULL\n";
  ASSERT_GE(text.size(), refused.size());
  EXPECT_EQ(text.substr(text.size() - refused.size()), refused) << text;
}

TEST(Report, EmptyRegistry) {
  Registry r;
  EXPECT_EQ(format_plugins_text(r), "no plugins loaded\n");
  JsonWriter json(0);
  write_plugins_json(json, r);
  EXPECT_EQ(json.str(), "{\"abi_version\":2,\"plugins\":[],\"refusals\":[]}");
}

TEST_F(ReportTest, Json) {
  JsonWriter json(0);
  write_plugins_json(json, registry_);
  const std::string& s = json.str();
  const std::string wall = JsonWriter::escape(good("testplugin_wall.so").string());
  EXPECT_EQ(s.rfind("{\"abi_version\":2,\"plugins\":[{\"kind\":\"fixture\",\"name\":\"test_wall\","
                    "\"version\":\"1.2.3\",\"description\":\"A horizontal plane the tool cannot "
                    "enter.\",\"file\":\"" + wall + "\",\"parameters\":[",
                    0),
            0u)
      << s;
  EXPECT_NE(s.find("{\"name\":\"stiffness\",\"type\":\"real\",\"unit\":\"N/m\",\"default\":500,"
                   "\"min\":0,\"max\":5000,\"runtime\":true,\"doc\":\"Spring pushing the tool out "
                   "of the wall.\"}"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("{\"name\":\"enabled\",\"type\":\"bool\",\"unit\":\"\",\"default\":true,"
                   "\"min\":null,\"max\":null,\"runtime\":true,"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("{\"name\":\"label\",\"type\":\"string\",\"unit\":\"\",\"default\":\"wall\","
                   "\"min\":null,\"max\":null,\"runtime\":false,\"doc\":\"A name for logs.\"}"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("{\"kind\":\"device\",\"name\":\"test_device\""), std::string::npos) << s;
  const std::string refusal = "\"refusals\":[{\"file\":\"" +
                              JsonWriter::escape(broken("broken_null_entry.so").string()) +
                              "\",\"reason\":\"vfix_get_entry returned NULL\"}]}";
  ASSERT_GE(s.size(), refusal.size());
  EXPECT_EQ(s.substr(s.size() - refusal.size()), refusal) << s;
}

}  // namespace
}  // namespace vfix::plugin
