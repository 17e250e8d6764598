#include "core/names.hpp"

#include <cstddef>

namespace vfix {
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

}  // namespace vfix
