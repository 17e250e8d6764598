// `vfix run SCRIPT --watch`: the script edited under the running scene
// (a parameter: reloaded as a new generation) and then broken (refused, its
// error printed, the scene running on). Its own executable, labelled
// concurrency: the TSan preset runs the `vfix` it builds, whose exit code
// is 66 if ThreadSanitizer saw a race in the reload (the rules' thread
// stopped and restarted, the swap, the old generation destroyed).
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <sys/wait.h>
#include <thread>

#include "run_vfix.hpp"
#include "script_files.hpp"

namespace {

using namespace vfix::test;

// Runs `vfix args`, calling `on_line` with each line of its output as it
// comes (stdout and stderr together), so that a test can act on what the
// run says instead of guessing how long it takes to start under a sanitizer
// on a loaded machine.
Result run_streaming(const std::string& args, const std::function<void(const std::string&)>& on_line) {
  const std::string cmd = std::string(VFIX_BINARY) + " " + args + " 2>&1";
  Result r{-1, {}};
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p) != nullptr) {
    r.out += buf.data();
    on_line(buf.data());
  }
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// --watch: a parameter changed once the run watches is reloaded; a broken
// script written once that reload is done is refused with its error
// printed, the scene running on.
TEST(VfixRunScript, WatchAppliesAnEditAndRefusesABrokenOne) {
  const fs::path s = scratch_copy("model_mediated.vfx", "watched.vfx");
  const std::string original = read(s);
  int step = 0;
  const Result r = run_streaming(
      "run --no-rt --json --watch --seconds 6 " + s.string(), [&](const std::string& line) {
        if (step == 0 && line.find("for changes") != std::string::npos) {
          write(s, replaced(original, "force: 0.7 N)", "force: 0.5 N)"));
          step = 1;
        } else if (step == 1 && line.find("reloaded (generation 2)") != std::string::npos) {
          write(s, replaced(original, "model_mediated(", "model_mediatd("));
          step = 2;
        }
      });
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(step, 2) << r.out;
  EXPECT_EQ(json_number(r.out, "applied"), 1) << r.out;
  EXPECT_EQ(json_number(r.out, "refused"), 1) << r.out;
  EXPECT_NE(r.out.find("model_mediatd"), std::string::npos) << "the error, printed:\n" << r.out;
  EXPECT_NE(r.out.find("not reloaded, the running scene continues"), std::string::npos) << r.out;
}

}  // namespace
