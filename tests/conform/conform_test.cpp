// `vfix conform` as CI runs it: every bundled plugin passes at level 1 (a
// behaviour PASSes every check that applies to it), each deliberately
// faulty fixture or behaviour fails exactly the check it was written to
// fail, with every other check PASS, WARN or SKIP, and the good behaviours
// pass entirely.
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include "emulator_process.hpp"
#include "run_vfix.hpp"
#include "../unit/concurrency/sanitizer_build.hpp"

namespace {

constexpr std::size_t kChecks = 20;

using vfix::test::Result;
using vfix::test::run;

// `vfix conform ARGS`. Under a sanitizer the two device checks that run
// seconds of 1 kHz ticks in real time (device-realtime 2000, device-timing
// 1000) run a tenth of them: the same assertions over 200 and 100 ticks,
// every declared command still driven, and some 2.7 s less of sleep per
// device (14 devices in this suite). The release preset keeps the full
// count.
Result conform(const std::string& args) {
  return run("conform " + args + (vfix::test::kSanitized ? " --device-ticks 200" : ""));
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t end = s.find(sep, start);
    const std::string item = s.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (!item.empty()) out.push_back(item);
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

// check id -> result, from --json output (one plugin).
std::map<std::string, std::string> results(const std::string& json) {
  std::map<std::string, std::string> out;
  const std::regex re("\"id\": \"([a-z-]+)\",\\s*\"result\": \"([A-Z]+)\"");
  for (auto it = std::sregex_iterator(json.begin(), json.end(), re); it != std::sregex_iterator(); ++it)
    out[(*it)[1]] = (*it)[2];
  return out;
}

struct Outcome {
  std::string result;
  bool applies = true;
  std::string detail;
};

// check id -> result, whether it applies to the plugin's kind, and detail.
std::map<std::string, Outcome> outcomes(const std::string& json) {
  std::map<std::string, Outcome> out;
  const std::regex re(
      "\"id\": \"([a-z-]+)\",\\s*\"result\": \"([A-Z]+)\",\\s*\"applies\": (true|false),"
      "\\s*\"detail\": \"((?:[^\"\\\\]|\\\\.)*)\"");
  for (auto it = std::sregex_iterator(json.begin(), json.end(), re); it != std::sregex_iterator(); ++it)
    out[(*it)[1]] = Outcome{(*it)[2], (*it)[3] == "true", (*it)[4]};
  return out;
}

std::string plugin_kind(const std::string& json) {
  std::smatch m;
  static const std::regex re("\"kind\": \"([a-z]*)\"");
  return std::regex_search(json, m, re) ? std::string(m[1]) : std::string();
}

bool json_flag(const std::string& json, const std::string& key);

// A behaviour must PASS every check that applies to it: WARN only where
// the machine decides (timing below --strict; realtime-evaluate when this
// build cannot count locks and throws), SKIP only for no-slave when it
// declares NEEDS_SLAVE; the checks that do not apply SKIP. (A behaviour with
// state of its own, a scan's progress or a palpation's phase, still PASSes
// param-thread-safety: its fixed-input output is the first tick after an
// enter there.)
void expect_passes_what_applies(const std::string& json, const std::string& who) {
  const auto res = outcomes(json);
  ASSERT_EQ(res.size(), kChecks) << json;
  const bool counts_all = json_flag(json, "locks") && json_flag(json, "throws");
  for (const auto& [id, o] : res) {
    if (!o.applies) {
      EXPECT_EQ(o.result, "SKIP") << id << " on " << who << "\n" << json;
    } else if (id == "timing" || (id == "realtime-evaluate" && !counts_all)) {
      EXPECT_TRUE(o.result == "PASS" || o.result == "WARN") << id << " on " << who << "\n" << json;
    } else if (id == "no-slave" && o.result == "SKIP") {
      EXPECT_NE(o.detail.find("NEEDS_SLAVE"), std::string::npos) << who << "\n" << json;
    } else {
      EXPECT_EQ(o.result, "PASS") << id << " on " << who << ": " << o.detail << "\n" << json;
    }
  }
}

bool json_flag(const std::string& json, const std::string& key) {
  return json.find("\"" + key + "\": true") != std::string::npos;
}

std::string quoted(const std::string& path) { return "'" + path + "'"; }

std::string faulty(const std::string& name) {
  return std::string(VFIX_CONFORM_FAULTY_DIR) + "/faulty_" + name + ".so";
}


// ---------------------------------------------------------------------------

class Bundled : public testing::TestWithParam<std::string> {};

// A networked device is checked against its emulator, started as a lab
// would start the hardware, and pointed at it with --set; it must PASS
// every device check (WARN only where the machine decides), none SKIP.
TEST_P(Bundled, PassesLevelOne) {
  const std::string stem = std::filesystem::path(GetParam()).stem().string();
  std::unique_ptr<vfix::test::EmulatorProcess> emulator;
  std::string sets;
  if (stem == "dvrk_mtm") {
    const int port = vfix::test::free_udp_port();
    emulator = std::make_unique<vfix::test::EmulatorProcess>(
        "mtm --homed --peer 127.0.0.1:" + std::to_string(port));
    sets = " --set port=" + std::to_string(port);
  } else if (stem == "cartesian_slave") {
    emulator = std::make_unique<vfix::test::EmulatorProcess>("slave --port 0");
    sets = " --set port=" + std::to_string(emulator->port());
  }
  if (emulator != nullptr) {
    ASSERT_TRUE(emulator->started()) << emulator->output();
  }
  const Result r = conform(quoted(GetParam()) + " --json" + sets);
  const auto res = results(r.out);
  ASSERT_EQ(res.size(), kChecks) << r.out;
  for (const auto& [id, status] : res)
    EXPECT_NE(status, "FAIL") << id << " fails on " << GetParam() << "\n" << r.out;
  if (plugin_kind(r.out) == "behavior") expect_passes_what_applies(r.out, GetParam());
  if (emulator != nullptr) {
    const bool counts_all = json_flag(r.out, "locks") && json_flag(r.out, "throws");
    for (const auto& [id, status] : res) {
      if (id.rfind("device-", 0) != 0) continue;
      if (id == "device-timing" || (id == "device-realtime" && !counts_all))
        EXPECT_TRUE(status == "PASS" || status == "WARN") << id << "\n" << r.out;
      else
        EXPECT_EQ(status, "PASS") << id << " on " << stem << "\n" << r.out;
    }
  }
  EXPECT_EQ(r.code, 0) << r.out;
}

std::vector<std::string> bundled() { return split(VFIX_CONFORM_BUNDLED, '|'); }

std::string stem(const testing::TestParamInfo<std::string>& info) {
  return std::filesystem::path(info.param).stem().string();
}

INSTANTIATE_TEST_SUITE_P(Plugins, Bundled, testing::ValuesIn(bundled()), stem);

// ---------------------------------------------------------------------------

struct Fault {
  std::string plugin;  // tests/conform/faulty/<plugin>.cpp
  std::string check;   // the one check that must FAIL
  std::string extra;   // options
};

// ctest names the cases by plugin, not by bytes.
void PrintTo(const Fault& f, std::ostream* os) { *os << f.plugin; }

class Faulty : public testing::TestWithParam<Fault> {};

TEST_P(Faulty, FailsExactlyItsCheck) {
  const Fault& f = GetParam();
  const Result r = conform(quoted(faulty(f.plugin)) + " --json " + f.extra);
  const auto res = results(r.out);
  ASSERT_EQ(res.size(), kChecks) << r.out;
  // Under sanitizers the rt guard counts allocations only: a lock is then
  // out of its sight, and the check WARNs that it could not look.
  const bool unseen = f.plugin == "realtime_lock" && !json_flag(r.out, "locks");
  for (const auto& [id, status] : res) {
    if (id == f.check && !unseen) {
      EXPECT_EQ(status, "FAIL") << id << "\n" << r.out;
    } else if (id == f.check) {
      EXPECT_EQ(status, "WARN") << id << " (locks are not counted in this build)\n" << r.out;
    } else {
      EXPECT_NE(status, "FAIL") << id << " fails too on " << f.plugin << "\n" << r.out;
    }
  }
  EXPECT_EQ(r.code, unseen ? 0 : 1) << r.out;
}

const Fault kFaults[] = {
    {"create_destroy", "create-destroy", ""},
    {"rejects_out_of_range", "rejects-out-of-range", ""},
    {"realtime_alloc", "realtime-evaluate", ""},
    {"realtime_lock", "realtime-evaluate", ""},
    {"realtime_throw", "realtime-evaluate", ""},
    {"finite_output", "finite-output", ""},
    {"force_limit", "force-limit", ""},
    {"deterministic", "deterministic", ""},
    {"continuous", "continuous", ""},
    {"passive", "passive", ""},
    {"timing", "timing", "--strict"},
    {"param_thread_safety", "param-thread-safety", ""},
    {"crash", "finite-output", ""},
    {"hang", "finite-output", "--timeout 2"},
    {"behavior_create_destroy", "create-destroy", ""},
    {"behavior_rejects_out_of_range", "rejects-out-of-range", ""},
    {"behavior_realtime_alloc", "realtime-evaluate", ""},
    {"behavior_realtime_enter", "realtime-evaluate", ""},
    {"behavior_finite_output", "finite-output", ""},
    {"behavior_force_limit", "force-limit", ""},
    {"behavior_deterministic", "deterministic", ""},
    {"behavior_continuous", "continuous", ""},
    {"behavior_continuous_force", "continuous", ""},
    {"behavior_no_slave", "no-slave", ""},
    {"behavior_timing", "timing", "--strict"},
    {"behavior_param_thread_safety", "param-thread-safety", ""},
    {"device_lifecycle", "device-lifecycle", ""},
    {"device_realtime", "device-realtime", ""},
    {"device_timing", "device-timing", "--strict"},
    {"device_zero_force", "device-zero-force", ""},
    {"device_watchdog", "device-watchdog", ""},
    {"device_lifecycle_status", "device-lifecycle-status", ""},
    {"device_error_recovery", "device-error-recovery", ""},
    {"device_check", "device-check", ""},
};

INSTANTIATE_TEST_SUITE_P(Plugins, Faulty, testing::ValuesIn(kFaults),
                         [](const testing::TestParamInfo<Fault>& i) { return i.param.plugin; });

// ---------------------------------------------------------------------------

class Good : public testing::TestWithParam<std::string> {};

TEST_P(Good, PassesEveryCheckThatApplies) {
  const std::string file = std::string(VFIX_CONFORM_FAULTY_DIR) + "/" + GetParam() + ".so";
  const Result r = conform(quoted(file) + " --json");
  EXPECT_EQ(plugin_kind(r.out), "behavior") << r.out;
  expect_passes_what_applies(r.out, GetParam());
  const auto res = outcomes(r.out);
  ASSERT_EQ(res.count("passive"), 1u) << r.out;
  EXPECT_FALSE(res.at("passive").applies) << r.out;
  EXPECT_EQ(r.code, 0) << r.out;
}

INSTANTIATE_TEST_SUITE_P(Behaviors, Good,
                         testing::Values("good_behavior", "good_behavior_needs_slave"));

// A device that passes every device check (none SKIPs: it reports what it
// commands), and gets none of the fixtures' and behaviours'.
TEST(Conform, AGoodDevicePassesEveryDeviceCheck) {
  const std::string file = std::string(VFIX_CONFORM_FAULTY_DIR) + "/good_device.so";
  const Result r = conform(quoted(file) + " --json");
  EXPECT_EQ(plugin_kind(r.out), "device") << r.out;
  const auto res = outcomes(r.out);
  ASSERT_EQ(res.size(), kChecks) << r.out;
  const bool counts_all = json_flag(r.out, "locks") && json_flag(r.out, "throws");
  for (const auto& [id, o] : res) {
    const bool device_check = id.rfind("device-", 0) == 0 || id == "descriptor-valid" ||
                              id == "create-destroy" || id == "rejects-out-of-range";
    EXPECT_EQ(o.applies, device_check) << id << "\n" << r.out;
    if (!o.applies) {
      EXPECT_EQ(o.result, "SKIP") << id;
    } else if (id == "device-timing" || (id == "device-realtime" && !counts_all)) {
      EXPECT_TRUE(o.result == "PASS" || o.result == "WARN") << id << ": " << o.detail;
    } else {
      EXPECT_EQ(o.result, "PASS") << id << ": " << o.detail << "\n" << r.out;
    }
  }
  // The count it ran: the full 2000 ticks in the release preset, 200 under a sanitizer.
  const std::string ticks = vfix::test::kSanitized ? "200" : "2000";
  EXPECT_NE(r.out.find("\"device_ticks\": " + ticks), std::string::npos) << r.out;
  ASSERT_EQ(res.count("device-realtime"), 1u) << r.out;
  EXPECT_NE(res.at("device-realtime").detail.find(" in " + ticks + " ticks"), std::string::npos) << r.out;
  EXPECT_EQ(r.code, 0) << r.out;
}

TEST(Conform, NoSlaveSkipsABehaviourThatNeedsOne) {
  const std::string file = std::string(VFIX_CONFORM_FAULTY_DIR) + "/good_behavior_needs_slave.so";
  const auto res = outcomes(conform(quoted(file) + " --json --check no-slave").out);
  ASSERT_EQ(res.count("no-slave"), 1u);
  EXPECT_EQ(res.at("no-slave").result, "SKIP");
  EXPECT_TRUE(res.at("no-slave").applies);
}

TEST(Conform, AFixtureSkipsTheBehaviourChecksAndABehaviourThePassiveOne) {
  const auto fixture = outcomes(conform(quoted(faulty("passive")) + " --json --check no-slave").out);
  ASSERT_EQ(fixture.count("no-slave"), 1u);
  EXPECT_EQ(fixture.at("no-slave").result, "SKIP");
  EXPECT_FALSE(fixture.at("no-slave").applies);
  EXPECT_NE(fixture.at("no-slave").detail.find("a check for behaviours"), std::string::npos);
  const std::string good = std::string(VFIX_CONFORM_FAULTY_DIR) + "/good_behavior.so";
  const auto behavior = outcomes(conform(quoted(good) + " --json --check passive").out);
  ASSERT_EQ(behavior.count("passive"), 1u);
  EXPECT_EQ(behavior.at("passive").result, "SKIP");
  EXPECT_NE(behavior.at("passive").detail.find("closed-loop"), std::string::npos);
}

// ---------------------------------------------------------------------------

TEST(Conform, TimingOverBudgetOnlyWarnsBelowStrict) {
  const Result r = conform(quoted(faulty("timing")) + " --json --check timing");
  const auto res = results(r.out);
  ASSERT_EQ(res.size(), 1u) << r.out;
  EXPECT_EQ(res.at("timing"), "WARN") << r.out;
  EXPECT_EQ(r.code, 0) << r.out;
}

TEST(Conform, CrashAndHangAreNamed) {
  const Result crash = conform(quoted(faulty("crash")) + " --check finite-output");
  EXPECT_EQ(crash.code, 1) << crash.out;
  EXPECT_NE(crash.out.find("crashed"), std::string::npos) << crash.out;
  const Result hang = conform(quoted(faulty("hang")) + " --check finite-output --timeout 1");
  EXPECT_EQ(hang.code, 1) << hang.out;
  EXPECT_NE(hang.out.find("timed out after 1 s"), std::string::npos) << hang.out;
}

TEST(Conform, LoaderRefusalIsADescriptorFailureAndTheRestSkip) {
  const std::string broken = std::string(VFIX_CONFORM_BROKEN_DIR) + "/broken_schema_range.so";
  const Result r = conform(quoted(broken) + " --json");
  const auto res = results(r.out);
  ASSERT_EQ(res.size(), kChecks) << r.out;
  EXPECT_EQ(res.at("descriptor-valid"), "FAIL") << r.out;
  for (const auto& [id, status] : res) {
    if (id != "descriptor-valid") {
      EXPECT_EQ(status, "SKIP") << id << "\n" << r.out;
    }
  }
  EXPECT_NE(r.out.find("refused by the loader"), std::string::npos) << r.out;
  EXPECT_EQ(r.code, 1);
}

TEST(Conform, ARandomisedFailureNamesTheSeedThatReplaysIt) {
  const Result r = conform(quoted(faulty("create_destroy")) + " --seed 4242 --check create-destroy");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("--seed 4242"), std::string::npos) << r.out;
  // The same seed gives the same report.
  const Result again = conform(quoted(faulty("create_destroy")) + " --seed 4242 --check create-destroy");
  const auto line = [](const std::string& s) { return s.substr(s.find("create-destroy")); };
  EXPECT_EQ(line(r.out).substr(0, 200), line(again.out).substr(0, 200));
}

// A library of three plugins (VFIX_PLUGINS): each is checked on its own,
// in the factory's order.
TEST(Conform, EveryPluginOfALibraryIsASubject) {
  const std::string file = std::string(VFIX_CONFORM_PLUGIN_DIR) + "/multi/multi_plugins.so";
  const Result r = conform(quoted(file) + " --json --level 0");
  std::vector<std::string> names;
  const std::regex re("\"name\": \"(multi_[a-z]+)\"");
  for (auto it = std::sregex_iterator(r.out.begin(), r.out.end(), re); it != std::sregex_iterator(); ++it)
    names.push_back((*it)[1]);
  EXPECT_EQ(names, (std::vector<std::string>{"multi_floor", "multi_ceiling", "multi_hold"})) << r.out;
  EXPECT_EQ(r.code, 0) << r.out;
}

// A library that declares a name twice: the first plugin is a subject,
// and descriptor-valid fails, naming the refusal.
TEST(Conform, ALibraryWithARefusedPluginFailsDescriptorValid) {
  const std::string file = std::string(VFIX_CONFORM_PLUGIN_DIR) + "/multi/multi_twins.so";
  const Result r = conform(quoted(file) + " --json --level 0");
  const auto res = outcomes(r.out);
  ASSERT_EQ(res.count("descriptor-valid"), 1u) << r.out;
  EXPECT_EQ(res.at("descriptor-valid").result, "FAIL") << r.out;
  EXPECT_NE(res.at("descriptor-valid").detail.find("the library declares it twice"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.code, 1) << r.out;
}

// An ABI 1.4 device (built against the frozen headers): loaded through the
// adapter, and the ABI 2 checks SKIP, saying why.
TEST(Conform, AnAbi1DeviceIsAdaptedAndSkipsTheAbi2Checks) {
  const std::string file = std::string(VFIX_CONFORM_PLUGIN_DIR) + "/abi1/abi1_device.so";
  const Result r = conform(quoted(file) + " --json");
  const auto res = outcomes(r.out);
  ASSERT_EQ(res.size(), kChecks) << r.out;
  EXPECT_EQ(res.at("descriptor-valid").result, "PASS") << r.out;
  EXPECT_NE(res.at("descriptor-valid").detail.find("ABI 1.0.0 (adapted)"), std::string::npos)
      << r.out;
  for (const char* id : {"device-lifecycle-status", "device-error-recovery"}) {
    EXPECT_EQ(res.at(id).result, "SKIP") << id << "\n" << r.out;
    EXPECT_NE(res.at(id).detail.find("built against ABI 1"), std::string::npos) << r.out;
  }
  EXPECT_EQ(res.at("device-lifecycle").result, "PASS") << r.out;
}

TEST(Conform, LevelZeroRunsOnlyTheLoadChecks) {
  const Result r = conform(quoted(faulty("passive")) + " --json --level 0");
  const auto res = results(r.out);
  ASSERT_EQ(res.size(), kChecks) << r.out;
  EXPECT_EQ(res.at("descriptor-valid"), "PASS");
  EXPECT_EQ(res.at("create-destroy"), "PASS");
  EXPECT_EQ(res.at("passive"), "SKIP");
  EXPECT_EQ(r.code, 0) << r.out;
}

TEST(Conform, TextReportIsATable) {
  const Result r = conform(quoted(faulty("continuous")) + " --check continuous --check force-limit");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("plugin"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("faulty_continuous  continuous"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("FAIL"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 PASS, 1 FAIL"), std::string::npos) << r.out;
}

TEST(Conform, UsageErrors) {
  EXPECT_EQ(run("conform").code, 2);
  const Result unknown = conform(quoted(faulty("passive")) + " --check pasive");
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.out.find("did you mean 'passive'"), std::string::npos) << unknown.out;
  EXPECT_EQ(run("conform /nonexistent/plugin.so").code, 2);
  EXPECT_EQ(conform(quoted(faulty("passive")) + " --level 7").code, 2);
  EXPECT_EQ(conform(quoted(faulty("passive")) + " --mesh x.stl").code, 2);
  EXPECT_EQ(run("conform " + quoted(faulty("passive")) + " --device-ticks 50").code, 2);
  EXPECT_EQ(run("conform " + quoted(faulty("passive")) + " --device-ticks 150.5").code, 2);
  const Result list = run("conform --list");
  EXPECT_EQ(list.code, 0);
  EXPECT_NE(list.out.find("param-thread-safety"), std::string::npos) << list.out;
  // Which kinds each check applies to.
  EXPECT_NE(list.out.find("applies to"), std::string::npos) << list.out;
  EXPECT_NE(list.out.find("fixtures, behaviours, devices"), std::string::npos) << list.out;
  EXPECT_NE(list.out.find("no-slave"), std::string::npos) << list.out;
  EXPECT_NE(list.out.find("behaviours: SKIP"), std::string::npos) << list.out;
}

}  // namespace

// The faulty plugins in a run: one that allocates in evaluate makes
// `vfix run` say so by name and exit 4; --allow-rt-violations makes it a
// warning with status 0 (docs/plugin-guide.md, section 8). Under ASan and
// TSan the rt guard counts allocations through the sanitizer's hooks, so
// this holds in every preset.
TEST(RunRtViolations, APluginThatAllocatesIsNamedAndFailsTheRun) {
  const std::string run_args = std::string("run --plugins ") + VFIX_CONFORM_FAULTY_DIR +
                               " --fixture faulty_realtime_alloc --sim-time --seconds 0.2 "
                               "--no-rt --guardian off";
  const Result allowed = run(run_args + " --allow-rt-violations --json");
  ASSERT_EQ(allowed.code, 0) << allowed.out;
  if (allowed.out.find("\"available\": false") != std::string::npos)
    GTEST_SKIP() << "the rt guard is not in this vfix";
  const std::string who = "plugin 'faulty_realtime_alloc' \\(fixture faulty_realtime_alloc\\) ";
  EXPECT_TRUE(std::regex_search(
      allowed.out, std::regex("vfix run: warning: " + who +
                              "allocated [0-9]+ times, freed [0-9]+ times on the haptic thread; "
                              "allowed by --allow-rt-violations")))
      << allowed.out;
  // The report's table: the fixture has the counts, the engine none.
  EXPECT_TRUE(std::regex_search(
      allowed.out,
      std::regex("\"role\": \"fixture\",\\s*\"name\": \"faulty_realtime_alloc\",\\s*"
                 "\"plugin\": \"faulty_realtime_alloc\",\\s*\"allocations\": [1-9]")))
      << allowed.out;
  EXPECT_TRUE(std::regex_search(allowed.out,
                                std::regex("\"engine\": \\{\\s*\"allocations\": 0,\\s*\"frees\": 0")))
      << allowed.out;

  const Result failed = run(run_args);
  EXPECT_EQ(failed.code, 4) << failed.out;
  EXPECT_TRUE(std::regex_search(
      failed.out, std::regex("vfix run: " + who +
                             "allocated [0-9]+ times, freed [0-9]+ times on the haptic thread; "
                             "fix it or pass --allow-rt-violations")))
      << failed.out;
  EXPECT_NE(failed.out.find("rt guard by plugin"), std::string::npos) << failed.out;
}
