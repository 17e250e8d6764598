// `vfix explore info|export` on a closed bag, a recovered one and a broken
// one: the summary, the CSV, and the exit status (0 done, 1 refused, 2 usage).
#include <gtest/gtest.h>

#include "record/bag_writer.hpp"
#include "record_support.hpp"

namespace vfix::record::test {
namespace {

void write(const std::filesystem::path& p, std::size_t n, bool close) {
  BagWriter w;
  std::string error;
  ASSERT_TRUE(w.open(p, &error)) << error;
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_TRUE(w.add(sample_at(i, 5.0 + 0.001 * static_cast<double>(i)), &error)) << error;
    if (i % 50 == 49) {
      ASSERT_TRUE(w.flush(&error)) << error;
    }
  }
  if (close) {
    ASSERT_TRUE(w.close(&error)) << error;
  }
}

std::string vfix() { return VFIX_BINARY; }

TEST(ExploreCli, InfoSaysIndexedOrRecoveredAndCounts) {
  ScratchDir dir;
  write(dir / "closed.bag", 200, true);
  write(dir / "open.bag", 130, false);
  std::string out;
  ASSERT_EQ(run_command(vfix() + " explore info " + (dir / "closed.bag").string(), &out), 0) << out;
  EXPECT_NE(out.find("indexed (closed)"), std::string::npos) << out;
  EXPECT_NE(out.find("samples   200"), std::string::npos) << out;
  EXPECT_NE(out.find("duration  0.199 s"), std::string::npos) << out;
  EXPECT_NE(out.find("contact   60.0 %"), std::string::npos) << out;
  ASSERT_EQ(run_command(vfix() + " explore info " + (dir / "open.bag").string(), &out), 0) << out;
  EXPECT_NE(out.find("recovered"), std::string::npos) << out;
  EXPECT_NE(out.find("samples   100"), std::string::npos) << out;
  ASSERT_EQ(run_command(vfix() + " explore info --json " + (dir / "open.bag").string(), &out), 0) << out;
  EXPECT_NE(out.find("\"indexed\": false"), std::string::npos) << out;
}

TEST(ExploreCli, ExportWritesTheCsv) {
  ScratchDir dir;
  write(dir / "b.bag", 120, true);
  std::string out;
  const auto csv = dir / "b.csv";
  ASSERT_EQ(run_command(vfix() + " explore export " + (dir / "b.bag").string() + " --csv " + csv.string(), &out), 0)
      << out;
  EXPECT_NE(out.find("120 samples"), std::string::npos) << out;
  const auto bytes = file_bytes(csv);
  EXPECT_EQ(std::count(bytes.begin(), bytes.end(), '\n'), 121);
}

TEST(ExploreCli, RefusalsAndUsage) {
  ScratchDir dir;
  std::string out;
  write_bytes(dir / "junk.bag", {'n', 'o', 'p', 'e'});
  EXPECT_EQ(run_command(vfix() + " explore info " + (dir / "junk.bag").string(), &out), 1) << out;
  EXPECT_NE(out.find("junk.bag: byte 0: expected '#ROSBAG V2.0'"), std::string::npos) << out;
  EXPECT_EQ(run_command(vfix() + " explore export " + (dir / "junk.bag").string(), &out), 2) << out;
  EXPECT_NE(out.find("--csv"), std::string::npos) << out;
  EXPECT_EQ(run_command(vfix() + " explore frobnicate x.bag", &out), 2) << out;
  EXPECT_EQ(run_command(vfix() + " explore --help", &out), 0) << out;
  EXPECT_NE(out.find("info BAG"), std::string::npos) << out;
}

}  // namespace
}  // namespace vfix::record::test
