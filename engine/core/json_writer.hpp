// The writer of vfix's JSON reports (`--json` outputs), a streaming front
// on nlohmann::json (Debian's nlohmann-json3-dev): calls build the document
// in order, str() serialises it. The library does the escaping (invalid
// UTF-8, in a file name say, becomes U+FFFD, so the output is always valid
// JSON) and the number formatting; what stays here is the report's number
// policy (below) and the order of the keys, which is the order written.
// Not for the haptic thread: it allocates.
//
// Numbers: a double is written rounded to 9 significant digits (enough for
// a nanosecond in 10 s and for a float, and the same text however the last
// bits of a computation came out), an integral one without a fraction
// ("500", not "500.0"), a non-finite one as null.
//
// Misuse (a value in an object without its key, a key twice, an end that
// closes nothing, str() with a container open) is a bug in the caller and
// throws std::logic_error naming it.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

namespace vfix {

class JsonWriter {
 public:
  // [main] `indent` > 0 pretty-prints with that many spaces per level; 0
  // or less writes one line with no spaces.
  explicit JsonWriter(int indent = 2);
  ~JsonWriter();
  JsonWriter(const JsonWriter&) = delete;
  JsonWriter& operator=(const JsonWriter&) = delete;

  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  JsonWriter& key(std::string_view k);
  JsonWriter& value(std::string_view s);
  JsonWriter& value(const char* s) { return value(std::string_view(s)); }
  JsonWriter& value(const std::string& s) { return value(std::string_view(s)); }
  JsonWriter& value(double x);
  JsonWriter& value(int64_t x);
  JsonWriter& value(uint64_t x);
  JsonWriter& value(int x) { return value(static_cast<int64_t>(x)); }
  JsonWriter& value(unsigned x) { return value(static_cast<uint64_t>(x)); }
  JsonWriter& value(bool b);
  JsonWriter& null();

  template <class T>
  JsonWriter& field(std::string_view k, const T& v) {
    key(k);
    return value(v);
  }

  // The document; "" before anything was written.
  const std::string& str() const;

  // `s` as the inside of a JSON string (no quotes), as str() writes it.
  static std::string escape(std::string_view s);

 private:
  struct Document;
  std::unique_ptr<Document> doc_;
  int indent_;
  mutable std::string out_;
};

}  // namespace vfix
