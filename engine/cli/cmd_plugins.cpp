// vfix plugins [NAME]... [--json] [--plugins DIR]...
#include <cstdio>
#include <string_view>
#include <vector>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/plugin_env.hpp"
#include "core/json_writer.hpp"
#include "plugin/report.hpp"
#include "plugin/suggest.hpp"

namespace vfix::cli {

int cmd_plugins(int argc, char** argv) {
  const std::vector<OptionSpec> specs = {
      {"json", false, false, "print JSON instead of a table"},
      {"plugins", true, true, "also scan DIR for plugins"},
      {"help", false, false, "show this help"},
  };
  std::string error;
  auto args = Args::parse(argc, argv, 2, specs, &error);
  if (!args) {
    std::fprintf(stderr, "vfix plugins: %s\n", error.c_str());
    return 2;
  }
  if (args->flag("help")) {
    std::printf("%s", usage("plugins", "[NAME]... [options]", specs).c_str());
    std::printf(
        "\nWithout NAME: a table of every plugin found, then each one's parameters, then the "
        "refused libraries.\nWith NAMEs: only those plugins' parameters (a name that is a "
        "plugin of two kinds shows both).\nExit status: 0 listed; 1 a NAME is no plugin found; "
        "2 usage.\n");
    return 0;
  }
  Registry registry;
  load_plugins(registry, args->values("plugins"));
  const std::vector<const plugin::PluginEntry*> all = registry.entries();
  std::vector<const plugin::PluginEntry*> only;
  bool unknown = false;
  for (const std::string& name : args->positional()) {
    bool found = false;
    for (const plugin::PluginEntry* e : all) {
      if (name != e->desc->name) continue;
      found = true;
      bool listed = false;
      for (const plugin::PluginEntry* o : only) listed = listed || o == e;
      if (!listed) only.push_back(e);
    }
    if (found) continue;
    unknown = true;
    std::vector<std::string_view> names;
    for (const plugin::PluginEntry* e : all) names.emplace_back(e->desc->name);
    const std::vector<std::string> near = plugin::suggest_names(name, names);
    std::fprintf(stderr, "vfix plugins: no plugin named '%s'%s\n", name.c_str(),
                 near.empty() ? "" : (" (did you mean '" + near.front() + "'?)").c_str());
  }
  if (unknown) {
    // A library that was refused may be the one that holds the name.
    for (const plugin::Refusal& r : registry.refusals())
      std::fprintf(stderr, "vfix plugins: refused %s\n", r.line().c_str());
    return 1;
  }
  const bool some = !args->positional().empty();
  if (args->flag("json")) {
    JsonWriter w;
    if (some) plugin::write_plugins_json(w, registry, only);
    else plugin::write_plugins_json(w, registry);
    std::printf("%s\n", w.str().c_str());
  } else {
    std::printf("%s", some ? plugin::format_plugins_text(only).c_str()
                           : plugin::format_plugins_text(registry).c_str());
  }
  return 0;
}

}  // namespace vfix::cli
