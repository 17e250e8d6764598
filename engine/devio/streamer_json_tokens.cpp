#include "devio/streamer_json_tokens.hpp"

#include <charconv>
#include <cmath>
#include <cstring>

namespace vfix::devio {

void ParseError::set(Reject r, const char* why, std::string_view name) noexcept {
  reason = r;
  what = why;
  const std::size_t n = name.size() < sizeof field - 1 ? name.size() : sizeof field - 1;
  if (n > 0) std::memcpy(field, name.data(), n);
  field[n] = '\0';
}

namespace {

bool is_space(char c) noexcept { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
bool is_digit(char c) noexcept { return c >= '0' && c <= '9'; }
bool is_hex(char c) noexcept {
  return is_digit(c) || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
}

// Where a string starting after its opening quote at i ends (the closing
// quote), or npos for a bad escape, a control character or no end.
std::size_t scan_string(std::string_view s, std::size_t i) noexcept {
  while (i < s.size()) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c == '"') return i;
    if (c < 0x20) return std::string_view::npos;
    if (c == '\\') {
      if (i + 1 >= s.size()) return std::string_view::npos;
      const char e = s[i + 1];
      if (e == 'u') {
        if (i + 5 >= s.size()) return std::string_view::npos;
        for (std::size_t k = i + 2; k < i + 6; ++k)
          if (!is_hex(s[k])) return std::string_view::npos;
        i += 6;
        continue;
      }
      if (std::strchr("\"\\/bfnrt", e) == nullptr || e == '\0') return std::string_view::npos;
      i += 2;
      continue;
    }
    ++i;
  }
  return std::string_view::npos;
}

// JSON's number grammar; returns one past the end, or npos.
std::size_t scan_number(std::string_view s, std::size_t i) noexcept {
  const std::size_t n = s.size();
  if (i < n && s[i] == '-') ++i;
  if (i >= n) return std::string_view::npos;
  if (s[i] == '0') {
    ++i;
  } else if (is_digit(s[i])) {
    while (i < n && is_digit(s[i])) ++i;
  } else {
    return std::string_view::npos;
  }
  if (i < n && s[i] == '.') {
    ++i;
    if (i >= n || !is_digit(s[i])) return std::string_view::npos;
    while (i < n && is_digit(s[i])) ++i;
  }
  if (i < n && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
    if (i >= n || !is_digit(s[i])) return std::string_view::npos;
    while (i < n && is_digit(s[i])) ++i;
  }
  return i;
}

}  // namespace

