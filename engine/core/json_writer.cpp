#include "core/json_writer.hpp"

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <system_error>
#include <vector>

namespace vfix {

namespace {

// ordered_json keeps the keys in the order written (json would sort them).
using Json = nlohmann::ordered_json;

// Invalid UTF-8 is replaced, never thrown about: a report must come out.
constexpr auto kUtf8 = Json::error_handler_t::replace;

[[noreturn]] void misuse(const char* what) {
  throw std::logic_error(std::string("JsonWriter: ") + what);
}

// The report's number policy (json_writer.hpp): 9 significant digits, by
// the shortest-form formatter and parser of <charconv> (no locale).
Json number(double x) {
  if (!std::isfinite(x)) return nullptr;
  char buf[32];
  const auto printed = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, 9);
  double rounded = x;
  if (printed.ec == std::errc()) std::from_chars(buf, printed.ptr, rounded);
  // Integral values below 2^53 are exact as integers: written without ".0".
  if (std::abs(rounded) < 9007199254740992.0 && rounded == std::trunc(rounded))
    return static_cast<int64_t>(rounded);
  return rounded;
}

}  // namespace

struct JsonWriter::Document {
  Json root;
  bool started = false;      // root holds the top-level value
  std::vector<Json*> open;   // the containers not yet ended, innermost last
  std::optional<std::string> key;  // written, its value not yet

  // Places v where the next value goes; returns it in place. The pointers
  // in `open` stay valid: only the innermost container grows.
  Json& add(Json v) {
    if (open.empty()) {
      if (started) misuse("a second top-level value");
      started = true;
      root = std::move(v);
      return root;
    }
    Json& parent = *open.back();
    if (parent.is_object()) {
      if (!key) misuse("a value in an object without a key");
      if (parent.contains(*key)) misuse(("the key \"" + *key + "\" twice in one object").c_str());
      Json& slot = parent[*key];
      key.reset();
      slot = std::move(v);
      return slot;
    }
    parent.push_back(std::move(v));
    return parent.back();
  }

  void end(bool object) {
    if (open.empty() || open.back()->is_object() != object)
      misuse(object ? "end_object() without its begin_object()" : "end_array() without its begin_array()");
    if (key) misuse("an object ended after a key without its value");
    open.pop_back();
  }
};

JsonWriter::JsonWriter(int indent) : doc_(std::make_unique<Document>()), indent_(indent) {}
JsonWriter::~JsonWriter() = default;

JsonWriter& JsonWriter::begin_object() {
  doc_->open.push_back(&doc_->add(Json::object()));
  return *this;
}

JsonWriter& JsonWriter::end_object() {
  doc_->end(true);
  return *this;
}

JsonWriter& JsonWriter::begin_array() {
  doc_->open.push_back(&doc_->add(Json::array()));
  return *this;
}

JsonWriter& JsonWriter::end_array() {
  doc_->end(false);
  return *this;
}

JsonWriter& JsonWriter::key(std::string_view k) {
  if (doc_->open.empty() || !doc_->open.back()->is_object()) misuse("a key outside an object");
  if (doc_->key) misuse("two keys in a row");
  doc_->key.emplace(k);
  return *this;
}

JsonWriter& JsonWriter::value(std::string_view s) {
  doc_->add(Json(std::string(s)));
  return *this;
}

JsonWriter& JsonWriter::value(double x) {
  doc_->add(number(x));
  return *this;
}

JsonWriter& JsonWriter::value(int64_t x) {
  doc_->add(Json(x));
  return *this;
}

JsonWriter& JsonWriter::value(uint64_t x) {
  doc_->add(Json(x));
  return *this;
}

JsonWriter& JsonWriter::value(bool b) {
  doc_->add(Json(b));
  return *this;
}

JsonWriter& JsonWriter::null() {
  doc_->add(Json(nullptr));
  return *this;
}

const std::string& JsonWriter::str() const {
  if (!doc_->open.empty()) misuse("str() with a container still open");
  out_ = doc_->started ? doc_->root.dump(indent_ > 0 ? indent_ : -1, ' ', false, kUtf8) : std::string();
  return out_;
}

std::string JsonWriter::escape(std::string_view s) {
  const std::string quoted = Json(std::string(s)).dump(-1, ' ', false, kUtf8);
  return quoted.substr(1, quoted.size() - 2);
}

}  // namespace vfix
