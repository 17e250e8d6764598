// device-check: a device's optional scene check ("vfix.device-check/1",
// <vfix/device_check.h>) keeps the promises the compiler relies on. The
// table is static (the same at a second get_interface) and usable; the
// defaults pass a scene that waits for no button (a device whose own
// defaults refuse every script is refused everything); each button bit
// alone gives the same answer twice (a pure function) and a refusal has a
// reason; a reason cut to a short buffer ends in a NUL inside it and writes
// nothing past it, and a zero-sized buffer is left untouched. A device
// without the table PASSes: it accepts every scene.
#include "conform/check.hpp"
#include "plugin/device_check.hpp"

#include <array>
#include <cstring>

namespace vfix::conform {
namespace {

constexpr char kUntouched = 0x7f;
// Room a host gives a reason (engine/plugin/device_check.cpp gives 1024).
constexpr std::size_t kRoom = 1024;

struct Answer {
  int32_t code = 0;
  std::string reason;  // what came back, up to its NUL
  bool terminated = true;
};

Answer ask(const vfix_device_check_api& api, const plugin::ParamSet& v, uint32_t buttons) {
  std::array<char, kRoom> buf;
  buf.fill(kUntouched);
  Answer a;
  a.code = api.check_scene(v.data(), v.size(), buttons, buf.data(), buf.size());
  const void* nul = std::memchr(buf.data(), '\0', buf.size());
  a.terminated = nul != nullptr;
  if (a.code != 0 && a.terminated) a.reason = buf.data();
  return a;
}

}  // namespace

CheckResult check_device_check(const Context& c) {
  const plugin::PluginEntry& e = c.subject.entry();
  const void* table = plugin::query_device_check(*e.factory, e.index, e.kind, e.abi.major);
  if (table == nullptr)
    return CheckResult::pass(std::string("no ") + VFIX_DEVICE_CHECK_INTERFACE +
                             " table (it is optional): every scene passes");
  if (std::optional<std::string> bad = plugin::device_check_problem(table))
    return CheckResult::fail(*bad);
  if (plugin::query_device_check(*e.factory, e.index, e.kind, e.abi.major) != table)
    return CheckResult::fail(std::string("get_interface(\"") + VFIX_DEVICE_CHECK_INTERFACE +
                             "\") returned another table the second time (it must be static)");
  const auto& api = *static_cast<const vfix_device_check_api*>(table);
  const plugin::ParamSet defaults = c.subject.defaults();

  const Answer none = ask(api, defaults, 0);
  if (none.code != 0)
    return CheckResult::fail("refuses its defaults in a scene with no button rule: " +
                             (none.terminated ? none.reason : std::string("(no NUL)")));

  int refused = 0;
  int first = -1;
  for (uint32_t bit = 0; bit < 32; ++bit) {
    const Answer a = ask(api, defaults, 1u << bit), b = ask(api, defaults, 1u << bit);
    const std::string which = "button bit " + std::to_string(bit) + " alone";
    if ((a.code == 0) != (b.code == 0) || a.reason != b.reason)
      return CheckResult::fail(which + ": two calls gave two answers (check_scene must be a pure "
                               "function of its arguments)");
    if (a.code == 0) continue;
    if (!a.terminated)
      return CheckResult::fail(which + ": the reason has no NUL within its " +
                               std::to_string(kRoom) + " bytes");
    if (a.reason.empty()) return CheckResult::fail(which + ": refused without a reason");
    ++refused;
    if (first < 0) first = static_cast<int>(bit);
  }

  std::string cut = "no button is refused alone, so no reason was cut";
  if (first >= 0) {
    const uint32_t buttons = 1u << static_cast<uint32_t>(first);
    // A short buffer inside a larger one: what lies past error_size must
    // stay as it was.
    constexpr std::size_t kShort = 8;
    std::array<char, 256> buf;
    buf.fill(kUntouched);
    if (api.check_scene(defaults.data(), defaults.size(), buttons, buf.data(), kShort) == 0)
      return CheckResult::fail("button bit " + std::to_string(first) +
                               " was refused with room for a reason, accepted with " +
                               std::to_string(kShort) + " bytes");
    for (std::size_t i = kShort; i < buf.size(); ++i)
      if (buf[i] != kUntouched)
        return CheckResult::fail("with error_size " + std::to_string(kShort) +
                                 ", check_scene wrote byte " + std::to_string(i) +
                                 " (it must truncate the reason, not overrun the buffer)");
    if (std::memchr(buf.data(), '\0', kShort) == nullptr)
      return CheckResult::fail("a reason cut to " + std::to_string(kShort) +
                               " bytes has no NUL within them");
    buf.fill(kUntouched);
    api.check_scene(defaults.data(), defaults.size(), buttons, buf.data(), 0);
    for (const char ch : buf)
      if (ch != kUntouched)
        return CheckResult::fail("with error_size 0, check_scene wrote into the buffer");
    cut = "a reason cut to 8 bytes ends in a NUL and writes no further";
  }
  return CheckResult::pass("the table is static; the defaults pass with no button rule; " +
                           std::to_string(refused) +
                           " of 32 button bits refused alone, each with a reason; " + cut)
      .metric("refused_bits", refused);
}

}  // namespace vfix::conform
