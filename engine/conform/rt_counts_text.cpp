#include "conform/rt_counts_text.hpp"

namespace vfix::conform {

std::string describe(const rt::Counts& c) {
  std::string what;
  auto add = [&](uint64_t count, const char* name) {
    if (count > 0) what += (what.empty() ? "" : ", ") + std::to_string(count) + " " + name;
  };
  add(c.allocations, "allocations");
  add(c.frees, "frees");
  add(c.locks, "locks");
  add(c.throws, "throws");
  return what;
}

}  // namespace vfix::conform
