// Refused at dlopen: linked against libvfixtest_absent.so.3, which the
// runtime loader cannot find (no rpath to it, not on any library path).
#include "handmade.hpp"

extern "C" int vfixtest_absent_answer(void);

namespace {
void* create_needing_the_helper(const vfix_host*, const vfix_param_value*, char*, size_t) {
  static int instance = vfixtest_absent_answer();
  return &instance;
}
}  // namespace

HANDMADE_ENTRY([] {
  handmade::Plugin d = handmade::fixture("missing_dep");
  d.create = &create_needing_the_helper;
  return d;
}())
