// `vfix explore info|export` on a closed bag, a recovered one and a broken
// one: the summary, the CSV, and the exit status (0 done, 1 refused, 2 usage).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>

#include "record/bag_format.hpp"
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

// The data length of the `n`th chunk of an unclosed bag written by write()
// made 4 GB, and the file cut 100 bytes into that chunk's data.
void declare_4gb_in_chunk(const std::filesystem::path& p, int n) {
  auto b = file_bytes(p);
  std::size_t at = kFirstRecordOffset;
  for (int seen = 0;;) {
    ASSERT_LE(at + 8, b.size()) << "no chunk " << n;
    uint32_t header_len = 0, data_len = 0;
    std::memcpy(&header_len, b.data() + at, 4);
    const std::size_t data_len_at = at + 4 + header_len;
    std::memcpy(&data_len, b.data() + data_len_at, 4);
    const std::string header(b.begin() + static_cast<std::ptrdiff_t>(at + 4),
                             b.begin() + static_cast<std::ptrdiff_t>(data_len_at));
    if (header.find(std::string("op=\x05", 4)) != std::string::npos && seen++ == n) {
      const uint32_t huge = 0xffffffffu;
      std::memcpy(b.data() + data_len_at, &huge, 4);
      b.resize(data_len_at + 4 + 100);
      write_bytes(p, b);
      return;
    }
    at = data_len_at + 4 + data_len;
  }
}

TEST(ExploreCli, ABagWithNoReadableSampleExitsOne) {
  ScratchDir dir;
  const auto p = dir / "only.bag";
  write(p, 100, false);
  declare_4gb_in_chunk(p, 0);
  std::string out;
  EXPECT_EQ(run_command(vfix() + " explore info " + p.string(), &out), 1) << out;
  const std::string want = p.string() + ": byte " + std::to_string(kFirstRecordOffset) +
                           ": no readable sample (expected at least one whole flush: a chunk and "
                           "its index data): a chunk record's data (4294967295 bytes) runs past "
                           "the end of the file";
  EXPECT_NE(out.find(want), std::string::npos) << out;
  EXPECT_EQ(run_command(vfix() + " explore export " + p.string() + " --csv " +
                            (dir / "o.csv").string(), &out),
            1)
      << out;
  EXPECT_NE(out.find(want), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(dir / "o.csv")) << "nothing to write, nothing written";
}

TEST(ExploreCli, ABagCutAfterSomeFlushesWarnsAndExitsZero) {
  ScratchDir dir;
  const auto p = dir / "cut.bag";
  write(p, 100, false);  // flushes of 50
  declare_4gb_in_chunk(p, 1);
  std::string out;
  ASSERT_EQ(run_command(vfix() + " explore info " + p.string(), &out), 0) << out;
  EXPECT_NE(out.find("samples   50"), std::string::npos) << out;
  EXPECT_NE(out.find("vfix explore info: warning: " + p.string() + ": read 50 samples (1 whole "
                     "chunk, to byte "),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("is truncated: a chunk record's data (4294967295 bytes) runs past the end of "
                     "the file"),
            std::string::npos)
      << out;
  ASSERT_EQ(run_command(vfix() + " explore info --json " + p.string(), &out), 0) << out;
  EXPECT_NE(out.find("\"truncated_tail\": true"), std::string::npos) << out;
  EXPECT_NE(out.find("\"truncation\": \"a chunk record's data (4294967295 bytes)"), std::string::npos)
      << out;
  const auto csv = dir / "cut.csv";
  ASSERT_EQ(run_command(vfix() + " explore export " + p.string() + " --csv " + csv.string(), &out), 0)
      << out;
  EXPECT_NE(out.find("vfix explore export: warning: "), std::string::npos) << out;
  const auto bytes = file_bytes(csv);
  EXPECT_EQ(std::count(bytes.begin(), bytes.end(), '\n'), 51);
}

// `vfix run --record` without a script: no behaviour, so every reading is
// of "no mode" (~0u), which the exploration log's drain once took for its
// "no stream yet" and aborted on (std::out_of_range from map::at).
TEST(ExploreCli, RunRecordWithoutAScriptRecordsEveryTick) {
  ScratchDir dir;
  const auto p = dir / "run.bag";
  std::string out;
  ASSERT_EQ(run_command(vfix() + " run --no-rt --sim-time --seconds 0.2 --record " + p.string(), &out),
            0)
      << out;
  EXPECT_EQ(out.find("out_of_range"), std::string::npos) << out;
  ASSERT_EQ(run_command(vfix() + " explore info " + p.string(), &out), 0) << out;
  EXPECT_NE(out.find("indexed (closed)"), std::string::npos) << out;
  EXPECT_NE(out.find("samples   200"), std::string::npos) << out;
}

}  // namespace
}  // namespace vfix::record::test
