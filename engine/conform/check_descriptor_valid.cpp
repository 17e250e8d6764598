// descriptor-valid: the loader's own checks (ELF, entry point, ABI version,
// descriptor size, kind, interface table, schema) and validate_descriptor
// again on what it registered. A refusal is reported by the runner, which
// loads the plugin before calling this.
#include "conform/check.hpp"
#include "plugin/names.hpp"
#include "plugin/schema.hpp"

namespace vfix::conform {

CheckResult check_descriptor_valid(const Context& c) {
  const vfix_plugin_descriptor& d = c.subject.desc();
  const std::vector<std::string> problems = plugin::validate_descriptor(d);
  CheckResult r;
  if (!problems.empty()) {
    std::string all;
    for (const std::string& p : problems) all += (all.empty() ? "" : "; ") + p;
    r = CheckResult::fail(all);
  } else {
    r = CheckResult::pass(std::string(plugin::kind_name(d.kind)) + " '" + d.name + "' " + d.version +
                          ", " + std::to_string(d.param_count) + " parameters");
  }
  r.note("name", d.name).note("version", d.version).note("kind", std::string(plugin::kind_name(d.kind)));
  r.note("kind_id", std::to_string(d.kind));
  return r;
}

}  // namespace vfix::conform
