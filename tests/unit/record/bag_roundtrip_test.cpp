// BagWriter -> read_bag: a closed bag comes back indexed and exact (time to
// the nanosecond a ROS stamp holds); a writer that never closed leaves an
// unindexed bag holding exactly what it flushed. The same bags read by
// python3-rosbag, and exported as CSV.
#include <gtest/gtest.h>

#include <cstring>

#include "record/bag_format.hpp"
#include "record/bag_reader.hpp"
#include "record/bag_writer.hpp"
#include "record/csv_export.hpp"
#include "record/ros_messages.hpp"
#include "record_support.hpp"

namespace vfix::record::test {
namespace {

void expect_same(const ExplorationSample& got, const ExplorationSample& want, std::size_t i) {
  SCOPED_TRACE("sample " + std::to_string(i));
  EXPECT_NEAR(got.t, want.t, 1e-9);
  EXPECT_EQ(got.tool_position_W, want.tool_position_W);
  EXPECT_EQ(got.tool_orientation_W, want.tool_orientation_W);
  EXPECT_EQ(got.in_contact, want.in_contact);
  EXPECT_EQ(got.contact_W, want.contact_W);
  EXPECT_EQ(got.normal_W, want.normal_W);
  EXPECT_EQ(got.force_W, want.force_W);
}

// Writes n samples at 1 kHz from t0, flushing every `per_flush`; closes
// unless told not to.
std::vector<ExplorationSample> write_bag(const std::filesystem::path& p, std::size_t n,
                                         std::size_t per_flush, bool close, double t0 = 1234.5) {
  std::vector<ExplorationSample> written;
  BagWriter w;
  std::string error;
  EXPECT_TRUE(w.open(p, &error)) << error;
  for (std::size_t i = 0; i < n; ++i) {
    const auto s = sample_at(i, t0 + 0.001 * static_cast<double>(i));
    EXPECT_TRUE(w.add(s, &error)) << error;
    written.push_back(as_read(s));
    if ((i + 1) % per_flush == 0) {
      EXPECT_TRUE(w.flush(&error)) << error;
    }
  }
  if (close) {
    EXPECT_TRUE(w.close(&error)) << error;
  }
  return written;
}

TEST(RosTime, RoundsToTheNearestNanosecondAndCarries) {
  EXPECT_EQ(ros_time(0.9999999999), (RosTime{1, 0}));
  EXPECT_EQ(ros_time(1.5), (RosTime{1, 500000000}));
  EXPECT_EQ(ros_time(0.0), (RosTime{0, 0}));
  EXPECT_FALSE(ros_time(-1e-3));
  EXPECT_FALSE(ros_time(std::nan("")));
  EXPECT_FALSE(ros_time(5e9));
}

TEST(BagRoundTrip, ClosedBagReadsBackIndexedAndExact) {
  ScratchDir dir;
  const auto p = dir / "closed.bag";
  const auto want = write_bag(p, 1000, 50, true);
  BagReadError error;
  const auto bag = read_bag(p, &error);
  ASSERT_TRUE(bag) << error.text();
  EXPECT_TRUE(bag->indexed);
  EXPECT_FALSE(bag->truncated_tail);
  EXPECT_EQ(bag->chunks, 20u);
  ASSERT_EQ(bag->samples.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) expect_same(bag->samples[i], want[i], i);
}

TEST(BagRoundTrip, HeaderRecordIsPaddedTo4096Bytes) {
  ScratchDir dir;
  const auto p = dir / "h.bag";
  write_bag(p, 3, 3, true);
  const auto b = file_bytes(p);
  ASSERT_GT(b.size(), kFirstRecordOffset);
  uint32_t header_len = 0, data_len = 0;
  std::memcpy(&header_len, b.data() + 13, 4);
  std::memcpy(&data_len, b.data() + 17 + header_len, 4);
  EXPECT_EQ(header_len + data_len, 4096u);
  EXPECT_EQ(std::string(b.begin(), b.begin() + 13), "#ROSBAG V2.0\n");
}

TEST(BagRoundTrip, UnclosedWriterLeavesExactlyWhatItFlushed) {
  ScratchDir dir;
  const auto p = dir / "unclosed.bag";
  // 130 samples, flushed every 50: the last 30 were never written.
  const auto want = write_bag(p, 130, 50, false);
  BagReadError error;
  const auto bag = read_bag(p, &error);
  ASSERT_TRUE(bag) << error.text();
  EXPECT_FALSE(bag->indexed);
  EXPECT_FALSE(bag->truncated_tail);
  ASSERT_EQ(bag->samples.size(), 100u);
  for (std::size_t i = 0; i < 100; ++i) expect_same(bag->samples[i], want[i], i);
}

TEST(BagRoundTrip, UnindexedBagCutAtAnyByteRecoversTheWholeFlushesBeforeTheCut) {
  ScratchDir dir;
  const auto p = dir / "cut.bag";
  write_bag(p, 30, 10, false);
  const auto full = file_bytes(p);
  // Where each flush ends: read the whole file's prefix at every length.
  std::size_t last = 0, changes = 0;
  for (std::size_t len = kFirstRecordOffset; len <= full.size(); ++len) {
    BagReadError error;
    const auto bag = parse_bag(std::span(full.data(), len), "cut.bag", &error);
    ASSERT_TRUE(bag) << "cut at " << len << ": " << error.text();
    const std::size_t n = bag->samples.size();
    ASSERT_EQ(n % 10, 0u) << "cut at " << len << ": only whole flushes count";
    ASSERT_GE(n, last) << "cut at " << len;
    if (n != last) ++changes;
    last = n;
    EXPECT_EQ(bag->truncated_tail, len != bag->used_bytes);
  }
  EXPECT_EQ(last, 30u);
  EXPECT_EQ(changes, 3u);
}

TEST(BagRoundTrip, RejectsATimeThatIsNoRosTime) {
  ScratchDir dir;
  BagWriter w;
  std::string error;
  ASSERT_TRUE(w.open(dir / "t.bag", &error)) << error;
  EXPECT_FALSE(w.add(sample_at(0, -1.0), &error));
  EXPECT_NE(error.find("not a ROS time"), std::string::npos) << error;
  EXPECT_EQ(w.samples(), 0u);
}

TEST(BagRoundTrip, OpenNamesTheFileItCannotCreate) {
  BagWriter w;
  std::string error;
  EXPECT_FALSE(w.open("/nonexistent-dir/x.bag", &error));
  EXPECT_NE(error.find("/nonexistent-dir/x.bag"), std::string::npos) << error;
}

TEST(CsvExport, OneRowPerSampleWithUnitsInTheHeader) {
  ScratchDir dir;
  const auto p = dir / "c.bag";
  const auto want = write_bag(p, 25, 10, true);
  std::string error;
  const auto done = export_csv(p, dir / "c.csv", &error);
  ASSERT_TRUE(done) << error;
  EXPECT_EQ(done->bag.samples.size(), 25u);
  std::ifstream in(dir / "c.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, kCsvHeader);
  EXPECT_NE(line.find("t_s,x_m,y_m,z_m"), std::string::npos);
  EXPECT_NE(line.find("fx_N,fy_N,fz_N,in_contact"), std::string::npos);
  std::vector<std::string> rows;
  while (std::getline(in, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 25u);
  // Sample 1 is in contact, sample 7 is not: its contact cells are empty.
  EXPECT_EQ(std::count(rows[1].begin(), rows[1].end(), ','), 17);
  EXPECT_EQ(rows[1].substr(0, 12), "1234.5010000");
  EXPECT_EQ(rows[1].back(), '1');
  EXPECT_NE(rows[7].find(",,,,,,"), std::string::npos) << rows[7];
  EXPECT_EQ(rows[7].back(), '0');
  // Shortest round-trip text: the doubles come back exactly.
  EXPECT_EQ(std::stod(rows[3].substr(rows[3].find(',') + 1)), want[3].tool_position_W[0]);
}

TEST(CsvExport, NamesTheBagItCannotRead) {
  ScratchDir dir;
  std::string error;
  EXPECT_FALSE(export_csv(dir / "missing.bag", dir / "x.csv", &error));
  EXPECT_NE(error.find("missing.bag"), std::string::npos) << error;
}

TEST(RosbagPython, ReadsAClosedBag) {
  const std::string py = python_with_rosbag();
  if (py.empty()) GTEST_SKIP() << "python3-rosbag is not installed (build.sh installs it)";
  ScratchDir dir;
  const auto p = dir / "py.bag";
  write_bag(p, 500, 40, true);
  std::string out;
  const int rc = run_command(py + " " + check_bag_script() + " " + p.string() + " --samples 500", &out);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("OK samples=500 contact=300"), std::string::npos) << out;
}

TEST(RosbagPython, ReindexesAnUnclosedBagAndThenWeReadItIndexed) {
  const std::string py = python_with_rosbag();
  if (py.empty()) GTEST_SKIP() << "python3-rosbag is not installed (build.sh installs it)";
  ScratchDir dir;
  const auto p = dir / "unclosed.bag";
  const auto want = write_bag(p, 130, 50, false);
  std::string out;
  const int rc =
      run_command(py + " " + check_bag_script() + " " + p.string() + " --reindex --samples 100", &out);
  EXPECT_EQ(rc, 0) << out;
  BagReadError error;
  const auto bag = read_bag(p, &error);
  ASSERT_TRUE(bag) << error.text();
  EXPECT_TRUE(bag->indexed) << "rosbag's reindex wrote the index";
  ASSERT_EQ(bag->samples.size(), 100u);
  for (std::size_t i = 0; i < 100; ++i) expect_same(bag->samples[i], want[i], i);
}

}  // namespace
}  // namespace vfix::record::test
