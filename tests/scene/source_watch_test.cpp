// `--watch`'s file poll (cli/source_watch.hpp): a change is reported once,
// after it has held still for one poll.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "cli/source_watch.hpp"

namespace {

namespace fs = std::filesystem;

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::trunc) << text;
}

TEST(SourceWatch, AChangeIsReportedOnceItHoldsStill) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("vfix-watch-" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path a = dir / "a.vfx", b = dir / "b.vfx";
  write(a, "rate 1 kHz\n");
  write(b, "ramp 0.5 s\n");
  vfix::cli::SourceWatch watch({a, b});
  EXPECT_FALSE(watch.poll());

  write(b, "ramp 0.25 s\n");
  EXPECT_FALSE(watch.poll()) << "seen once: may still be being written";
  EXPECT_TRUE(watch.poll()) << "unchanged since: reported";
  EXPECT_FALSE(watch.poll()) << "reported once";

  write(a, "rate 2 kHz\n");
  EXPECT_FALSE(watch.poll());
  write(a, "rate 2 kHz # still typing\n");
  EXPECT_FALSE(watch.poll()) << "changed again since the last poll";
  EXPECT_TRUE(watch.poll());

  fs::remove(a);  // an editor replacing the file
  EXPECT_FALSE(watch.poll());
  EXPECT_TRUE(watch.poll()) << "gone is a change too (the compiler says it is missing)";
  write(a, "rate 1 kHz\n");
  EXPECT_FALSE(watch.poll());
  EXPECT_TRUE(watch.poll());
  fs::remove_all(dir);
}

// An edit made after the compile began (while the scene was being built,
// before the watch was set up) is not taken as already seen.
TEST(SourceWatch, AnEditDuringTheCompileIsReported) {
  const fs::path dir =
      fs::path(::testing::TempDir()) / ("vfix-watch-read-at-" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path a = dir / "a.vfx", b = dir / "b.vfx";
  write(a, "rate 1 kHz\n");
  write(b, "ramp 0.5 s\n");
  // Written before the compile: seen. The clock the kernel stamps files
  // with is coarse (a tick): step past it before taking the compile's time.
  const auto before = fs::last_write_time(a);
  auto read_at = fs::file_time_type::clock::now();
  while (read_at <= before + std::chrono::milliseconds(20)) {
    usleep(5000);  // time has to pass here, not a thread to finish
    read_at = fs::file_time_type::clock::now();
  }
  // During the compile. The kernel stamps with a clock a tick coarser than
  // read_at's: rewrite until the stamp is past read_at (what a real edit
  // after the compile began has), instead of sleeping and hoping it is.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  do {
    write(b, "ramp 0.25 s\n");
  } while (fs::last_write_time(b) <= read_at && std::chrono::steady_clock::now() < deadline &&
           usleep(1000) == 0);
  ASSERT_GT(fs::last_write_time(b), read_at) << "the file's time never passed the compile's in 10 s";
  vfix::cli::SourceWatch watch;
  watch.reset({a, b}, read_at);
  EXPECT_FALSE(watch.poll()) << "seen once";
  EXPECT_TRUE(watch.poll()) << "b changed after the compile began";
  EXPECT_FALSE(watch.poll());
  fs::remove_all(dir);
}

}  // namespace
