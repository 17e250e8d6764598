#include "conform/result.hpp"

#include <charconv>
#include <cstdio>

namespace vfix::conform {

std::string_view status_name(Status s) noexcept {
  switch (s) {
    case Status::kPass: return "PASS";
    case Status::kFail: return "FAIL";
    case Status::kWarn: return "WARN";
    case Status::kSkip: return "SKIP";
  }
  return "?";
}

const std::string* CheckResult::find_note(std::string_view name) const {
  for (const auto& [k, v] : notes)
    if (k == name) return &v;
  return nullptr;
}

namespace {

// Records are "<tag> <length>:<bytes>" fields, so any text survives.
void put(std::string& out, char tag, std::string_view text) {
  out += tag;
  out += std::to_string(text.size());
  out += ':';
  out.append(text);
}

bool take(std::string_view& in, char& tag, std::string_view& text) {
  if (in.empty()) return false;
  tag = in.front();
  in.remove_prefix(1);
  std::size_t n = 0;
  const auto r = std::from_chars(in.data(), in.data() + in.size(), n);
  if (r.ec != std::errc() || r.ptr == in.data() + in.size() || *r.ptr != ':') return false;
  in.remove_prefix(static_cast<std::size_t>(r.ptr - in.data()) + 1);
  if (in.size() < n) return false;
  text = in.substr(0, n);
  in.remove_prefix(n);
  return true;
}

}  // namespace

std::string serialize(const CheckResult& r) {
  std::string out;
  put(out, 'S', std::to_string(static_cast<int>(r.status)));
  put(out, 'D', r.detail);
  for (const auto& [k, v] : r.metrics) {
    char num[64];
    std::snprintf(num, sizeof num, "%.17g", v);
    put(out, 'M', k);
    put(out, 'V', num);
  }
  for (const auto& [k, v] : r.notes) {
    put(out, 'N', k);
    put(out, 'T', v);
  }
  put(out, 'E', "");
  return out;
}

bool deserialize(std::string_view in, CheckResult& out) {
  CheckResult r;
  char tag = 0;
  std::string_view text;
  std::string key;
  bool status_seen = false;
  while (take(in, tag, text)) {
    switch (tag) {
      case 'S': {
        int s = 0;
        std::from_chars(text.data(), text.data() + text.size(), s);
        if (s < 0 || s > 3) return false;
        r.status = static_cast<Status>(s);
        status_seen = true;
        break;
      }
      case 'D': r.detail = std::string(text); break;
      case 'M':
      case 'N': key = std::string(text); break;
      case 'V': {
        double v = 0;
        std::from_chars(text.data(), text.data() + text.size(), v);
        r.metrics.emplace_back(key, v);
        break;
      }
      case 'T': r.notes.emplace_back(key, std::string(text)); break;
      case 'E':
        if (!status_seen) return false;
        out = std::move(r);
        return true;
      default: return false;
    }
  }
  return false;
}

}  // namespace vfix::conform
