// TEMPORARY, built only while engine/dsl/ has no compile_file (the DSL front
// end is being written on another branch; see engine/cli/CMakeLists.txt):
// every script is refused with a message that says so, so that the rest of
// `vfix run` and `vfix check` build, link and can be tested by flags.
// Delete this file once the DSL is merged.
#include "dsl/compile.hpp"

namespace vfix::dsl {

std::string Diagnostic::render() const {
  std::string out = file;
  if (line > 0) out += ":" + std::to_string(line) + ":" + std::to_string(column);
  out += std::string(": ") + (severity == Severity::kError ? "error" : "warning") + ": " + summary;
  out += "\n";
  if (!detail.empty()) out += detail + "\n";
  return out;
}

std::string CompileResult::render() const {
  std::string out;
  for (const Diagnostic& d : diagnostics) out += d.render();
  return out;
}

CompileResult compile_text(std::string_view, const std::filesystem::path& name,
                           const plugin::Registry&, const CompileOptions&) {
  CompileResult r;
  Diagnostic d;
  d.file = name.string();
  d.summary = "this build of vfix has no DSL front end (engine/dsl is not merged yet)";
  r.diagnostics.push_back(d);
  r.error_count = 1;
  return r;
}

CompileResult compile_file(const std::filesystem::path& script, const plugin::Registry& registry,
                           const CompileOptions& options) {
  return compile_text({}, script, registry, options);
}

std::vector<std::filesystem::path> needed_plugin_dirs(const std::filesystem::path&) { return {}; }

}  // namespace vfix::dsl