bool JsonDoc::parse(std::string_view s, ParseError& error) noexcept {
  count_ = 0;
  text_ = s;
  if (s.size() > kMaxDatagram) {
    error.set(Reject::kOversize, "at most 1023 bytes", "");
    return false;
  }
  // Open containers: their token index, and whether a key (objects) or a
  // value is expected next.
  uint16_t stack[kMaxDepth];
  int depth = 0;
  enum class Want { kValue, kKey, kColon, kCommaOrEnd, kDone };
  Want want = Want::kValue;
  bool first_in_container = false;  // right after '[' or '{': the end may follow
  std::string_view last_key;
  auto fail = [&](const char* why) {
    error.set(Reject::kMalformed, why, last_key);
    return false;
  };
  auto push_token = [&](JsonType type, std::size_t start, std::size_t end) -> bool {
    if (count_ >= kMaxTokens) return false;
    JsonToken& t = tokens_[count_];
    t.type = type;
    t.start = static_cast<uint16_t>(start);
    t.end = static_cast<uint16_t>(end);
    t.next = static_cast<uint16_t>(count_ + 1);
    t.count = 0;
    ++count_;
    return true;
  };
  // A value completed: count it in its container and say what comes next.
  auto value_done = [&]() {
    want = depth == 0 ? Want::kDone : Want::kCommaOrEnd;
  };
  std::size_t i = 0;
  while (true) {
    while (i < s.size() && is_space(s[i])) ++i;
    if (i >= s.size()) break;
    const char c = s[i];
    if (want == Want::kDone) return fail("one JSON value per datagram, then nothing");
    if (want == Want::kColon) {
      if (c != ':') return fail("':' after a key");
      ++i;
      want = Want::kValue;
      continue;
    }
    if (want == Want::kCommaOrEnd || ((want == Want::kKey || want == Want::kValue) && first_in_container &&
                                      (c == '}' || c == ']'))) {
      JsonToken& open = tokens_[stack[depth - 1]];
      const char close = open.type == JsonType::kObject ? '}' : ']';
      if (c == close) {
        open.end = static_cast<uint16_t>(i + 1);
        open.next = static_cast<uint16_t>(count_);
        --depth;
        ++i;
        first_in_container = false;
        value_done();
        continue;
      }
      if (want != Want::kCommaOrEnd) return fail("a value");
      if (c != ',') return fail(close == '}' ? "',' or '}'" : "',' or ']'");
      ++i;
      want = open.type == JsonType::kObject ? Want::kKey : Want::kValue;
      continue;
    }
    first_in_container = false;
    if (want == Want::kKey) {
      if (c != '"') return fail("a quoted key");
      const std::size_t end = scan_string(s, i + 1);
      if (end == std::string_view::npos) return fail("a well-formed string");
      if (!push_token(JsonType::kString, i + 1, end)) return fail("at most 256 tokens");
      last_key = s.substr(i + 1, end - i - 1);
      tokens_[stack[depth - 1]].count++;
      i = end + 1;
      want = Want::kColon;
      continue;
    }
    // A value.
    const bool in_array = depth > 0 && tokens_[stack[depth - 1]].type == JsonType::kArray;
    if (in_array) tokens_[stack[depth - 1]].count++;
    if (c == '{' || c == '[') {
      if (depth >= kMaxDepth) return fail("nesting at most 6 deep");
      if (!push_token(c == '{' ? JsonType::kObject : JsonType::kArray, i, i + 1))
        return fail("at most 256 tokens");
      stack[depth++] = static_cast<uint16_t>(count_ - 1);
      ++i;
      want = c == '{' ? Want::kKey : Want::kValue;
      first_in_container = true;
      continue;
    }
    if (c == '"') {
      const std::size_t end = scan_string(s, i + 1);
      if (end == std::string_view::npos) return fail("a well-formed string");
      if (!push_token(JsonType::kString, i + 1, end)) return fail("at most 256 tokens");
      i = end + 1;
      value_done();
      continue;
    }
    if (c == '-' || is_digit(c)) {
      const std::size_t end = scan_number(s, i);
      if (end == std::string_view::npos || end - i > kMaxNumberText) return fail("a JSON number");
      if (!push_token(JsonType::kNumber, i, end)) return fail("at most 256 tokens");
      i = end;
      value_done();
      continue;
    }
    struct Literal {
      const char* text;
      JsonType type;
    };
    static constexpr Literal kLiterals[] = {
        {"true", JsonType::kTrue}, {"false", JsonType::kFalse}, {"null", JsonType::kNull}};
    bool matched = false;
    for (const Literal& l : kLiterals) {
      const std::size_t n = std::strlen(l.text);
      if (s.substr(i, n) == l.text) {
        if (!push_token(l.type, i, i + n)) return fail("at most 256 tokens");
        i += n;
        matched = true;
        break;
      }
    }
    if (!matched) return fail("a JSON value (NaN and Infinity are not JSON)");
    value_done();
  }
  if (want != Want::kDone) return fail(count_ == 0 ? "a JSON object" : "the end of the JSON value");
  return true;
}

bool JsonDoc::number(const JsonToken& t, double& out) const noexcept {
  if (t.type != JsonType::kNumber) return false;
  const std::string_view s = text(t);
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ptr != s.data() + s.size()) return false;
  if (r.ec == std::errc::result_out_of_range) {
    // Underflow (jsoncpp prints denormals such as 4.67e-310) is a zero;
    // overflow (1e+9999, its infinity) is no number.
    const std::size_t e = s.find_first_of("eE");
    if (e == std::string_view::npos || e + 1 >= s.size() || s[e + 1] != '-') return false;
    v = 0.0;
  } else if (r.ec != std::errc()) {
    return false;
  }
  if (!std::isfinite(v)) return false;
  out = v;
  return true;
}

}  // namespace vfix::devio
