// String assembly for messages. Main thread only: these allocate.
#pragma once

#include <string>
#include <string_view>

namespace vfix::plugin {

// Appends each part in turn. Preferred over chains of operator+, which trip
// g++ 12's -Wrestrict false positive and copy at every step.
template <class... Parts>
std::string cat(const Parts&... parts) {
  std::string out;
  (out.append(std::string_view(parts)), ...);
  return out;
}

// For functions that report failure as false plus a message: stores the
// message when the caller asked for one.
inline bool set_error(std::string* error, std::string message) {
  if (error != nullptr) *error = std::move(message);
  return false;
}

}  // namespace vfix::plugin
