// `vfix check SCRIPT` and `vfix run SCRIPT` as a user runs them: exit codes,
// the summary, every example script running, the demo's rules firing
// (--watch: cli_watch_test.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <ostream>
#include <string>

#include "run_vfix.hpp"
#include "script_files.hpp"

namespace {

using namespace vfix::test;

TEST(VfixCheck, SummarisesTheDemo) {
  const Result r = run("check " + kScripts + "/demo.vfx");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* line :
       {"demo.vfx: ok", "  rate         1000 Hz", "  ramp         0.5 s",
        "  master       sim_master", "  slave        sim_slave", "  surface      mesh ",
        "  tissue       mesh ", "  path         curve ", "  on_surface   surface_following",
        "  on_path      curve_following", "  follow       model_mediated", "      guide: priority",
        "  scan         autonomous_scan", "    fixtures none", "  start        follow",
        "on pedal(\"coag\") in follow -> scan", "on done(scan) -> follow",
        "on force(slave) > 5 N -> free", "on timer(18 s) -> stop"})
    EXPECT_NE(r.out.find(line), std::string::npos) << "'" << line << "' missing in\n" << r.out;
}

TEST(VfixCheck, JsonCarriesTheScene) {
  const Result r = run("check --json " + kScripts + "/demo.vfx");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\"ok\": true"), std::string::npos) << r.out;
  EXPECT_EQ(json_number(r.out, "rate_hz"), 1000) << r.out;
  EXPECT_NE(r.out.find("\"start\": \"follow\""), std::string::npos) << r.out;
}

