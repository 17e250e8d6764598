// descriptor-valid: the loader's own checks (ELF, entry point, ABI version,
// init, the factory's functions, descriptor size, kind, interface table,
// schema), validate_descriptor again on what it registered, and the
// factory's promises: a count of at least one, a descriptor for each index
// below it and NULL at it, the same static descriptor and table at every
// call, NULL for an interface id it does not provide, and names unique per
// kind within the library. A refusal is reported by the runner, which
// loads the plugin before calling this.
#include "conform/check.hpp"
#include "plugin/loader.hpp"
#include "plugin/names.hpp"
#include "plugin/schema.hpp"

#include <string_view>

namespace vfix::conform {

namespace {

std::vector<std::string> factory_problems(const plugin::PluginEntry& e) {
  std::vector<std::string> p;
  const vfix_plugin_factory& f = *e.factory;
  const uint32_t count = f.get_plugin_count(&f);
  if (count == 0) p.push_back("get_plugin_count returned 0");
  if (e.index >= count)
    p.push_back("get_plugin_count returned " + std::to_string(count) + ", but plugin #" +
                std::to_string(e.index) + " was loaded from it");
  if (f.get_plugin_descriptor(&f, count) != nullptr)
    p.push_back("get_plugin_descriptor(" + std::to_string(count) +
                ") (the count) did not return NULL");
  if (f.get_plugin_descriptor(&f, e.index) != e.desc)
    p.push_back("get_plugin_descriptor(" + std::to_string(e.index) +
                ") returned another descriptor the second time (it must be static)");
  const std::string id(plugin::interface_id(e.desc->kind, e.abi.major));
  if (f.get_interface(&f, e.index, id.c_str()) != e.api)
    p.push_back("get_interface(\"" + id + "\") returned another table the second time");
  if (f.get_interface(&f, e.index, "vfix.no-such-interface/1") != nullptr)
    p.push_back("get_interface(\"vfix.no-such-interface/1\") did not return NULL");
  for (uint32_t i = 0; i < count && i < 4096; ++i) {
    if (i == e.index) continue;
    const vfix_plugin_descriptor* other = f.get_plugin_descriptor(&f, i);
    if (other != nullptr && other->struct_size >= sizeof(vfix_plugin_descriptor) &&
        other->kind == e.desc->kind && other->name != nullptr &&
        std::string_view(other->name) == e.desc->name)
      p.push_back("plugin #" + std::to_string(i) + " of the library has the same kind and name");
  }
  return p;
}

}  // namespace

CheckResult check_descriptor_valid(const Context& c) {
  const plugin::PluginEntry& e = c.subject.entry();
  const vfix_plugin_descriptor& d = c.subject.desc();
  std::vector<std::string> problems = plugin::validate_descriptor(d, e.api, e.abi.major);
  for (std::string& p : factory_problems(e)) problems.push_back(std::move(p));
  if (!c.subject.refused().empty())
    problems.push_back("the loader refused part of the library: " + c.subject.refused());
  CheckResult r;
  if (!problems.empty()) {
    std::string all;
    for (const std::string& p : problems) all += (all.empty() ? "" : "; ") + p;
    r = CheckResult::fail(all);
  } else {
    r = CheckResult::pass(std::string(plugin::kind_name(d.kind)) + " '" + d.name + "' " + d.version +
                          ", " + std::to_string(d.param_count) + " parameters, ABI " +
                          plugin::version_text(e.abi) +
                          (e.abi.major < 2 ? " (adapted)" : ""));
  }
  r.note("name", d.name).note("version", d.version).note("kind", std::string(plugin::kind_name(d.kind)));
  r.note("kind_id", std::to_string(d.kind));
  r.note("abi", plugin::version_text(e.abi));
  r.note("plugin_index", std::to_string(e.index));
  r.note("plugin_count", std::to_string(c.subject.plugin_count()));
  return r;
}

}  // namespace vfix::conform
