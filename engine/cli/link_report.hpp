// The links half of `vfix run`'s report: what each networked device
// received, sent and rejected (by reason), what the kernel dropped before
// the device could read it (ABI 2.1), its own watchdog's trips and its
// fallbacks, from the plugins' link stats (ABI 1.4). A device without a
// link is left out. [main]
#pragma once

#include <vfix/abi.h>

#include <string>
#include <vector>

#include "core/json_writer.hpp"

namespace vfix::cli {

struct DeviceLink {
  std::string role;  // master, slave
  std::string plugin;
  vfix_device_link_stats stats{};
};

// What a link rejected, as the report says it: "12 rejected (10 bad
// checksum, 2 stale/repeated sequence)"; and the sum alone.
std::string link_rejects_text(const vfix_device_link_stats& s);
uint64_t link_rejects(const vfix_device_link_stats& s);

// "" when `links` is empty.
std::string format_links_text(const std::vector<DeviceLink>& links);
// A "links" array (empty when no device has a link).
void write_links_json(JsonWriter& w, const std::vector<DeviceLink>& links);

}  // namespace vfix::cli
