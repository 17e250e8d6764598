// The streamer configs vfix ships for the dVRK console (assets/dvrk/): the
// arms' `Arm` interface (renamed from `Robot` in sawIntuitiveResearchKit
// e44a0875, 2020-05-14; dVRK 2.0.0 and later provide only `Arm`), the
// read-commands vfix reads with their cisst types, and servo_ci as the one
// write-command (a stock streamer cannot carry state_command; its button
// events say nothing, so no pedal streamer is shipped).
#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

const std::filesystem::path kConfigDir = std::filesystem::path(VFIX_ASSETS_DIR) / "dvrk";

nlohmann::json load(const std::string& name) {
  std::ifstream in(kConfigDir / name);
  EXPECT_TRUE(in.good()) << (kConfigDir / name);
  return nlohmann::json::parse(in);  // throws (fails the test) on bad JSON
}

std::vector<std::pair<std::string, std::string>> commands(const nlohmann::json& list) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& c : list) out.emplace_back(c.at("name").get<std::string>(), c.at("type").get<std::string>());
  return out;
}

TEST(DvrkStreamerConfigs, TheManagerConnectsEachArmsStreamerToItsArmInterface) {
  const nlohmann::json m = load("manager-socket-streamer-vfix.json");
  std::set<std::string> configs;
  for (const auto& c : m.at("components")) {
    EXPECT_EQ(c.at("shared-library"), "sawSocketStreamer");
    EXPECT_EQ(c.at("class-name"), "mtsSocketStreamer");
    // The force stream needs the streamer to read at the engine's rate.
    EXPECT_EQ(c.at("constructor-arg").at("Period").get<double>(), 0.001);
    configs.insert(c.at("configure-parameter").get<std::string>());
  }
  EXPECT_EQ(configs, (std::set<std::string>{"streamer-MTMR-vfix.json", "streamer-MTML-vfix.json"}));
  std::set<std::string> arms;
  for (const auto& c : m.at("connections")) {
    EXPECT_EQ(c.at("required").at("interface"), "Required");
    EXPECT_EQ(c.at("provided").at("interface"), "Arm") << c.dump();
    arms.insert(c.at("provided").at("component").get<std::string>());
  }
  EXPECT_EQ(arms, (std::set<std::string>{"MTMR", "MTML"}));
}

TEST(DvrkStreamerConfigs, EachArmsStreamerReadsWhatVfixReadsAndTakesServoCiOnly) {
  for (const auto& [file, port] : {std::pair{"streamer-MTMR-vfix.json", "48055"},
                                   std::pair{"streamer-MTML-vfix.json", "48054"}}) {
    const nlohmann::json s = load(file);
    EXPECT_EQ(s.at("ip"), "127.0.0.1") << file;
    // dvrk_mtm's default port is MTMR's; the dVRK's examples use these.
    EXPECT_EQ(s.at("port"), port) << file;
    const std::vector<std::pair<std::string, std::string>> read = {
        {"measured_cp", "prmPositionCartesianGet"},
        {"measured_cv", "prmVelocityCartesianGet"},
        {"operating_state", "prmOperatingState"}};
    EXPECT_EQ(commands(s.at("read-commands")), read) << file;
    const std::vector<std::pair<std::string, std::string>> write = {{"servo_ci", "prmCartesianImpedance"}};
    EXPECT_EQ(commands(s.at("write-commands")), write) << file;
    EXPECT_FALSE(s.contains("write-events")) << file << ": stock button events carry no press or release";
  }
}

// docs/devices.md shows the files as they are: a lab copying from the page
// gets what the test checks.
TEST(DvrkStreamerConfigs, TheDocsShowTheShippedFilesVerbatim) {
  std::ifstream in(std::filesystem::path(VFIX_DOCS_DIR) / "devices.md");
  ASSERT_TRUE(in.good());
  std::ostringstream docs;
  docs << in.rdbuf();
  for (const char* name : {"manager-socket-streamer-vfix.json", "streamer-MTMR-vfix.json"}) {
    std::ifstream f(kConfigDir / name);
    std::ostringstream text;
    text << f.rdbuf();
    EXPECT_NE(docs.str().find("```json\n" + text.str() + "```"), std::string::npos)
        << name << " is not shown verbatim in docs/devices.md";
  }
}

}  // namespace
