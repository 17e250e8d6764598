// `--watch`'s file poll (cli/source_watch.hpp): a change is reported once,
// after it has held still for one poll.
#include <gtest/gtest.h>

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

}  // namespace
