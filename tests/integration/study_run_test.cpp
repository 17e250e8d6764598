// `vfix study run` end to end on a small study (tests/integration/study/:
// 2 subjects x 2 trials x 2 conditions on the old scripted line operator,
// one lap or a time limit), as a user runs it:
//   - exit 0, every sidecar done and ended by its laps, the order as the
//     Latin square says, each trial's seed the design's, study.json valid
//     and consistent with the sidecars, a bag per trial;
//   - --resume skips what is done and re-runs what is not; a directory in
//     use is refused without it;
//   - a population not frozen is refused a fixture condition (and runs the
//     other with --conditions);
//   - the exploration runs once first, and its saved models are the
//     explored condition's (its fixture follows the explored path);
//   - a trial child killed mid-trial (SIGKILL) leaves its sidecar
//     `running`, is `failed` in study.json, and the study goes on.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <set>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "cli/sha256.hpp"
#include "run_vfix.hpp"

namespace vfix {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path study_dir() { return fs::path(VFIX_SOURCE_DIR) / "tests/integration/study"; }

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

json read_json(const fs::path& p) {
  const json j = json::parse(read(p), nullptr, false);
  EXPECT_FALSE(j.is_discarded()) << p << " is not JSON:\n" << read(p);
  return j;
}

class TempDir {
 public:
  TempDir() {
    char tmpl[] = "/tmp/vfix-study-XXXXXX";
    path_ = ::mkdtemp(tmpl);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// The test study with some of its text changed.
fs::path variant(const TempDir& t, const std::string& name,
                 const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string text = read(study_dir() / "line-study.vfx");
  const std::string inc = "include \"line-scene.vfx\"";
  text.replace(text.find(inc), inc.size(),
               "include \"" + (study_dir() / "line-scene.vfx").string() + "\"");
  for (const auto& [from, to] : edits) {
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  const fs::path p = t.path() / name;
  std::ofstream(p) << text;
  return p;
}

// Quoted for the shell.
std::string q(const fs::path& p) {
  std::string out(1, '\'');
  out += p.string();
  out += '\'';
  return out;
}

TEST(Sha256, KnownVectors) {
  // FIPS 180-4 examples.
  EXPECT_EQ(cli::sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(cli::sha256_hex("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(cli::sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(cli::sha256_hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(StudyRun, CheckPrintsTheDesign) {
  const test::Result r = test::run("check " + q(study_dir() / "line-study.vfx"));
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* want :
       {"study line: 2 subjects x 2 trials x 2 conditions = 8 trials, order latin-blocks, seed 7",
        "operator: population sim (frozen: test fixture, not a calibration)",
        "delay: normal(mean 0.1 s, sd 0.02 s)", "A  none: mode unguided, models the scene's",
        "B  fixed: mode guided, models the scene's, fixture curve path", "S1: A A B B",
        "S2: B B A A", "a trial: starts at 0.2 s; ends after 1 lap along truth (end zone 4 mm)"})
    EXPECT_NE(r.out.find(want), std::string::npos) << want << "\n" << r.out;
}

// check builds what the study run would: the exploration script
// (explore:) as check builds any script, and the trial scene on the models
// of models_from: (issue 21, check's promise).
TEST(StudyRun, CheckBuildsTheStudysOtherInputs) {
  TempDir t;
  const fs::path explore = t.path() / "explore.vfx";
  std::ofstream(explore) << "device master = sim_master(trajectory: \"zigzag\")\n"
                            "mode free = position_following()\n";
  const test::Result e = test::run(
      "check " + q(variant(t, "explore.study.vfx",
                           {{"seed: 7,", "seed: 7, explore: \"" + explore.string() + "\","}})));
  EXPECT_EQ(e.code, 1) << e.out;
  EXPECT_NE(e.out.find("explore.vfx:1:17: error: master sim_master: device 'sim_master' could "
                       "not be created: sim_master: trajectory 'zigzag' is not one of"),
            std::string::npos)
      << e.out;

  fs::create_directories(t.path() / "saved");
  const test::Result m = test::run(
      "check " + q(variant(t, "models.study.vfx",
                           {{"condition(mode: guided)", "condition(mode: guided, models: explored)"},
                            {"seed: 7,", "seed: 7, models_from: \"" + (t.path() / "saved").string() +
                                             "\","}})));
  EXPECT_EQ(m.code, 1) << m.out;
  EXPECT_NE(m.out.find("holds none of the scene's models"), std::string::npos) << m.out;
}

TEST(StudyRun, RunsTheDesignAndRecordsEachTrial) {
  TempDir t;
  const fs::path out = t.path() / "run";
  const auto started = std::chrono::steady_clock::now();
  const test::Result r =
      test::run("study run " + q(study_dir() / "line-study.vfx") + " --out " + q(out));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("study line: 8 done, 0 failed, 0 skipped"), std::string::npos) << r.out;
  std::printf("8 trials in %.1f s wall\n", wall);

  const json m = read_json(out / "study.json");
  EXPECT_EQ(m["format"], "vfix.study/1");
  EXPECT_EQ(m["study"], "line");
  EXPECT_EQ(m["seed"], 7);
  EXPECT_EQ(m["operator"], "sim");
  EXPECT_EQ(m["population_frozen"], "test fixture, not a calibration");
  EXPECT_EQ(m["truth"], (study_dir() / "line-truth.csv").string());
  EXPECT_FALSE(m.contains("truth_exact"));
  EXPECT_EQ(m["laps"], 1);
  EXPECT_DOUBLE_EQ(m["end_zone"].get<double>(), 0.004);
  EXPECT_DOUBLE_EQ(m["time_limit"].get<double>(), 5.0);
  // The script and its includes, hashed in include order.
  const std::string all = read(study_dir() / "line-study.vfx") + read(study_dir() / "line-scene.vfx") +
                          read(fs::path(VFIX_SOURCE_DIR) / "scripts/common/phantom.vfx");
  EXPECT_EQ(m["script_sha256"], cli::sha256_hex(all));
  ASSERT_EQ(m["conditions"].size(), 2u);
  EXPECT_EQ(m["conditions"][0]["name"], "none");
  EXPECT_EQ(m["conditions"][0]["mode"], "unguided");
  EXPECT_EQ(m["conditions"][0]["fixture_curve"], "");
  EXPECT_EQ(m["conditions"][1]["mode"], "guided");
  EXPECT_EQ(m["conditions"][1]["fixture_curve"],
            (fs::path(VFIX_SOURCE_DIR) / "assets/ablation-path.csv").string());
  // Latin blocks: subject 1 row 1 (none, fixed), subject 2 row 2 (fixed, none).
  ASSERT_EQ(m["subjects"].size(), 2u);
  EXPECT_EQ(m["subjects"][0]["id"], "S1");
  EXPECT_EQ(m["subjects"][0]["order"], json({"none", "none", "fixed", "fixed"}));
  EXPECT_EQ(m["subjects"][1]["order"], json({"fixed", "fixed", "none", "none"}));
  const double d1 = m["subjects"][0]["params"]["delay"];
  const double d2 = m["subjects"][1]["params"]["delay"];
  EXPECT_NE(d1, d2);
  EXPECT_GT(d1, 0.0);

  ASSERT_EQ(m["trials"].size(), 8u);
  std::set<uint64_t> seeds;
  for (const json& tr : m["trials"]) {
    const int i = tr["index"];
    char stem[8];
    std::snprintf(stem, sizeof stem, "%03d", i);
    EXPECT_EQ(tr["status"], "done") << i;
    std::string sidecar = "trials/";
    sidecar += stem;
    sidecar += ".json";
    EXPECT_EQ(tr["sidecar"], sidecar);
    const int subject = i / 4;
    EXPECT_EQ(tr["subject"], subject == 0 ? "S1" : "S2");
    EXPECT_EQ(tr["order_position"], i % 4);
    EXPECT_EQ(tr["condition"], m["subjects"][subject]["order"][i % 4]);
    EXPECT_EQ(tr["trial"], i % 2);
    seeds.insert(tr["seed"].get<uint64_t>());

    const json s = read_json(out / tr["sidecar"].get<std::string>());
    EXPECT_EQ(s["format"], "vfix.trial/1");
    EXPECT_EQ(s["study"], "line");
    EXPECT_EQ(s["status"], "done");
    EXPECT_EQ(s["ended_by"], "laps") << i;
    EXPECT_EQ(s["subject"], tr["subject"]);
    EXPECT_EQ(s["condition"], tr["condition"]);
    EXPECT_EQ(s["trial"], tr["trial"]);
    EXPECT_EQ(s["order_position"], tr["order_position"]);
    EXPECT_EQ(s["seed"], tr["seed"]);
    EXPECT_EQ(s["laps"], 1);
    // Started at the study's 0.2 s; one 2 s back-and-forth, less the end
    // zone, plus the hand's delay.
    EXPECT_NEAR(s["t_start"].get<double>(), 0.2, 1e-9);
    EXPECT_GT(s["t_end"].get<double>(), 0.2 + 1.2);
    EXPECT_LT(s["t_end"].get<double>(), 0.2 + 2.6);
    EXPECT_EQ(s["operator_params"]["delay"], m["subjects"][subject]["params"]["delay"]);
    EXPECT_EQ(s["fixture_curve"], s["condition"] == "none" ? "" : m["conditions"][1]["fixture_curve"]);
    std::string bag = stem;
    bag += ".bag";
    EXPECT_EQ(s["bag"], bag);
    EXPECT_TRUE(fs::exists(out / "trials" / (std::string(stem) + ".bag"))) << stem;
    if (fs::exists(out / "trials" / (std::string(stem) + ".bag"))) {
      EXPECT_GT(fs::file_size(out / "trials" / (std::string(stem) + ".bag")), 10000u);
    }
  }
  EXPECT_EQ(seeds.size(), 8u);

  // The monitor's events are in the bag, at the ticks the sidecar names
  // (python3-rosbag reads it as any ROS tool would).
  const std::string py = "/usr/bin/python3 -c \"import rosbag,sys\n"
                         "for t,m,ts in rosbag.Bag(sys.argv[1]).read_messages(topics=['/vfix/trial/"
                         "event']): print('%s@%.3f' % (m.data, ts.to_sec()))\" ";
  for (const char* stem : {"000", "006"}) {
    const json s = read_json(out / "trials" / (std::string(stem) + ".json"));
    std::FILE* p = ::popen((py + q(out / "trials" / (std::string(stem) + ".bag"))).c_str(), "r");
    ASSERT_NE(p, nullptr);
    std::string events;
    char buf[256];
    while (std::fgets(buf, sizeof buf, p) != nullptr) events += buf;
    EXPECT_EQ(::pclose(p), 0) << events;
    char want[96];
    std::snprintf(want, sizeof want, "start@%.3f\nstop: laps@%.3f\n", s["t_start"].get<double>(),
                  s["t_end"].get<double>());
    EXPECT_EQ(events, want) << stem;
  }

  // The same run again: nothing to do with --resume, refused without it.
  const test::Result again = test::run("study run " + q(study_dir() / "line-study.vfx") + " --out " + q(out));
  EXPECT_EQ(again.code, 1) << again.out;
  EXPECT_NE(again.out.find("--resume continues it"), std::string::npos) << again.out;
  const test::Result resumed =
      test::run("study run " + q(study_dir() / "line-study.vfx") + " --out " + q(out) + " --resume");
  EXPECT_EQ(resumed.code, 0) << resumed.out;
  EXPECT_NE(resumed.out.find("0 done, 0 failed, 8 skipped"), std::string::npos) << resumed.out;

  // A trial that did not finish (its sidecar failed) is run again, alone,
  // and comes out the same: simulated time and the trial's seeds.
  json s5 = read_json(out / "trials/005.json");
  const double t_end5 = s5["t_end"];
  s5["status"] = "failed";
  std::ofstream(out / "trials/005.json") << s5.dump(2);
  const test::Result redo =
      test::run("study run " + q(study_dir() / "line-study.vfx") + " --out " + q(out) + " --resume");
  EXPECT_EQ(redo.code, 0) << redo.out;
  EXPECT_NE(redo.out.find("1 done, 0 failed, 7 skipped"), std::string::npos) << redo.out;
  EXPECT_NE(redo.out.find("trial 005 S2 fixed #1: done"), std::string::npos) << redo.out;
  EXPECT_EQ(read_json(out / "trials/005.json")["status"], "done");
  EXPECT_EQ(read_json(out / "trials/005.json")["t_end"].get<double>(), t_end5);

  // Another seed is another directory's business.
  const test::Result other = test::run("study run " + q(study_dir() / "line-study.vfx") + " --out " +
                                       q(out) + " --resume --seed 8");
  EXPECT_EQ(other.code, 1) << other.out;
}

TEST(StudyRun, AnUnfrozenPopulationIsRefusedTheFixtureCondition) {
  TempDir t;
  const fs::path study =
      variant(t, "unfrozen.vfx", {{"frozen: \"test fixture, not a calibration\"", "frozen: \"\""}});
  const test::Result r = test::run("study run " + q(study) + " --out " + q(t.path() / "a"));
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("refused: condition fixed has a curve fixture"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(t.path() / "a" / "study.json"));
  // The no-fixture condition alone runs.
  const test::Result none =
      test::run("study run " + q(study) + " --out " + q(t.path() / "b") + " --conditions none");
  EXPECT_EQ(none.code, 0) << none.out;
  EXPECT_NE(none.out.find("4 done, 0 failed"), std::string::npos) << none.out;
  const json m = read_json(t.path() / "b" / "study.json");
  int pending = 0;
  for (const json& tr : m["trials"]) pending += tr["status"] == "pending";
  EXPECT_EQ(pending, 4);
  // --subject takes an id, not a name.
  const test::Result name = test::run("study run " + q(study) + " --out " + q(t.path() / "c") +
                                      " --conditions none --subject 'Jane Doe'");
  EXPECT_EQ(name.code, 2) << name.out;
  const test::Result one = test::run("study run " + q(study) + " --out " + q(t.path() / "d") +
                                     " --conditions none --subject S2");
  EXPECT_EQ(one.code, 0) << one.out;
  EXPECT_NE(one.out.find("2 done, 0 failed"), std::string::npos) << one.out;
}

// A real operator's study, with the scripted line operator standing in for
// the person's hand and pressing the coag pedal at 0.5 s: the runner
// prompts the experimenter (a letter, not the condition's name), the trial
// starts on the press and ends by the study's rule, in real time; the only
// personal datum recorded is the subject's id.
TEST(StudyRun, APersonsTrialStartsOnThePedalAndRecordsOnlyTheSubjectsId) {
  TempDir t;
  std::string scene = read(study_dir() / "line-scene.vfx");
  const auto edit = [&](const std::string& from, const std::string& to) {
    const std::size_t at = scene.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    scene.replace(at, from.size(), to);
  };
  edit("\"../../../scripts/common/phantom.vfx\"",
       "\"" + (study_dir() / "../../../scripts/common/phantom.vfx").string() + "\"");
  edit("\"line-truth.csv\"", "\"" + (study_dir() / "line-truth.csv").string() + "\"");
  edit("period: 2 s)", "period: 2 s, press_button: 1, press_at: 0.5 s, press_for: 0.2 s)");
  std::ofstream(t.path() / "person-scene.vfx") << scene;
  std::string text = read(study_dir() / "line-study.vfx");
  const auto edit_study = [&](const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  edit_study("include \"line-scene.vfx\"", "include \"person-scene.vfx\"");
  edit_study("subjects: 2, trials: 2, conditions: (none, fixed)",
             "subjects: 1, trials: 1, conditions: (none)");
  edit_study("operator: sim", "operator: \"person\"");
  edit_study("start: 0.2 s", "start: pedal(\"coag\")");
  const fs::path study = t.path() / "person.vfx";
  std::ofstream(study) << text;

  const fs::path dir = t.path() / "p";
  const test::Result r = test::run("study run " + q(study) + " --out " + q(dir) + " < /dev/null");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("subject S1 \u00b7 trial 1/1 \u00b7 condition A"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("press the coag pedal (or Enter)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 done, 0 failed"), std::string::npos) << r.out;
  const json m = read_json(dir / "study.json");
  EXPECT_EQ(m["operator"], "person");
  const json side = read_json(dir / "trials" / "000.json");
  EXPECT_EQ(side["status"], "done");
  EXPECT_EQ(side["subject"], "S1");
  EXPECT_EQ(side["ended_by"], "laps");
  EXPECT_EQ(side["seed"], 0) << "a person has no seed";
  EXPECT_TRUE(side["operator_params"].empty()) << side.dump();
  // The press at 0.5 s (the first sample's clock) starts the trial.
  EXPECT_GT(side["t_end"].get<double>(), side["t_start"].get<double>());
  // Nothing personal but the id: every key of the sidecar is one of the
  // format's (docs/study.md, "Sidecar").
  const std::set<std::string> format = {"format", "study", "subject", "condition", "trial",
                                        "order_position", "seed", "status", "ended_by",
                                        "t_start", "t_end", "fixture_curve", "bag",
                                        "operator_params", "laps"};
  for (const auto& [key, value] : side.items()) EXPECT_TRUE(format.count(key)) << key;
}

TEST(StudyRun, TheExplorationRunsOnceAndItsModelsAreTheExploredCondition) {
  TempDir t;
  // explore.vfx (sections 3-4, simulated time) saves the updated surface
  // and path; the fixture condition takes them.
  const fs::path study = variant(
      t, "explored.vfx",
      {{"condition fixed = condition(mode: guided)",
        "condition fixed = condition(mode: guided, models: explored)"},
       {"subjects: 2, trials: 2", "subjects: 1, trials: 1"},
       {"operator: sim,", "operator: sim, explore: \"" +
                              (fs::path(VFIX_SOURCE_DIR) / "scripts/explore.vfx").string() + "\","}});
  const fs::path out = t.path() / "run";
  const test::Result r = test::run("study run " + q(study) + " --out " + q(out));
  ASSERT_EQ(r.code, 0) << r.out << read(out / "explore/explore.log");
  EXPECT_NE(r.out.find("exploring with"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(out / "explore/surface.ply"));
  EXPECT_TRUE(fs::exists(out / "explore/path.csv"));
  EXPECT_TRUE(fs::exists(out / "explore/explore.bag"));
  const json report = read_json(out / "explore/report.json");
  EXPECT_TRUE(report.contains("loop")) << report.dump().substr(0, 400);
  const json m = read_json(out / "study.json");
  EXPECT_EQ(m["explored_models"], fs::absolute(out / "explore").string());
  EXPECT_EQ(m["conditions"][1]["fixture_curve"], fs::absolute(out / "explore/path.csv").string());
  const json s = read_json(out / "trials/001.json");
  EXPECT_EQ(s["condition"], "fixed");
  EXPECT_EQ(s["status"], "done");
  EXPECT_EQ(s["fixture_curve"], fs::absolute(out / "explore/path.csv").string());
  EXPECT_EQ(read_json(out / "trials/000.json")["fixture_curve"], "");
  // Resumed, the exploration is not run again.
  const test::Result again = test::run("study run " + q(study) + " --out " + q(out) + " --resume");
  EXPECT_EQ(again.code, 0) << again.out;
  EXPECT_EQ(again.out.find("exploring with"), std::string::npos) << again.out;
  EXPECT_NE(again.out.find("0 done, 0 failed, 2 skipped"), std::string::npos) << again.out;
}

// The pid of `vfix study trial DIR K`, or -1.
pid_t find_trial(const fs::path& dir, const std::string& k) {
  const std::string want = std::string("study") + '\0' + "trial" + '\0' + dir.string() + '\0' + k;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string cmd = read(e.path() / "cmdline");
    if (cmd.find(want) != std::string::npos) return static_cast<pid_t>(std::stol(name));
  }
  return -1;
}

TEST(StudyRun, AKilledTrialFailsAndTheStudyGoesOn) {
  TempDir t;
  // Two subjects, one trial each, of many laps: each runs to a 40 s time
  // limit (a couple of seconds of wall clock), time to find and kill it.
  const fs::path study = variant(t, "slow.vfx",
                                 {{"trials: 2, conditions: (none, fixed)", "trials: 1, conditions: (none)"},
                                  {"laps: 1", "laps: 100"},
                                  {"time_limit: 5 s", "time_limit: 40 s"}});
  const fs::path out = t.path() / "run";
  const std::string cmd = std::string(VFIX_BINARY) + " study run " + q(study) + " --out " + q(out) +
                          " > " + q(t.path() / "run.log") + " 2>&1";
  const pid_t parent = ::fork();
  ASSERT_GE(parent, 0);
  if (parent == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Wait for trial 000's child to be running with its sidecar written.
  pid_t child = -1;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (std::chrono::steady_clock::now() < deadline) {
    child = find_trial(out, "0");
    if (child > 0 && fs::exists(out / "trials/000.json") &&
        read(out / "trials/000.json").find("\"running\"") != std::string::npos)
      break;
    child = -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_GT(child, 0) << "trial 000 was not found running\n" << read(t.path() / "run.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // mid-trial
  ASSERT_EQ(::kill(child, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(parent, &status, 0), parent);
  const std::string log = read(t.path() / "run.log");
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1) << log;  // a failed trial: exit 1, after the others
  EXPECT_NE(log.find("trial 000 failed (signal 9 (SIGKILL))"), std::string::npos) << log;
  EXPECT_NE(log.find("1 done, 1 failed"), std::string::npos) << log;
  const json m = read_json(out / "study.json");
  EXPECT_EQ(m["trials"][0]["status"], "failed");
  EXPECT_EQ(m["trials"][1]["status"], "done");
  // The killed trial's sidecar is as the crash left it; the other ended by
  // its time limit.
  EXPECT_EQ(read_json(out / "trials/000.json")["status"], "running");
  const json s1 = read_json(out / "trials/001.json");
  EXPECT_EQ(s1["status"], "done");
  EXPECT_EQ(s1["ended_by"], "time_limit");
  EXPECT_NEAR(s1["t_end"].get<double>(), 0.2 + 40, 2e-3);
}

}  // namespace
}  // namespace vfix
