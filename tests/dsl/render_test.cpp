// Diagnostic::render and CompileResult::render: the exact text.
#include <gtest/gtest.h>

#include "dsl/compile.hpp"
#include "support.hpp"

namespace vfix::dsl {
namespace {

Diagnostic make(uint32_t line, uint32_t column, uint32_t length, std::string source,
                std::string detail = {}) {
  Diagnostic d;
  d.file = "scripts/bad.vfx";
  d.line = line;
  d.column = column;
  d.length = length;
  d.summary = "unknown fixture plugin 'surface_follow'";
  d.detail = std::move(detail);
  d.source_line = std::move(source);
  return d;
}

TEST(Render, TheFormat) {
  const Diagnostic d = make(3, 17, 14, "fixture guide = surface_follow(surface)",
                            "did you mean 'surface_following'?");
  EXPECT_EQ(d.render(),
            "scripts/bad.vfx:3:17: error: unknown fixture plugin 'surface_follow'\n"
            "    3 | fixture guide = surface_follow(surface)\n"
            "      |                 ^~~~~~~~~~~~~~\n"
            "  did you mean 'surface_following'?\n");
}

TEST(Render, NoDetailNoDetailLine) {
  const Diagnostic d = make(3, 1, 1, "x");
  EXPECT_EQ(d.render(),
            "scripts/bad.vfx:3:1: error: unknown fixture plugin 'surface_follow'\n"
            "    3 | x\n"
            "      | ^\n");
}

TEST(Render, GutterGrowsWithTheLineNumber) {
  const Diagnostic d = make(1234, 2, 2, "abc");
  EXPECT_EQ(d.render(),
            "scripts/bad.vfx:1234:2: error: unknown fixture plugin 'surface_follow'\n"
            "    1234 | abc\n"
            "         |  ^~\n");
}

TEST(Render, TabsStayTabsUnderTheCaret) {
  const Diagnostic d = make(2, 4, 3, "\t\tx foo");
  EXPECT_EQ(d.render(),
            "scripts/bad.vfx:2:4: error: unknown fixture plugin 'surface_follow'\n"
            "    2 | \t\tx foo\n"
            "      | \t\t ^~~\n");
}

TEST(Render, ColumnsAreCodePoints) {
  // "é" and "µ" take two bytes: one column, one space of padding each.
  const Diagnostic d = make(1, 6, 2, "\u00e9\u00b5 = 5 xx");
  EXPECT_EQ(d.render(),
            "scripts/bad.vfx:1:6: error: unknown fixture plugin 'surface_follow'\n"
            "    1 | \u00e9\u00b5 = 5 xx\n"
            "      |      ^~\n");
}

TEST(Render, WithoutAPosition) {
  Diagnostic d;
  d.file = "a.vfx";
  d.summary = "no mode";
  d.detail = "a scene needs at least one";
  EXPECT_EQ(d.render(), "a.vfx: error: no mode\n  a scene needs at least one\n");
  d.severity = Severity::kWarning;
  d.detail.clear();
  EXPECT_EQ(d.render(), "a.vfx: warning: no mode\n");
}

TEST(Render, ResultSummaryLine) {
  CompileResult r;
  EXPECT_EQ(r.render(), "");
  Diagnostic e;
  e.file = "a.vfx";
  e.summary = "x";
  Diagnostic w = e;
  w.severity = Severity::kWarning;
  r.diagnostics = {e, w};
  r.error_count = 1;
  EXPECT_EQ(r.render(), "a.vfx: error: x\na.vfx: warning: x\n1 error, 1 warning\n");
  r.diagnostics = {e, e, w, w};
  r.error_count = 2;
  EXPECT_EQ(r.render().substr(r.render().rfind("2 errors")), "2 errors, 2 warnings\n");
  r.diagnostics = {w};
  r.error_count = 0;
  EXPECT_EQ(r.render(), "a.vfx: warning: x\n1 warning\n");
}

TEST(Render, ACaretPastTheLineEnd) {
  // Where something is missing at the end of a line.
  const CompileResult r = test::compile("let a =\n", "end.vfx");
  ASSERT_EQ(r.diagnostics.size(), 3u) << r.render();  // and no master, no mode
  EXPECT_EQ(r.diagnostics[0].render().substr(r.diagnostics[0].render().find('\n') + 1),
            "    1 | let a =\n"
            "      |        ^\n");
}

TEST(Render, TooManyErrorsAreCounted) {
  std::string text = "device master = sim_master()\nmode m = position_following()\n";
  for (int i = 0; i < 60; ++i) text += "let x" + std::to_string(i) + " = nope\n";
  CompileOptions o;
  o.max_errors = 10;
  const CompileResult r =
      compile_text(text, test::source_dir() / "scripts/many.vfx", test::bundled_plugins(), o);
  EXPECT_EQ(r.error_count, 60u);
  EXPECT_EQ(r.diagnostics.size(), 10u);
  EXPECT_NE(r.render().find("\n60 errors\n"), std::string::npos);
}

}  // namespace
}  // namespace vfix::dsl
