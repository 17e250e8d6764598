// A bounded JSON tokenizer for sawSocketStreamer datagrams: one pass over
// at most kMaxDatagram bytes into a fixed token array (jsmn-style), no
// allocation, no recursion, depth and token count capped. What it refuses
// it names (the offending key when it knows it).
//
// Thread: any; a JsonDoc is used by one thread at a time.
#pragma once

#include "devio/udp_link.hpp"

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace vfix::devio {

// The streamer reads into char[1024] and NUL-terminates at the length read:
// a datagram carries at most 1023 bytes of JSON, either way.
inline constexpr std::size_t kMaxDatagram = 1023;
// A full servo_ci takes about 130 tokens; a measured_cp about 30.
inline constexpr std::size_t kMaxTokens = 256;
// {"measured_cp":{"Position":{"Rotation":[[...]]}}} is 5 deep.
inline constexpr int kMaxDepth = 6;
// Longer than any double's text ("-2.2250738585072014e-308" is 24).
inline constexpr std::size_t kMaxNumberText = 32;

enum class JsonType : uint8_t { kObject, kArray, kString, kNumber, kTrue, kFalse, kNull };

struct JsonToken {
  JsonType type;
  uint16_t start;  // byte offset; for a string, after the opening quote
  uint16_t end;    // one past the last byte; for a string, at the closing quote
  uint16_t next;   // index of the token after this one's subtree
  uint16_t count;  // object: members; array: elements
};

// Why a datagram was refused: the link's reason (kMalformed for bad JSON,
// kValue for a well-formed but unusable value) and the key or field.
struct ParseError {
  Reject reason = Reject::kMalformed;
  const char* what = "";  // static text: what was expected
  char field[48] = {};    // the key path, truncated
  void set(Reject r, const char* why, std::string_view name) noexcept;
};

class JsonDoc {
 public:
  // False with the reason for anything that is not one complete JSON value
  // (whitespace around it allowed) within the limits above.
  bool parse(std::string_view text, ParseError& error) noexcept;

  std::size_t size() const noexcept { return count_; }
  const JsonToken& operator[](std::size_t i) const noexcept { return tokens_[i]; }
  std::string_view text(const JsonToken& t) const noexcept {
    return text_.substr(t.start, static_cast<std::size_t>(t.end - t.start));
  }
  // The raw bytes of a string token equal `s` (no unescaping: the keys the
  // streamer uses have no escapes, and an escaped spelling is another key).
  bool is(const JsonToken& t, std::string_view s) const noexcept {
    return t.type == JsonType::kString && text(t) == s;
  }
  // A number token as a double; false for a non-number and for a value
  // outside double's range (1e999: what jsoncpp writes for infinity).
  bool number(const JsonToken& t, double& out) const noexcept;

 private:
  std::string_view text_;
  JsonToken tokens_[kMaxTokens];
  std::size_t count_ = 0;
};

}  // namespace vfix::devio
