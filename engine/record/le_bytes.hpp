// Little-endian integers and doubles in byte buffers: rosbag and ROS1
// serialization are little-endian. Threads: [any], no allocation beyond the
// vector's own growth.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <vector>

namespace vfix::record {

// Every target this engine runs on is little-endian; a big-endian port would
// swap here and nowhere else.
static_assert(std::endian::native == std::endian::little, "rosbag I/O assumes a little-endian host");

template <class T>
inline void put_le(std::vector<uint8_t>& out, T v) {
  const std::size_t at = out.size();
  out.resize(at + sizeof(T));
  std::memcpy(out.data() + at, &v, sizeof(T));
}
// resize and memcpy rather than insert: g++ 12 -O3 warns (a false
// -Wstringop-overflow) on inserting a string_view's range into a vector.
inline void put_bytes(std::vector<uint8_t>& out, std::string_view s) {
  if (s.empty()) return;
  const std::size_t at = out.size();
  out.resize(at + s.size());
  std::memcpy(out.data() + at, s.data(), s.size());
}
// The caller has checked that sizeof(T) bytes are there.
template <class T>
inline T get_le(const uint8_t* p) noexcept {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

}  // namespace vfix::record
