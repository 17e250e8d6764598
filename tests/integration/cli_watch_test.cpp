// `vfix run SCRIPT --watch`: the script edited under the running scene
// (a parameter: reloaded as a new generation) and then broken (refused, its
// error printed, the scene running on). Its own executable, labelled
// concurrency: the TSan preset runs the `vfix` it builds, whose exit code
// is 66 if ThreadSanitizer saw a race in the reload (the rules' thread
// stopped and restarted, the swap, the old generation destroyed).
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>

#include "run_vfix.hpp"
#include "script_files.hpp"

namespace {

using namespace vfix::test;

// --watch: a parameter changed after ~1 s is reloaded; a broken script
// written after ~2 s is refused with its error printed, the scene running on.
TEST(VfixRunScript, WatchAppliesAnEditAndRefusesABrokenOne) {
  const fs::path s = scratch_copy("model_mediated.vfx", "watched.vfx");
  const std::string original = read(s);
  Result r;
  std::thread vfix([&] { r = run("run --no-rt --json --watch --seconds 4 " + s.string()); });
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  write(s, replaced(original, "force: 0.7 N)", "force: 0.5 N)"));
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  write(s, replaced(original, "model_mediated(", "model_mediatd("));
  vfix.join();
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(json_number(r.out, "applied"), 1) << r.out;
  EXPECT_EQ(json_number(r.out, "refused"), 1) << r.out;
  EXPECT_NE(r.out.find("model_mediatd"), std::string::npos) << "the error, printed:\n" << r.out;
  EXPECT_NE(r.out.find("reloaded (generation 2)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("not reloaded, the running scene continues"), std::string::npos) << r.out;
}

}  // namespace
