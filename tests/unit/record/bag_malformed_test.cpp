// Malformed bags are refused with the file, the byte offset and what was
// expected there; truncation of a closed bag is an error, of an unclosed
// one a clean stop (bag_roundtrip_test cuts one at every byte).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>

#include "record/bag_format.hpp"
#include "record/bag_reader.hpp"
#include "record/bag_writer.hpp"
#include "record_support.hpp"

namespace vfix::record::test {
namespace {

class BagMalformed : public ::testing::Test {
 protected:
  void SetUp() override {
    closed_ = make(true);
    unclosed_ = make(false);
  }
  std::vector<uint8_t> make(bool close) {
    const auto p = dir_ / (close ? "closed.bag" : "unclosed.bag");
    BagWriter w;
    std::string error;
    EXPECT_TRUE(w.open(p, &error)) << error;
    for (std::size_t i = 0; i < 20; ++i) {
      EXPECT_TRUE(w.add(sample_at(i, 10 + 0.001 * static_cast<double>(i)), &error)) << error;
      if (i % 10 == 9) {
        EXPECT_TRUE(w.flush(&error)) << error;
      }
    }
    if (close) {
      EXPECT_TRUE(w.close(&error)) << error;
    }
    return file_bytes(p);
  }
  // The error for these bytes, which must be refused.
  BagReadError refused(const std::vector<uint8_t>& b) {
    BagReadError error;
    const auto bag = parse_bag(b, "bad.bag", &error);
    EXPECT_FALSE(bag) << "accepted, with " << (bag ? bag->samples.size() : 0) << " samples";
    EXPECT_EQ(error.file, "bad.bag");
    EXPECT_EQ(error.text().rfind("bad.bag: byte ", 0), 0u) << error.text();
    return error;
  }
  static std::size_t find(const std::vector<uint8_t>& b, std::string_view s, std::size_t from = 0) {
    const auto it = std::search(b.begin() + static_cast<std::ptrdiff_t>(from), b.end(), s.begin(), s.end());
    EXPECT_NE(it, b.end()) << "no '" << s << "' in the bag";
    return static_cast<std::size_t>(it - b.begin());
  }

  ScratchDir dir_;
  std::vector<uint8_t> closed_, unclosed_;
};

TEST_F(BagMalformed, EmptyAndForeignFilesAreNotBags) {
  const auto e = refused({});
  EXPECT_EQ(e.offset, 0u);
  EXPECT_NE(e.message.find("#ROSBAG V2.0"), std::string::npos) << e.text();
  std::vector<uint8_t> v1(closed_);
  v1[11] = '1';  // "#ROSBAG V1.0"
  EXPECT_NE(refused(v1).message.find("expected '#ROSBAG V2.0'"), std::string::npos);
}

TEST_F(BagMalformed, AFileCutInItsBagHeaderIsRefused) {
  const std::vector<uint8_t> b(closed_.begin(), closed_.begin() + 200);
  const auto e = refused(b);
  EXPECT_EQ(e.offset, kBagMagic.size());
  EXPECT_NE(e.message.find("bag header"), std::string::npos) << e.text();
}

TEST_F(BagMalformed, AClosedBagCutShortIsRefusedNotRecovered) {
  const std::vector<uint8_t> b(closed_.begin(), closed_.end() - 100);
  const auto e = refused(b);
  EXPECT_NE(e.message.find("index"), std::string::npos) << e.text();
}

TEST_F(BagMalformed, AMessageOfTheWrongLengthNamesItsType) {
  auto b = unclosed_;
  // The first tool_pose message: its frame_id length made huge.
  const std::size_t frame = find(b, "world");
  b[frame - 4] = 0xff;
  const auto e = refused(b);
  EXPECT_EQ(e.offset, frame - 4);
  EXPECT_NE(e.message.find("geometry_msgs/PoseStamped: header.frame_id length"), std::string::npos)
      << e.text();
}

TEST_F(BagMalformed, AnotherFrameIsRefused) {
  auto b = closed_;
  const std::size_t frame = find(b, "world");
  b[frame] = 'W';
  EXPECT_NE(refused(b).message.find("frame_id is 'World' (expected 'world')"), std::string::npos);
}

TEST_F(BagMalformed, AWrongMd5sumIsRefusedWithBothSums) {
  auto b = unclosed_;
  const std::size_t md5 = find(b, "md5sum=") + 7;
  b[md5] = b[md5] == '0' ? '1' : '0';
  const auto e = refused(b);
  EXPECT_NE(e.message.find("expected type geometry_msgs/PoseStamped md5sum d3812c3c"), std::string::npos)
      << e.text();
}

TEST_F(BagMalformed, ACompressedChunkIsRefusedWithTheWayOut) {
  auto b = unclosed_;
  const std::size_t c = find(b, "compression=none") + 12;
  std::memcpy(b.data() + c, "lz4 ", 4);
  const auto e = refused(b);
  EXPECT_NE(e.message.find("chunk compression 'lz4 '"), std::string::npos) << e.text();
  EXPECT_NE(e.message.find("rosbag decompress"), std::string::npos) << e.text();
}

TEST_F(BagMalformed, AFieldWithoutEqualsSignIsRefused) {
  auto b = unclosed_;
  const std::size_t op = find(b, "op=", kFirstRecordOffset);
  b[op + 2] = '_';
  const auto e = refused(b);
  EXPECT_EQ(e.offset, op);
  EXPECT_NE(e.message.find("expected a field 'name=value'"), std::string::npos) << e.text();
}

TEST_F(BagMalformed, AnUnknownRecordInAChunkIsRefused) {
  auto b = unclosed_;
  // The first record in the first chunk is a connection (op 0x07).
  const std::size_t op = find(b, std::string_view("op=\x07", 4), kFirstRecordOffset);
  b[op + 3] = 0x09;
  const auto e = refused(b);
  EXPECT_NE(e.message.find("in a chunk: expected a message data or connection record, got op 0x09"),
            std::string::npos)
      << e.text();
}

TEST_F(BagMalformed, AnIndexPosPastTheEndIsRefused) {
  auto b = closed_;
  const std::size_t f = find(b, "index_pos=") + 10;
  const uint64_t far = b.size() + 1000;
  std::memcpy(b.data() + f, &far, 8);
  const auto e = refused(b);
  EXPECT_NE(e.message.find("index_pos " + std::to_string(far) + " is outside the records"),
            std::string::npos)
      << e.text();
}

TEST_F(BagMalformed, AMessageBeforeItsConnectionIsRefused) {
  auto b = unclosed_;
  const std::size_t conn = find(b, "conn=", find(b, std::string_view("op=\x02", 4))) + 5;
  b[conn] = 42;
  const auto e = refused(b);
  EXPECT_NE(e.message.find("message on connection 42, which no earlier connection record defines"),
            std::string::npos)
      << e.text();
}

TEST_F(BagMalformed, ReadBagNamesAMissingFile) {
  BagReadError error;
  EXPECT_FALSE(read_bag(dir_ / "none.bag", &error));
  EXPECT_NE(error.text().find("none.bag: cannot open: No such file or directory"),
            std::string::npos)
      << error.text();
  EXPECT_FALSE(read_bag("/", &error));
  EXPECT_EQ(error.text(), "/: is a directory, not a regular file (expected a bag file)");
}

}  // namespace
}  // namespace vfix::record::test