TEST(VfixCheck, ErrorsExitOneAndAreRendered) {
  const fs::path bad = scratch_copy("model_mediated.vfx", "bad.vfx");
  write(bad, replaced(read(bad), "model_mediated(", "model_mediatd("));
  const Result r = run("check " + bad.string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("bad.vfx:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("error"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("model_mediatd"), std::string::npos) << r.out;
  EXPECT_EQ(run("run --no-rt --seconds 0.5 " + bad.string()).code, 1);
}

// A streamer-only dvrk_mtm cannot see a pedal (a stock sawSocketStreamer
// sends every button as {"Button":null}): a script that waits for one is
// refused at check time, at the rule, saying what to add; with pedal_link
// "ros" it passes. `vfix run` compiles the same way and refuses it too,
// before it opens anything. A simulated master's pedals are unaffected.
TEST(VfixCheck, APedalOnAStreamerOnlyDvrkMtmIsRefusedSayingWhatToAdd) {
  // dvrk_session.vfx reads its coag pedal over ROS 1; on the streamer alone
  // (pedal_link "none") its pedal rule could never fire.
  const std::string rule = "on pedal(\"coag\") in follow -> free\n";
  const fs::path s = scratch_copy("dvrk_session.vfx", "pedal_check.vfx");
  const std::string ros_text = read(s);
  ASSERT_NE(ros_text.find("pedal_link: \"ros\""), std::string::npos) << ros_text;
  ASSERT_NE(ros_text.find(rule), std::string::npos) << ros_text;
  const std::string text = replaced(ros_text, "pedal_link: \"ros\"", "pedal_link: \"none\"");
  write(s, text);
  const std::size_t line = static_cast<std::size_t>(
      std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(text.find(rule)), '\n') + 1);
  const Result r = run("check " + s.string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("pedal_check.vfx:" + std::to_string(line) +
                       ":4: error: device master (dvrk_mtm) refuses pedal(\"coag\")"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("{\"Button\":null}"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("add pedal_link: \"ros\" to the device (the console's /footpedals/coag"),
            std::string::npos)
      << r.out;
  const Result run_it = run("run --no-rt --seconds 0.5 " + s.string());
  EXPECT_EQ(run_it.code, 1) << run_it.out;
  EXPECT_NE(run_it.out.find("add pedal_link"), std::string::npos) << run_it.out;

  write(s, ros_text);
  const Result ros = run("check " + s.string());
  EXPECT_EQ(ros.code, 0) << ros.out;

  // demo.vfx waits for pedal("coag") on sim_master, which has no check.
  EXPECT_EQ(run("check " + kScripts + "/demo.vfx").code, 0);
}

TEST(VfixCheck, UsageErrors) {
  EXPECT_EQ(run("check").code, 2);
  EXPECT_EQ(run("check a.vfx b.vfx").code, 2);
  const Result r = run("run " + kScripts + "/demo.vfx --fixture wall");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("a script and --fixture do not mix"), std::string::npos) << r.out;
  EXPECT_EQ(run("run --watch --fixture wall").code, 2);
  const Result help = run("help");
  EXPECT_NE(help.out.find("check"), std::string::npos) << help.out;
}

// Odd bytes (docs/dsl.md, "Encoding"): check and run report a NUL and go on
// to the errors after it (the report was once printed with "%s" and ended at
// the NUL's echo), show a bare CR as \r, skip a UTF-8 byte order mark and
// name a UTF-16 file.
TEST(VfixCheck, OddBytesAreNamedAndTheReportIsWhole) {
  const fs::path nul = scratch_copy("position_following.vfx", "odd-nul.vfx");
  write(nul, std::string("let a = 1 \0 mm\rlet b = 2 mm\n", 28) + read(nul) +
                 "fixture f = no_such_plugin()\n");
  for (const char* cmd : {"check ", "run --no-rt --seconds 0.5 "}) {
    const Result r = run(cmd + nul.string());
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_NE(r.out.find("odd-nul.vfx:1:11: error: unexpected character U+0000 (a NUL byte)\n"
                         "    1 | let a = 1 \\0 mm\\rlet b = 2 mm\n"),
              std::string::npos)
        << cmd << r.out;
    EXPECT_NE(r.out.find("error: unknown fixture plugin 'no_such_plugin'"), std::string::npos)
        << cmd << r.out;
    EXPECT_NE(r.out.find("2 errors, 1 warning"), std::string::npos) << cmd << r.out;
  }
  const fs::path bom = scratch_copy("position_following.vfx", "odd-bom.vfx");
  write(bom, "\xEF\xBB\xBF" + read(bom));
  EXPECT_EQ(run("check " + bom.string()).code, 0);
  const fs::path wide = bom.parent_path() / "odd-utf16.vfx";
  write(wide, std::string("\xFF\xFEr\0a\0t\0e\0", 10));
  const Result w = run("check " + wide.string());
  EXPECT_EQ(w.code, 1) << w.out;
  EXPECT_NE(w.out.find("odd-utf16.vfx: error: the file is UTF-16 (little-endian); save it as UTF-8"),
            std::string::npos)
      << w.out;
}

TEST(VfixCheck, AnUpdateRunsAfterTheScanAndReportsWhatItDid) {
  const fs::path s = scratch_copy("autonomous_scan.vfx", "update.vfx");
  write(s, replaced(read(s), "on done(scan) -> stop",
                    "on done(scan) -> update(surface, from: scan, method: rigid) -> stop"));
  const Result c = run("check " + s.string());
  EXPECT_EQ(c.code, 0) << c.out;
  // The script's 8 x 4 mm patch gives a few dozen contact points: too few
  // to register, which the update reports (and the model stays as it was),
  // while the run itself goes on to its stop.
  const Result r = run("run --no-rt --sim-time " + s.string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("update(surface) failed: update(surface): the exploration has "),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("a registration needs"), std::string::npos) << r.out;
  // The rule as the report prints it names the method it was given.
  EXPECT_NE(r.out.find("update(surface, from: scan, method: rigid) -> stop"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("updates          0 swapped, 0 refused, 1 failed"), std::string::npos) << r.out;
}

// check's "ok" is a promise (issue 21): it builds the scene as run does,
// short of opening the devices, so what run refuses at once check refuses,
// with the same message (the DSL's, with the source line and a caret).
struct Refusal {
  const char* name;
  const char* from;  // replaced in position_following.vfx by `to`
  const char* to;
  const char* says;  // in the message, after "error: "
};

void PrintTo(const Refusal& r, std::ostream* os) { *os << r.name; }

class CheckRefusesWhatRunRefuses : public ::testing::TestWithParam<Refusal> {};

TEST_P(CheckRefusesWhatRunRefuses, WithRunsMessage) {
  const Refusal& c = GetParam();
  const fs::path s =
      scratch_copy("position_following.vfx", std::string("promise-") + c.name + ".vfx");
  write(s.parent_path() / "garbage.stl", "solid x\n garbage here\nendsolid\n");
  write(s.parent_path() / "two-columns.csv", "x,y,z\n1,2\nfoo,bar,baz\n");
  write(s, replaced(read(s), c.from, c.to));
  const Result check = run("check " + s.string());
  EXPECT_EQ(check.code, 1) << check.out;
  EXPECT_NE(check.out.find(std::string("error: ") + c.says), std::string::npos) << check.out;
  // One summary line, the last, for the compiler's warnings (an unused
  // model) and the build's error together.
  const std::string last = check.out.substr(check.out.rfind('\n', check.out.size() - 2) + 1);
  EXPECT_TRUE(last == "1 error\n" || last == "1 error, 1 warning\n") << check.out;
  EXPECT_EQ(check.out.find(" warning\n"), check.out.rfind(" warning\n")) << check.out;
  EXPECT_EQ(check.out.find(": ok"), std::string::npos) << check.out;
  const Result started = run("run --no-rt --guardian off --seconds 0.5 " + s.string());
  EXPECT_EQ(started.code, 1) << started.out;
  EXPECT_EQ(started.out, check.out);
}

INSTANTIATE_TEST_SUITE_P(
    Promise, CheckRefusesWhatRunRefuses,
    ::testing::Values(
        Refusal{"mesh", "device slave",
                "model bad = mesh(\"garbage.stl\", units: mm)\ndevice slave", "model 'bad': "},
        Refusal{"curve", "device slave",
                "curve bad = curve(\"two-columns.csv\", units: mm)\ndevice slave",
                "curve 'bad': "},
        Refusal{"trajectory", "trajectory: \"circle\"", "trajectory: \"zigzag\"",
                "master sim_master: device 'sim_master' could not be created: sim_master: "
                "trajectory 'zigzag' is not one of hold, line, circle, press, follow"},
        Refusal{"choice", "sim_slave(", "sim_slave(contact_model: \"soft\", ",
                "slave sim_slave: device 'sim_slave' could not be created: sim_slave: "
                "contact_model is 'soft'; expected \"linear\" or \"hertz\""}),
    [](const ::testing::TestParamInfo<Refusal>& i) { return std::string(i.param.name); });

// The refusal's place is the DSL's: the line, the caret under the call,
// and --json carries it as a diagnostic.
TEST(VfixCheck, ARefusedMeshIsADiagnosticAtTheCall) {
  const fs::path s = scratch_copy("position_following.vfx", "promise-place.vfx");
  write(s.parent_path() / "garbage.stl", "solid x\n garbage here\nendsolid\n");
  const std::string text = read(s);
  write(s, text + "model bad = mesh(\"garbage.stl\", units: mm)\n");
  const std::string line = std::to_string(std::count(text.begin(), text.end(), '\n') + 1);
  const Result r = run("check " + s.string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("promise-place.vfx:" + line + ":13: error: model 'bad': " +
                       (s.parent_path() / "garbage.stl").string() +
                       ":line 2: expected 'facet' or 'endsolid', found 'garbage'\n"
                       "    " + line + " | model bad = mesh(\"garbage.stl\", units: mm)\n"
                       "    " + std::string(line.size(), ' ') + " |             ^~~~\n"),
            std::string::npos)
      << r.out;
  const Result j = run("check --json " + s.string());
  EXPECT_EQ(j.code, 1) << j.out;
  EXPECT_NE(j.out.find("\"ok\": false"), std::string::npos) << j.out;
  EXPECT_NE(j.out.find("\"summary\": \"model 'bad': "), std::string::npos) << j.out;
  EXPECT_EQ(json_number(j.out, "errors"), 1) << j.out;
}

// The `simulate` stand-ins are what `run --simulate` creates: check
// creates them too, and refuses what run would.
TEST(VfixCheck, TheStandInsAreCreatedToo) {
  const fs::path s = scratch_copy("dvrk_session.vfx", "promise-standin.vfx");
  write(s, replaced(read(s), "simulate master = sim_master(trajectory: \"circle\"",
                    "simulate master = sim_master(trajectory: \"zigzag\""));
  const Result check = run("check " + s.string());
  EXPECT_EQ(check.code, 1) << check.out;
  EXPECT_NE(check.out.find("trajectory 'zigzag' is not one of"), std::string::npos) << check.out;
  const Result started = run("run --no-rt --guardian off --seconds 0.5 --simulate " + s.string());
  EXPECT_EQ(started.code, 1) << started.out;
  EXPECT_NE(started.out.find(check.out), std::string::npos) << started.out;
}

// A script check passes starts: the demo, checked, then run briefly.
TEST(VfixCheck, TheDemoCheckPassesStarts) {
  const Result c = run("check " + kScripts + "/demo.vfx");
  ASSERT_EQ(c.code, 0) << c.out;
  const Result r = run("run --no-rt --guardian off --json --seconds 0.3 " + kScripts + "/demo.vfx");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_GT(json_number(r.out, "ticks"), 0) << r.out;
}

// check opens no device: the dVRK session, whose MTM and slave do not
// exist here, passes at once, though configuring would wait for each peer
// for its connect_timeout (20 s here) and then fail.
TEST(VfixCheck, NetworkedDevicesAreCreatedNotOpened) {
  const fs::path s = scratch_copy("dvrk_session.vfx", "promise-dvrk.vfx");
  std::string text = read(s);
  text = replaced(text, "dvrk_mtm(", "dvrk_mtm(connect_timeout: 20 s, ");
  text = replaced(text, "cartesian_slave(", "cartesian_slave(connect_timeout: 10 s, ");
  write(s, text);
  const auto t0 = std::chrono::steady_clock::now();
  const Result r = run("check " + s.string());
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_LT(took, 8.0) << r.out;
}

class EachScript : public ::testing::TestWithParam<const char*> {};

TEST_P(EachScript, RunsTwoSeconds) {
  const Result r =
      run(std::string("run --no-rt --json --seconds 2 ") + kScripts + "/" + GetParam());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_GT(json_number(r.out, "ticks"), 1000) << r.out;
  EXPECT_EQ(json_number(r.out, "outputs_refused"), 0) << r.out;
  EXPECT_NE(r.out.find("\"script\": "), std::string::npos) << r.out;
}

INSTANTIATE_TEST_SUITE_P(Examples, EachScript,
                         ::testing::Values("demo.vfx", "autonomous_scan.vfx", "force_bias.vfx",
                                           "model_mediated.vfx", "palpation_overlay.vfx",
                                           "position_following.vfx", "surface_and_curve.vfx"));

// The demo with the operator's pedal at 0.5 s instead of 4 s: the pedal rule
// fires once and the scan is entered. The 5 N safety net is not asserted:
// on a machine loaded enough for the loop to skip deadlines, the slave's
// measured force has passed 5 N (6.9 N seen) within 2 s of model-mediated
// telemanipulation, where it peaks at 3.5 N on a quiet one.
TEST(VfixRunScript, TheDemosPedalStartsTheScan) {
  const fs::path s = scratch_copy("demo.vfx", "demo-early.vfx");
  write(s, replaced(read(s), "press_at: 4 s", "press_at: 0.5 s"));
  const Result r = run("run --no-rt --seconds 3 " + s.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("on pedal(\"coag\") in follow -> scan: fired 1"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("modes entered    follow at "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(", scan at "), std::string::npos) << r.out;
}

}  // namespace
