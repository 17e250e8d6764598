#include "plugin/names.hpp"

#include "core/units.hpp"
#include "plugin/text.hpp"

namespace vfix::plugin {
namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_lower(char c) { return c >= 'a' && c <= 'z'; }
bool is_alnum_or_hyphen(char c) {
  return is_digit(c) || is_lower(c) || (c >= 'A' && c <= 'Z') || c == '-';
}

bool is_numeric_identifier(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!is_digit(c)) return false;
  return s.size() == 1 || s[0] != '0';
}

// Dot-separated identifiers of [0-9A-Za-z-]; numeric ones without leading
// zeros when `numeric_rule` (prerelease), any when not (build metadata).
bool is_dotted_identifiers(std::string_view s, bool numeric_rule) {
  if (s.empty()) return false;
  std::size_t start = 0;
  for (;;) {
    const std::size_t dot = s.find('.', start);
    const std::string_view part = s.substr(start, dot == std::string_view::npos ? s.npos : dot - start);
    if (part.empty()) return false;
    bool all_digits = true;
    for (char c : part) {
      if (!is_alnum_or_hyphen(c)) return false;
      all_digits = all_digits && is_digit(c);
    }
    if (numeric_rule && all_digits && !is_numeric_identifier(part)) return false;
    if (dot == std::string_view::npos) return true;
    start = dot + 1;
  }
}

}  // namespace

std::string_view kind_name(uint32_t kind) {
  switch (kind) {
    case VFIX_KIND_FIXTURE: return "fixture";
    case VFIX_KIND_BEHAVIOR: return "behavior";
    case VFIX_KIND_DEVICE: return "device";
    default: return "unknown";
  }
}

std::string_view param_type_name(uint32_t type) {
  switch (type) {
    case VFIX_PARAM_REAL: return "real";
    case VFIX_PARAM_INT: return "int";
    case VFIX_PARAM_BOOL: return "bool";
    case VFIX_PARAM_STRING: return "string";
    case VFIX_PARAM_VEC3: return "vec3";
    case VFIX_PARAM_MODEL: return "model";
    case VFIX_PARAM_CURVE: return "curve";
    default: return "unknown";
  }
}

std::string_view interface_id(uint32_t kind, uint32_t abi_major) {
  switch (kind) {
    case VFIX_KIND_FIXTURE: return VFIX_FIXTURE_INTERFACE;
    case VFIX_KIND_BEHAVIOR: return VFIX_BEHAVIOR_INTERFACE;
    case VFIX_KIND_DEVICE: return abi_major < 2 ? "vfix.device/1" : VFIX_DEVICE_INTERFACE;
    default: return {};
  }
}

std::size_t interface_size(uint32_t kind, uint32_t abi_major) {
  switch (kind) {
    case VFIX_KIND_FIXTURE: return sizeof(vfix_fixture_api);
    case VFIX_KIND_BEHAVIOR: return sizeof(vfix_behavior_api);
    // ABI 1.0's device table ended at set_param (1.4 added get_link_stats,
    // 2.0 cleanup and on_error).
    case VFIX_KIND_DEVICE:
      return abi_major < 2 ? offsetof(vfix_device_api, get_link_stats) : sizeof(vfix_device_api);
    default: return 0;
  }
}

bool has_range(uint32_t type) {
  return type == VFIX_PARAM_REAL || type == VFIX_PARAM_INT || type == VFIX_PARAM_VEC3;
}

std::string range_text(const vfix_param_desc& q) {
  return cat("[", units::format_number(q.min), ", ", units::format_number(q.max), "]");
}

bool is_snake_case(std::string_view s) {
  if (s.empty() || !is_lower(s.front()) || s.back() == '_') return false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '_') {
      if (s[i - 1] == '_') return false;
    } else if (!is_lower(c) && !is_digit(c)) {
      return false;
    }
  }
  return true;
}

bool is_semver(std::string_view s) {
  const std::size_t plus = s.find('+');
  if (plus != std::string_view::npos) {
    if (!is_dotted_identifiers(s.substr(plus + 1), false)) return false;
    s = s.substr(0, plus);
  }
  const std::size_t dash = s.find('-');
  if (dash != std::string_view::npos) {
    if (!is_dotted_identifiers(s.substr(dash + 1), true)) return false;
    s = s.substr(0, dash);
  }
  int parts = 0;
  std::size_t start = 0;
  for (;;) {
    const std::size_t dot = s.find('.', start);
    const std::string_view part = s.substr(start, dot == std::string_view::npos ? s.npos : dot - start);
    if (!is_numeric_identifier(part)) return false;
    ++parts;
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  return parts == 3;
}

}  // namespace vfix::plugin
