// vfix plugins [--json] [--plugins DIR]...
#include <cstdio>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/plugin_env.hpp"
#include "core/json_writer.hpp"
#include "plugin/report.hpp"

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
    std::printf("%s", usage("plugins", "[options]", specs).c_str());
    return 0;
  }
  Registry registry;
  load_plugins(registry, args->values("plugins"));
  if (args->flag("json")) {
    JsonWriter w;
    plugin::write_plugins_json(w, registry);
    std::printf("%s\n", w.str().c_str());
  } else {
    std::printf("%s", plugin::format_plugins_text(registry).c_str());
  }
  return 0;
}

}  // namespace vfix::cli
