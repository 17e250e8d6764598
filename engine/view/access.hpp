// Who may use the live view's server (docs/view.md, "Security"): the
// checks made on every HTTP request and WebSocket upgrade, apart from the
// server so that they are tested without sockets.
//
// - Loopback by default. A loopback bind admits only a Host header naming a
//   loopback address at the bind's port: a page of another site that made
//   a name resolve to 127.0.0.1 (DNS rebinding) sends its own name as Host.
// - A non-loopback bind requires the run's random token as `?token=` on the
//   page and on /ws (printed at start, in the URL).
// - A WebSocket upgrade's Origin, when there is one, must be the Host's own
//   (http://HOST): another site's page may not open /ws on the user's view.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace vfix::view {

struct AccessPolicy {
  std::string bind_host;   // as given: "127.0.0.1", "::1", "localhost", "0.0.0.0", ...
  uint16_t port = 0;
  std::string token;       // empty: none required (loopback binds)
};

struct AccessDecision {
  int status = 0;          // 0: allowed; else the HTTP status to answer (400, 403)
  std::string why;         // for the log and the response body
};

// A loopback address or name: 127.0.0.0/8, ::1, "localhost".
bool is_loopback_host(std::string_view host);

// The host part of a Host header or an Origin's authority ("[::1]:8765" ->
// "::1", "localhost:8765" -> "localhost"), and its port (0 when none).
std::string_view host_part(std::string_view authority, uint16_t* port);

// The path of a request target, without its query.
std::string_view target_path(std::string_view target);
// The value of `name` in a target's query ("" when absent), percent-decoding
// not needed for the hex token.
std::string query_value(std::string_view target, std::string_view name);

AccessDecision check_access(const AccessPolicy& policy, std::string_view target,
                            std::string_view host_header, std::string_view origin, bool upgrade);

// 128 random bits in hex, from std::random_device.
std::string random_token();

}  // namespace vfix::view
