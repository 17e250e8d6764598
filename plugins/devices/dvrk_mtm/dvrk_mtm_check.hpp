// dvrk_mtm's scene check (<vfix/device_check.h>): which of the buttons a
// script waits for a dVRK console can deliver to vfix, given where the
// device takes its pedals from (pedal_link). Pure: no instance, no link.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace vfix::dvrk {

// The pedal_link values: "none" (the streamer alone) and "ros".
inline constexpr std::string_view kPedalLinkNone = "none";
inline constexpr std::string_view kPedalLinkRos = "ros";

// True when every bit of `buttons_used` (VFIX_BUTTON_* and device bits) can
// fire with this pedal_link; otherwise false, and in `why` what cannot, why,
// and what to add to the script, for the first such bit (and how many more).
// A pedal_link other than "none" and "ros" is refused whatever the buttons.
bool check_pedals(std::string_view pedal_link, uint32_t buttons_used, std::string& why);

}  // namespace vfix::dvrk
