#include "view/access.hpp"

#include <charconv>
#include <cstdio>
#include <random>

namespace vfix::view {

bool is_loopback_host(std::string_view host) {
  if (host == "localhost" || host == "::1" || host == "[::1]") return true;
  // 127.x.y.z, all four parts numbers.
  if (host.substr(0, 4) != "127.") return false;
  int dots = 0;
  for (char c : host) {
    if (c == '.') ++dots;
    else if (c < '0' || c > '9') return false;
  }
  return dots == 3;
}

std::string_view host_part(std::string_view authority, uint16_t* port) {
  if (port != nullptr) *port = 0;
  std::string_view host = authority, rest;
  if (!authority.empty() && authority.front() == '[') {
    const std::size_t close = authority.find(']');
    if (close == std::string_view::npos) return authority;
    host = authority.substr(1, close - 1);
    rest = authority.substr(close + 1);
  } else if (const std::size_t colon = authority.rfind(':');
             colon != std::string_view::npos && authority.find(':') == colon) {
    host = authority.substr(0, colon);
    rest = authority.substr(colon);
  }
  if (port != nullptr && rest.size() > 1 && rest.front() == ':') {
    unsigned p = 0;
    const auto r = std::from_chars(rest.data() + 1, rest.data() + rest.size(), p);
    if (r.ec == std::errc() && r.ptr == rest.data() + rest.size() && p <= 65535)
      *port = static_cast<uint16_t>(p);
  }
  return host;
}

std::string_view target_path(std::string_view target) {
  const std::size_t q = target.find_first_of("?#");
  return q == std::string_view::npos ? target : target.substr(0, q);
}

std::string query_value(std::string_view target, std::string_view name) {
  const std::size_t q = target.find('?');
  if (q == std::string_view::npos) return {};
  std::string_view query = target.substr(q + 1);
  if (const std::size_t hash = query.find('#'); hash != std::string_view::npos)
    query = query.substr(0, hash);
  while (!query.empty()) {
    const std::size_t amp = query.find('&');
    const std::string_view pair = query.substr(0, amp);
    const std::size_t eq = pair.find('=');
    if (pair.substr(0, eq) == name)
      return std::string(eq == std::string_view::npos ? std::string_view() : pair.substr(eq + 1));
    if (amp == std::string_view::npos) break;
    query = query.substr(amp + 1);
  }
  return {};
}

AccessDecision check_access(const AccessPolicy& policy, std::string_view target,
                            std::string_view host_header, std::string_view origin, bool upgrade) {
  if (host_header.empty()) return {400, "no Host header"};
  uint16_t host_port = 0;
  const std::string_view host = host_part(host_header, &host_port);
  if (!policy.token.empty()) {
    // Constant-time enough for a 32-digit token over a network.
    const std::string given = query_value(target, "token");
    unsigned diff = given.size() == policy.token.size() ? 0u : 1u;
    for (std::size_t i = 0; i < given.size() && i < policy.token.size(); ++i)
      diff |= static_cast<unsigned>(given[i] ^ policy.token[i]);
    if (diff != 0) return {403, "this view needs the token printed at start (?token=...)"};
  } else if (!is_loopback_host(host) || host_port != policy.port) {
    return {403, "Host '" + std::string(host_header) + "' is not this loopback view's address"};
  }
  if (upgrade && !origin.empty()) {
    const std::string_view scheme = "http://";
    if (origin.substr(0, scheme.size()) != scheme || origin.substr(scheme.size()) != host_header)
      return {403, "Origin '" + std::string(origin) + "' is not this view's page"};
  }
  return {};
}

std::string random_token() {
  std::random_device rd;
  std::string out;
  for (int i = 0; i < 4; ++i) {
    char buf[9];
    std::snprintf(buf, sizeof buf, "%08x", static_cast<unsigned>(rd()));
    out += buf;
  }
  return out;
}

}  // namespace vfix::view
