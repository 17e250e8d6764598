// vfix mesh info FILE [--units U] [--weld-tolerance L] [--json] [--no-clean]
//
// Loads a mesh as the engine would (converted to metres, cleaned) and prints
// what it is, or the error that refuses it.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "core/json_writer.hpp"
#include "core/units.hpp"
#include "geometry/mesh_io.hpp"

namespace vfix::cli {

namespace {

constexpr const char* kUnitsHelp =
    "\n"
    "Mesh files carry no unit. Without --units the file is read as metres and\n"
    "the report says the unit was assumed; CAD and 3D-printing STLs (phantoms\n"
    "among them) are usually in millimetres: give --units mm. A mesh more than\n"
    "10 m across read as metres gets a warning saying so.\n"
    "\n"
    "Exit status: 0 the report was printed (an open or non-manifold mesh loads,\n"
    "with warnings); 1 the file was refused (the message names the file and the\n"
    "line or byte offset); 2 bad usage.\n";

// "0.01 mm", "1e-6" (metres): a non-negative length.
std::optional<double> parse_length(const std::string& text, std::string* why) {
  char* end = nullptr;
  const double x = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || !std::isfinite(x) || x < 0) {
    *why = "expected a non-negative length such as '0.01 mm'";
    return std::nullopt;
  }
  std::string unit(end);
  unit.erase(0, unit.find_first_not_of(' '));
  if (unit.empty()) return x;
  const auto u = units::parse(unit, why);
  if (!u) return std::nullopt;
  if (u->dim != units::Dimension{1, 0, 0, 0}) {
    *why = "'" + unit + "' is " + units::describe(u->dim) + " (expected a length)";
    return std::nullopt;
  }
  return x * u->scale;
}

int mesh_info(const Args& args) {
  if (args.positional().size() != 2) {
    std::fprintf(stderr, "vfix mesh info: expected one FILE (got %zu)\n", args.positional().size() - 1);
    return 2;
  }
  const std::string file = args.positional()[1];
  geometry::LoadOptions options;
  if (auto u = args.value("units")) {
    std::string why;
    const auto unit = units::parse(*u, &why);
    if (!unit) {
      std::fprintf(stderr, "vfix mesh info: --units '%s': %s\n", u->c_str(), why.c_str());
      return 2;
    }
    if (unit->dim != units::Dimension{1, 0, 0, 0} || !(unit->scale > 0)) {
      std::fprintf(stderr, "vfix mesh info: --units '%s' is %s (expected a length: m, cm, mm, ...)\n",
                   u->c_str(), units::describe(unit->dim).c_str());
      return 2;
    }
    options.metres_per_unit = unit->scale;
    options.units_name = *u;
    options.units_given = true;
  }
  if (auto t = args.value("weld-tolerance")) {
    std::string why;
    const auto metres = parse_length(*t, &why);
    if (!metres) {
      std::fprintf(stderr, "vfix mesh info: --weld-tolerance '%s': %s\n", t->c_str(), why.c_str());
      return 2;
    }
    options.weld_tolerance = *metres;
  }
  options.clean = !args.flag("no-clean");
  const bool json = args.flag("json");

  geometry::MeshLoadError error;
  const auto loaded = geometry::load_mesh(file, options, &error);
  if (!loaded) {
    if (json) {
      JsonWriter w;
      w.begin_object().key("error").begin_object();
      w.field("file", error.file).field("where", error.where).field("message", error.message);
      w.field("text", error.text()).end_object().end_object();
      std::printf("%s\n", w.str().c_str());
    }
    std::fprintf(stderr, "vfix mesh info: %s\n", error.text().c_str());
    return 1;
  }
  if (json) {
    JsonWriter w;
    geometry::write_report_json(w, loaded->report);
    std::printf("%s\n", w.str().c_str());
  } else {
    std::printf("%s", geometry::format_report_text(loaded->report).c_str());
  }
  return 0;
}

}  // namespace

int cmd_mesh(int argc, char** argv) {
  const std::vector<OptionSpec> specs = {
      {"units", true, false, "the file's length unit (m, cm, mm, ...); default m, see below"},
      {"json", false, false, "print the report (or the error) as JSON"},
      {"weld-tolerance", true, false, "also weld vertices this close ('0.001 mm'; default: exact only)"},
      {"no-clean", false, false, "report the mesh as read: no welding, dropping or orienting"},
      {"help", false, false, "show this help"},
  };
  std::string error;
  auto args = Args::parse(argc, argv, 2, specs, &error);
  if (!args) {
    std::fprintf(stderr, "vfix mesh: %s\n", error.c_str());
    return 2;
  }
  if (args->flag("help") || args->positional().empty()) {
    std::printf("%s%s", usage("mesh", "info FILE [options]", specs).c_str(), kUnitsHelp);
    return args->flag("help") ? 0 : 2;
  }
  const std::string& sub = args->positional()[0];
  if (sub == "info") return mesh_info(*args);
  std::fprintf(stderr, "vfix mesh: unknown subcommand '%s' (expected 'info')\n", sub.c_str());
  return 2;
}

}  // namespace vfix::cli
