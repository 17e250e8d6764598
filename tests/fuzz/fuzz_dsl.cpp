// libFuzzer target over the DSL front end: every input is compiled as a
// script (compile_text) against the plugins of the build tree, standing for
// a file in scripts/ so that its includes of common/ resolve. Whatever the
// input, the compiler must return (no crash, leak, UB or hang), and what it
// returns must hold together: a spec exactly when there is no error, every
// message with a summary and a sane position and printable once rendered,
// and a spec whose indices and names all resolve. Built with clang under
// VFIX_BUILD_FUZZERS; replay_main.cpp drives it over the corpus in ordinary
// builds (the dsl.corpus_replay test).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "dsl/compile.hpp"
#include "plugin/registry.hpp"
#include "scene/scene_spec.hpp"

namespace {

[[noreturn]] void fail(const char* what, std::string_view detail = {}) {
  std::fprintf(stderr, "fuzz_dsl invariant broken: %s %.*s\n", what,
               static_cast<int>(detail.size()), detail.data());
  std::abort();
}

const vfix::plugin::Registry& registry() {
  // Leaked on purpose: the plugins stay loaded for the whole run.
  static const vfix::plugin::Registry* r = [] {
    auto* reg = new vfix::plugin::Registry;
    reg->scan_directory(VFIX_FUZZ_PLUGIN_DIR);
    if (reg->entries().empty()) fail("no plugins in", VFIX_FUZZ_PLUGIN_DIR);
    return reg;
  }();
  return *r;
}

bool has_mode(const vfix::SceneSpec& s, const std::string& name) {
  for (const auto& m : s.modes)
    if (m.name == name) return true;
  return false;
}

void check_spec(const vfix::SceneSpec& s) {
  if (!s.master) fail("a spec without a master");
  if (s.modes.empty()) fail("a spec without a mode");
  if (!s.start_mode.empty() && !has_mode(s, s.start_mode)) fail("unknown start mode", s.start_mode);
  for (std::size_t i = 0; i < s.nodes.size(); ++i) {
    const vfix::CompositionNode& n = s.nodes[i];
    for (uint32_t c : n.children)
      if (c >= i) fail("a node's child is not before it");
    if (n.op == vfix::CompositionNode::Op::kFixture && n.fixture >= s.fixtures.size())
      fail("a leaf names no fixture");
    if (n.op != vfix::CompositionNode::Op::kFixture && n.children.empty())
      fail("an inner node without children");
  }
  for (const auto& m : s.modes)
    if (m.fixtures && *m.fixtures >= s.nodes.size()) fail("a mode's fixtures name no node");
  for (const auto& r : s.rules) {
    if (r.actions.empty()) fail("a rule without actions");
    for (const auto& m : r.in_modes)
      if (!has_mode(s, m)) fail("a rule's in names no mode", m);
    for (const auto& a : r.actions)
      if (const auto* sw = std::get_if<vfix::SwitchAction>(&a); sw && !has_mode(s, sw->mode))
        fail("a switch to no mode", sw->mode);
  }
}

void check(const vfix::dsl::CompileResult& r, uint32_t max_errors) {
  uint32_t errors = 0;
  for (const auto& d : r.diagnostics) {
    if (d.summary.empty()) fail("a message without a summary");
    if (d.line > 0 && (d.column == 0 || d.length == 0)) fail("a position without a column");
    if (d.severity == vfix::dsl::Severity::kError) ++errors;
    // What a report echoes is printable: a NUL would cut it short where it
    // is printed with "%s", a CR or an escape sequence would move the
    // terminal's cursor.
    for (const char c : d.render())
      if ((static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t') || c == 0x7F)
        fail("a control character in a rendered message", d.summary);
  }
  if (errors > r.error_count) fail("more error messages than errors");
  if (r.ok() != (r.error_count == 0)) fail("a spec and errors, or neither");
  if (r.error_count > 0 && errors == 0 && max_errors > 0) fail("errors counted but none shown");
  if (errors > max_errors) fail("more errors shown than the limit");
  if (r.ok()) check_spec(*r.spec);
  (void)r.render();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  registry();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  // Mostly the default limit; now and then a small one (0 included), so
  // that what is counted past the limit is exercised too.
  vfix::dsl::CompileOptions options;
  if (size % 13 == 0) options.max_errors = static_cast<uint32_t>(size % 5);
  check(vfix::dsl::compile_text(text, std::string(VFIX_FUZZ_SCRIPTS_DIR) + "/fuzz.vfx", registry(), options),
        options.max_errors);
  return 0;
}
