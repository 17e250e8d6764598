#include "cli/link_report.hpp"

#include <cstdio>
#include <string>

namespace vfix::cli {

namespace {

// The ABI's reasons, in vfix_link_reject order, as JSON keys and words.
constexpr const char* kRejectKeys[VFIX_REJECT_COUNT] = {
    "foreign_sender", "oversize", "length", "malformed",
    "checksum",       "sequence", "value",  "socket"};
constexpr const char* kRejectWords[VFIX_REJECT_COUNT] = {
    "foreign sender", "oversize",         "wrong length", "malformed",
    "bad checksum",   "stale/repeated sequence", "bad value", "socket error"};

unsigned long long ull(uint64_t x) { return static_cast<unsigned long long>(x); }

}  // namespace

uint64_t link_rejects(const vfix_device_link_stats& s) {
  uint64_t n = 0;
  for (int i = 0; i < VFIX_REJECT_COUNT; ++i) n += s.rejected[i];
  return n;
}

std::string link_rejects_text(const vfix_device_link_stats& s) {
  std::string reasons;
  char part[96];
  for (int i = 0; i < VFIX_REJECT_COUNT; ++i) {
    if (s.rejected[i] == 0) continue;
    std::snprintf(part, sizeof part, "%s%llu %s", reasons.empty() ? "" : ", ",
                  ull(s.rejected[i]), kRejectWords[i]);
    reasons += part;
  }
  std::string out = std::to_string(link_rejects(s)) + " rejected";
  if (!reasons.empty()) out += " (" + reasons + ")";
  return out;
}

std::string format_links_text(const std::vector<DeviceLink>& links) {
  std::string out;
  for (const DeviceLink& l : links) {
    const vfix_device_link_stats& s = l.stats;
    char line[256];
    std::snprintf(line, sizeof line,
                  "  link %-6s (%s)  %llu received, %llu sent, %llu not sent (buffer full)\n",
                  l.role.c_str(), l.plugin.c_str(), ull(s.received), ull(s.sent),
                  ull(s.send_dropped));
    out += line;
    // The kernel's drops beside vfix's own rejects: a flood shows in both.
    char kernel[64];
    if (s.kernel_dropped == VFIX_LINK_NOT_COUNTED)
      std::snprintf(kernel, sizeof kernel, "kernel drops not counted");
    else
      std::snprintf(kernel, sizeof kernel, "%llu dropped by the kernel", ull(s.kernel_dropped));
    out += "                    ";
    out += link_rejects_text(s);
    out += ", ";
    out += kernel;
    std::snprintf(line, sizeof line, ", %llu silent trips, %llu fallbacks\n", ull(s.silent_trips),
                  ull(s.fallbacks));
    out += line;
  }
  return out.empty() ? out : "links\n" + out;
}

void write_links_json(JsonWriter& w, const std::vector<DeviceLink>& links) {
  w.begin_array();
  for (const DeviceLink& l : links) {
    const vfix_device_link_stats& s = l.stats;
    w.begin_object();
    w.field("role", l.role);
    w.field("plugin", l.plugin);
    w.field("received", s.received);
    w.field("sent", s.sent);
    w.field("send_dropped", s.send_dropped);
    w.key("rejected");
    w.begin_object();
    for (int i = 0; i < VFIX_REJECT_COUNT; ++i) w.field(kRejectKeys[i], s.rejected[i]);
    w.end_object();
    // null: the plugin does not count them (built before ABI 2.1).
    w.key("kernel_dropped");
    if (s.kernel_dropped == VFIX_LINK_NOT_COUNTED)
      w.null();
    else
      w.value(s.kernel_dropped);
    w.field("silent_trips", s.silent_trips);
    w.field("fallbacks", s.fallbacks);
    w.end_object();
  }
  w.end_array();
}

}  // namespace vfix::cli
