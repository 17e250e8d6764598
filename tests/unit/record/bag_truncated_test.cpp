// Bags cut short: one whose only chunk declares more data than the file
// holds (4 GB in a file of a few kB) has no readable sample, and read_bag
// refuses it at the chunk, saying what the chunk declared and where the file
// ends; one cut after some whole flushes is read up to the cut, and says how
// many samples it read and what is truncated. parse_bag keeps returning the
// recovered prefix (empty or not): bag_roundtrip_test cuts at every byte.
#include <gtest/gtest.h>

#include <cstring>

#include "record/bag_format.hpp"
#include "record/bag_reader.hpp"
#include "record/bag_writer.hpp"
#include "record_support.hpp"

namespace vfix::record::test {
namespace {

struct RecordAt {
  std::size_t at, header_len_at, data_len_at, end;
  uint8_t op;
};

uint32_t u32_at(const std::vector<uint8_t>& b, std::size_t at) {
  uint32_t v = 0;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}

// The top-level records after the bag header, in order (a well-formed bag).
std::vector<RecordAt> records(const std::vector<uint8_t>& b) {
  std::vector<RecordAt> out;
  std::size_t at = kFirstRecordOffset;
  while (at + 8 <= b.size()) {
    const uint32_t header_len = u32_at(b, at);
    const std::size_t data_len_at = at + 4 + header_len;
    const std::size_t end = data_len_at + 4 + u32_at(b, data_len_at);
    uint8_t op = 0;
    for (std::size_t i = at + 4; i + 4 <= data_len_at;) {
      const uint32_t len = u32_at(b, i);
      if (len == 4 && std::memcmp(b.data() + i + 4, "op=", 3) == 0) op = b[i + 7];
      i += 4 + len;
    }
    out.push_back({at, at, data_len_at, end, op});
    at = end;
  }
  return out;
}

std::vector<RecordAt> chunks(const std::vector<uint8_t>& b) {
  std::vector<RecordAt> out;
  for (const RecordAt& r : records(b))
    if (r.op == static_cast<uint8_t>(Op::chunk)) out.push_back(r);
  return out;
}

class BagTruncated : public ::testing::Test {
 protected:
  // 30 samples in three flushes of 10; unclosed unless `close`.
  std::vector<uint8_t> make(bool close) {
    const auto p = dir_ / "made.bag";
    BagWriter w;
    std::string error;
    EXPECT_TRUE(w.open(p, &error)) << error;
    for (std::size_t i = 0; i < 30; ++i) {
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
  // The chunk `c`'s data length made 0xffffffff (4 GB), the file cut 100
  // bytes into its data.
  static std::vector<uint8_t> chunk_declaring_4gb(std::vector<uint8_t> b, const RecordAt& c) {
    const uint32_t huge = 0xffffffffu;
    std::memcpy(b.data() + c.data_len_at, &huge, 4);
    b.resize(c.data_len_at + 4 + 100);
    return b;
  }
  std::filesystem::path write(const std::string& name, const std::vector<uint8_t>& b) {
    const auto p = dir_ / name;
    write_bytes(p, b);
    return p;
  }

  ScratchDir dir_;
};

TEST_F(BagTruncated, TheOnlyChunkDeclaring4GBIsNoReadableSample) {
  const auto full = make(false);
  const auto cs = chunks(full);
  ASSERT_EQ(cs.size(), 3u);
  ASSERT_EQ(cs[0].at, kFirstRecordOffset);
  const auto b = chunk_declaring_4gb(full, cs[0]);
  const std::string end = std::to_string(b.size());
  const std::string what = "a chunk record's data (4294967295 bytes) runs past the end of the file "
                           "(byte " + end + ")";

  // In memory: the recovered prefix, which is empty, with what cut it.
  BagReadError error;
  const auto parsed = parse_bag(b, "only.bag", &error);
  ASSERT_TRUE(parsed) << error.text();
  EXPECT_TRUE(parsed->samples.empty());
  EXPECT_TRUE(parsed->truncated_tail);
  EXPECT_EQ(parsed->used_bytes, kFirstRecordOffset);
  EXPECT_EQ(parsed->truncation, what);

  // A file: refused at the chunk, with what it declared and what was expected.
  const auto p = write("only.bag", b);
  EXPECT_FALSE(read_bag(p, &error));
  EXPECT_EQ(error.offset, kFirstRecordOffset);
  EXPECT_EQ(error.text(), p.string() + ": byte " + std::to_string(kFirstRecordOffset) +
                              ": no readable sample (expected at least one whole flush: a chunk "
                              "and its index data): " + what);
}

TEST_F(BagTruncated, ALaterChunkDeclaring4GBKeepsTheWholeFlushesBeforeIt) {
  const auto full = make(false);
  const auto cs = chunks(full);
  ASSERT_EQ(cs.size(), 3u);
  const auto b = chunk_declaring_4gb(full, cs[1]);
  BagReadError error;
  const auto bag = read_bag(write("later.bag", b), &error);
  ASSERT_TRUE(bag) << error.text();
  EXPECT_EQ(bag->samples.size(), 10u);
  EXPECT_EQ(bag->chunks, 1u);
  EXPECT_TRUE(bag->truncated_tail);
  EXPECT_EQ(bag->used_bytes, cs[1].at);
  const std::string u = std::to_string(cs[1].at);
  EXPECT_EQ(truncation_warning(*bag, "later.bag"),
            "later.bag: read 10 samples (1 whole chunk, to byte " + u + "); the rest, from byte " +
                u + " to " + std::to_string(b.size()) +
                ", is truncated: a chunk record's data (4294967295 bytes) runs past the end of the "
                "file (byte " + std::to_string(b.size()) + ")");
}

TEST_F(BagTruncated, AFlushCutInItsIndexDataSaysHowMuchWasIndexed) {
  const auto full = make(false);
  const auto rs = records(full);
  // The first flush: its chunk, then one index data record per connection.
  ASSERT_GE(rs.size(), 3u);
  ASSERT_EQ(rs[0].op, static_cast<uint8_t>(Op::chunk));
  ASSERT_EQ(rs[1].op, static_cast<uint8_t>(Op::index_data));
  ASSERT_EQ(rs[2].op, static_cast<uint8_t>(Op::index_data));
  // Cut inside the second index data record's data.
  const std::vector<uint8_t> b(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(rs[2].end - 6));
  BagReadError error;
  const auto parsed = parse_bag(b, "cut.bag", &error);
  ASSERT_TRUE(parsed) << error.text();
  EXPECT_TRUE(parsed->samples.empty());
  // 10 samples: 10 poses, 10 wrenches, 6 contacts and 6 normals
  // (sample_at: in contact when i % 10 < 6); one connection's index data
  // is whole.
  const std::string& t = parsed->truncation;
  EXPECT_EQ(t.rfind("the chunk at byte " + std::to_string(kFirstRecordOffset) + " has ", 0), 0u)
      << t;
  EXPECT_NE(t.find(" of its 32 messages indexed (expected index data for all: its flush was "
                   "interrupted), then an index data record's data"),
            std::string::npos)
      << t;
  EXPECT_FALSE(read_bag(write("cut.bag", b), &error));
  EXPECT_NE(error.message.find("no readable sample"), std::string::npos) << error.text();
}

TEST_F(BagTruncated, AClosedBagWhoseChunkDeclares4GBIsRefusedAtTheChunk) {
  const auto full = make(true);
  const auto cs = chunks(full);
  ASSERT_EQ(cs.size(), 3u);
  auto b = full;
  const uint32_t huge = 0xffffffffu;
  std::memcpy(b.data() + cs[0].data_len_at, &huge, 4);
  BagReadError error;
  EXPECT_FALSE(parse_bag(b, "closed.bag", &error));
  EXPECT_EQ(error.offset, cs[0].at);
  EXPECT_NE(error.message.find("the record's data (4294967295 bytes) runs past the start of the index"),
            std::string::npos)
      << error.text();
}

TEST_F(BagTruncated, AnEmptyButWholeBagIsNotTruncated) {
  // A recorder killed before its first flush leaves the bag header alone:
  // nothing is cut short, there is simply nothing recorded yet.
  const auto p = dir_ / "empty.bag";
  {
    BagWriter w;
    std::string error;
    ASSERT_TRUE(w.open(p, &error)) << error;
  }
  BagReadError error;
  const auto bag = read_bag(p, &error);
  ASSERT_TRUE(bag) << error.text();
  EXPECT_TRUE(bag->samples.empty());
  EXPECT_FALSE(bag->truncated_tail);
  EXPECT_EQ(truncation_warning(*bag, "empty.bag"), "");
}

}  // namespace
}  // namespace vfix::record::test
