// rosbag format 2.0, the parts an exploration bag uses (ROS wiki
// "Bags/Format/2.0"; rosbag's bag.py is the reference reader). A bag is the
// line "#ROSBAG V2.0\n" and then records, each
//   uint32 header_len, header (fields: uint32 len, "name=" value bytes),
//   uint32 data_len, data.
// Threads: [any]; RecordBuilder appends to the caller's vector.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <type_traits>
#include <vector>

#include "record/le_bytes.hpp"

namespace vfix::record {

inline constexpr std::string_view kBagMagic = "#ROSBAG V2.0\n";
// The bag header record's header plus its padding (spaces): fixed, so that
// close() can overwrite it in place with the index position.
inline constexpr std::size_t kBagHeaderPadded = 4096;
// Where the first record after the bag header starts.
inline constexpr std::size_t kFirstRecordOffset = kBagMagic.size() + 4 + kBagHeaderPadded + 4;

enum class Op : uint8_t {
  message_data = 0x02,
  bag_header = 0x03,
  index_data = 0x04,
  chunk = 0x05,
  chunk_info = 0x06,
  connection = 0x07,
};

// Both index record kinds are version 1.
inline constexpr uint32_t kIndexVersion = 1;

// Appends one record: fields, then (optionally) data, patching the two
// length prefixes when each part ends.
class RecordBuilder {
 public:
  explicit RecordBuilder(std::vector<uint8_t>& out) : out_(out), len_at_(out.size()) {
    put_le<uint32_t>(out_, 0);
  }
  RecordBuilder(const RecordBuilder&) = delete;
  RecordBuilder& operator=(const RecordBuilder&) = delete;

  // Arithmetic only: a string literal must not bind here as a pointer.
  template <class T>
    requires std::is_arithmetic_v<T>
  RecordBuilder& field(std::string_view name, T value) {
    put_le<uint32_t>(out_, static_cast<uint32_t>(name.size() + 1 + sizeof(T)));
    put_bytes(out_, name);
    out_.push_back('=');
    put_le<T>(out_, value);
    return *this;
  }
  RecordBuilder& field(std::string_view name, std::string_view value) {
    put_le<uint32_t>(out_, static_cast<uint32_t>(name.size() + 1 + value.size()));
    put_bytes(out_, name);
    out_.push_back('=');
    put_bytes(out_, value);
    return *this;
  }
  RecordBuilder& time_field(std::string_view name, uint32_t sec, uint32_t nsec) {
    return field<uint64_t>(name, uint64_t{sec} | (uint64_t{nsec} << 32));
  }
  // Ends the header (or the data, on the second call) and opens the data.
  RecordBuilder& begin_data() {
    patch();
    len_at_ = out_.size();
    put_le<uint32_t>(out_, 0);
    return *this;
  }
  void end_data() { patch(); }

 private:
  void patch() {
    const auto len = static_cast<uint32_t>(out_.size() - len_at_ - 4);
    std::memcpy(out_.data() + len_at_, &len, 4);
  }
  std::vector<uint8_t>& out_;
  std::size_t len_at_;
};

}  // namespace vfix::record
