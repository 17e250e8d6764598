// Why a pedal rule cannot fire on a streamer-only dvrk_mtm: a stock
// sawSocketStreamer serializes each event with cisst's JSON, and
// prmEventButton has no JSON serializer, so every press and every release
// arrives as {"Button":null} (../shared/reference/dvrk-wire/, issue 18).
// The console's pedals reach vfix only over the dVRK's ROS 1 bridge, as
// sensor_msgs/Joy on the topics below (dVRK 2.x, sawIntuitiveResearchKit's
// console and dvrk_robot's bridge; docs/devices.md).
#include "dvrk_mtm_check.hpp"

#include <vfix/abi.h>

#include <array>
#include <bit>

namespace vfix::dvrk {
namespace {

struct Pedal {
  uint32_t mask;
  const char* name;   // as a script's pedal() names it
  const char* topic;  // the console's topic over ROS 1
};

// What pedal_link "ros" delivers: one Joy topic per console button.
constexpr std::array<Pedal, 5> kRosPedals{{
    {VFIX_BUTTON_CLUTCH, "clutch", "/console/clutch"},
    {VFIX_BUTTON_COAG, "coag", "/footpedals/coag"},
    {VFIX_BUTTON_CAMERA, "camera", "/console/camera"},
    {VFIX_BUTTON_BICOAG, "bicoag", "/footpedals/bicoag"},
    {VFIX_BUTTON_OPERATOR, "operator", "/console/operator_present"},
}};

constexpr const char* kStreamerHasNone =
    "a stock sawSocketStreamer sends every button as {\"Button\":null} (cisst's prmEventButton has "
    "no JSON), so no press can be seen";

std::string refuse_one(std::string_view pedal_link, uint32_t bit) {
  const uint32_t mask = 1u << bit;
  for (const Pedal& p : kRosPedals)
    if (p.mask == mask)
      return std::string("pedal(\"") + p.name + "\") on master dvrk_mtm: " + kStreamerHasNone +
             "; add pedal_link: \"ros\" to the device (the console's " + p.topic + " over ROS 1)";
  const std::string what = mask == VFIX_BUTTON_GRIPPER
                               ? std::string("pedal(\"gripper\")")
                               : "button(master, " + std::to_string(bit) + ")";
  std::string why = what + " on master dvrk_mtm: ";
  why += mask == VFIX_BUTTON_GRIPPER
             ? "no dVRK link that dvrk_mtm reads carries the MTM's gripper as a button (the streamer "
               "sends buttons as {\"Button\":null}, and the console's ROS 1 pedal topics are "
               "clutch, coag, camera, bicoag and operator_present)"
             : "dvrk_mtm sets no bit " + std::to_string(bit) +
                   " (only the console's pedals: 0 clutch, 1 coag, 2 camera, 3 bicoag, 4 "
                   "operator)";
  why += ", so it can never fire; ";
  why += pedal_link == kPedalLinkRos
             ? "wait for one of the console's pedals instead"
             : "wait for one of the console's pedals instead, with pedal_link: \"ros\" on the "
               "device";
  return why;
}

}  // namespace

bool check_pedals(std::string_view pedal_link, uint32_t buttons_used, std::string& why) {
  // What create would refuse, said at check time (a string has no range).
  if (pedal_link != kPedalLinkNone && pedal_link != kPedalLinkRos) {
    why = "dvrk_mtm: pedal_link: '" + std::string(pedal_link) + "': expected \"none\" or \"ros\"";
    return false;
  }
  uint32_t seen = 0;
  if (pedal_link == kPedalLinkRos)
    for (const Pedal& p : kRosPedals) seen |= p.mask;
  const uint32_t refused = buttons_used & ~seen;
  if (refused == 0) return true;
  why = refuse_one(pedal_link, static_cast<uint32_t>(std::countr_zero(refused)));
  const int more = std::popcount(refused) - 1;
  if (more > 0)
    why += " (and " + std::to_string(more) + (more == 1 ? " more button" : " more buttons") +
           " of the scene)";
  return false;
}

}  // namespace vfix::dvrk
