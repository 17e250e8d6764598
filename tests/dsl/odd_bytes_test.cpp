// Odd bytes in a script (issue 21): a NUL, a UTF-8 byte order mark, a file
// saved as UTF-16, a bare CR, other control characters, and nan/inf where a
// number goes. Each gets a diagnostic that names it, the rest of the file is
// still read and reported, and nothing a report echoes stops a C string or
// moves a terminal's cursor.
#include <gtest/gtest.h>

#include <string>
#include <string_view>
#include <vector>

#include "dsl/lexer.hpp"
#include "dsl/parser.hpp"
#include "dsl/source.hpp"
#include "support.hpp"

// A namespace of its own: the tests build as one unity source, and the
// other files' helpers (Parsed, kScene) live in vfix::dsl's anonymous one.
namespace vfix::dsl::odd_bytes {
namespace {

using namespace std::string_literals;
using test::TempDir;

constexpr const char* kScene = "device master = sim_master()\nmode m = position_following()\n";

struct Parsed {
  SourceSet sources;
  std::vector<Token> tokens;
  std::vector<Stmt> stmts;
  std::vector<Message> messages;
};

Parsed parse_text(std::string text) {
  Parsed out;
  out.sources.add("t.vfx", "/t.vfx", std::move(text));
  Reporter reporter(out.sources, 50);
  out.tokens = lex(out.sources, 0, &reporter);
  out.stmts = parse(out.sources, out.tokens, &reporter);
  out.messages = reporter.take();
  return out;
}

std::string summaries(const std::vector<Message>& ms) {
  std::string s;
  for (const Message& m : ms)
    s += std::to_string(m.line) + ":" + std::to_string(m.column) + " " + m.summary + "\n";
  return s;
}

bool has_raw_control(std::string_view s) {
  for (const char c : s)
    if ((static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t') || c == 0x7F) return true;
  return false;
}

// --- NUL ---------------------------------------------------------------------

TEST(OddBytes, ANulIsNamedAtItsLineAndColumnAndTheRestIsRead) {
  const Parsed p = parse_text("let a = 2 mm\nlet b = 1 \0 mm\nlet c = 3 N\n"s);
  ASSERT_EQ(p.messages.size(), 1u) << summaries(p.messages);
  EXPECT_EQ(p.messages[0].summary, "unexpected character U+0000 (a NUL byte)");
  EXPECT_EQ(p.messages[0].line, 2u);
  EXPECT_EQ(p.messages[0].column, 11u);
  // The statement after the NUL is there.
  ASSERT_FALSE(p.stmts.empty());
  EXPECT_EQ(p.stmts.back().name.name, "c");
}

TEST(OddBytes, ANulDoesNotTruncateTheReport) {
  const CompileResult r =
      test::compile("let a = 1 \0 mm\n"s + kScene + "fixture f = no_such_plugin()\n");
  ASSERT_EQ(r.error_count, 2u) << r.render();
  const std::string out = r.render();
  EXPECT_EQ(out.find('\0'), std::string::npos);
  // Printed with "%s", the report reaches its last line.
  EXPECT_EQ(std::string(out.c_str()), out);
  EXPECT_NE(out.find("test.vfx:1:11: error: unexpected character U+0000 (a NUL byte)\n"
                     "    1 | let a = 1 \\0 mm\n"
                     "      |           ^~\n"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("test.vfx:4:13: error: unknown fixture plugin 'no_such_plugin'"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("2 errors\n"), std::string::npos) << out;
}

TEST(OddBytes, ControlCharactersInAStringAreRefused) {
  const Parsed p = parse_text("include \"a\0b.vfx\"\n"s);
  ASSERT_EQ(p.messages.size(), 1u) << summaries(p.messages);
  EXPECT_EQ(p.messages[0].summary, "control character U+0000 in a string");
  EXPECT_EQ(p.messages[0].column, 11u);
  EXPECT_EQ(p.tokens[1].kind, Tok::kError);
  // A tab is fine; a CRLF line end after an open string is one error.
  EXPECT_TRUE(parse_text("include \"a\tb.vfx\"").messages.empty());
  const Parsed crlf = parse_text("include \"open\r\nrate 1 kHz\r\n");
  ASSERT_EQ(crlf.messages.size(), 1u) << summaries(crlf.messages);
  EXPECT_EQ(crlf.messages[0].summary, "unterminated string");
}

// --- UTF-8 byte order mark ---------------------------------------------------

TEST(OddBytes, AUtf8ByteOrderMarkIsSkipped) {
  std::string text = "\xEF\xBB\xBFrate 1 kHz\n";
  EXPECT_EQ(prepare_script_text(text), "");
  EXPECT_EQ(text, "rate 1 kHz\n");
  // Through the compiler: no error, and columns count from after the mark.
  const CompileResult ok = test::compile("\xEF\xBB\xBF"s + kScene);
  EXPECT_TRUE(ok.ok()) << ok.render();
  const CompileResult bad = test::compile("\xEF\xBB\xBFlet x = zz\n"s + kScene);
  ASSERT_EQ(bad.diagnostics.size(), 1u) << bad.render();
  EXPECT_EQ(bad.diagnostics[0].column, 9u);
  EXPECT_EQ(bad.diagnostics[0].source_line, "let x = zz");
}

TEST(OddBytes, AByteOrderMarkAfterTheStartIsNotSkipped) {
  const CompileResult r = test::compile(kScene + "\xEF\xBB\xBFrate 1 kHz\n"s);
  ASSERT_EQ(r.error_count, 1u) << r.render();
  EXPECT_EQ(r.diagnostics[0].summary, "unexpected character '\xEF\xBB\xBF' (U+FEFF)");
  // Echoed visibly, not as an invisible character.
  EXPECT_NE(r.render().find("| \\u{FEFF}rate 1 kHz\n"), std::string::npos) << r.render();
}

// --- UTF-16 and UTF-32 -------------------------------------------------------

std::string utf16(std::string_view ascii, bool little, bool mark) {
  std::string out;
  if (mark) out += little ? "\xFF\xFE" : "\xFE\xFF";
  for (const char c : ascii) {
    out += little ? c : '\0';
    out += little ? '\0' : c;
  }
  return out;
}

TEST(OddBytes, Utf16IsNamedWithItsByteOrder) {
  const std::string le = "the file is UTF-16 (little-endian); save it as UTF-8";
  const std::string be = "the file is UTF-16 (big-endian); save it as UTF-8";
  for (const bool mark : {true, false}) {
    std::string a = utf16("rate 1 kHz\n", true, mark);
    EXPECT_EQ(prepare_script_text(a), le) << mark;
    std::string b = utf16("rate 1 kHz\n", false, mark);
    EXPECT_EQ(prepare_script_text(b), be) << mark;
  }
  std::string x = "\xFF\xFE\0\0r\0\0\0"s;
  EXPECT_EQ(prepare_script_text(x), "the file is UTF-32 (little-endian); save it as UTF-8");
  // UTF-8 with a stray NUL or two is UTF-8 (the lexer names the NUL).
  std::string y = "let a = 1\0 mm\nlet b\0 = 2 mm\n"s;
  const std::string y0 = y;
  EXPECT_EQ(prepare_script_text(y), "");
  EXPECT_EQ(y, y0);
}

TEST(OddBytes, AUtf16ScriptIsOneErrorNamingTheFile) {
  TempDir dir;
  const auto main = dir.write("wide.vfx", utf16(kScene, true, true));
  const CompileResult r = compile_file(main, test::bundled_plugins());
  ASSERT_EQ(r.diagnostics.size(), 1u) << r.render();
  EXPECT_EQ(r.render(), main.string() +
                            ": error: the file is UTF-16 (little-endian); save it as UTF-8\n"
                            "1 error\n");
  // An include: at the include, naming the included file.
  dir.write("inc.vfx", utf16(kScene, false, false));
  const auto top = dir.write("top.vfx", "include \"inc.vfx\"\n");
  const CompileResult i = compile_file(top, test::bundled_plugins());
  ASSERT_GE(i.diagnostics.size(), 1u);
  EXPECT_EQ(i.diagnostics[0].line, 1u);
  EXPECT_EQ(i.diagnostics[0].summary,
            (dir.path() / "inc.vfx").string() +
                ": the file is UTF-16 (big-endian); save it as UTF-8");
}

// --- bare CR and other control characters in echoed lines ------------------

TEST(OddBytes, ABareCrIsWarnedAboutOnceAndEchoedAsBackslashR) {
  const CompileResult r = test::compile("let x = zz\rlet y = 2 mm\r" + std::string(kScene));
  ASSERT_EQ(r.error_count, 1u) << r.render();
  ASSERT_EQ(r.diagnostics.size(), 2u) << r.render();
  // In source order: the error at 1:9, then the warning at the CR.
  EXPECT_EQ(r.diagnostics[1].severity, Severity::kWarning);
  EXPECT_EQ(r.diagnostics[1].summary,
            "a carriage return (\\r) without a line feed is not a line break");
  EXPECT_EQ(r.diagnostics[1].column, 11u);
  const std::string out = r.render();
  EXPECT_FALSE(has_raw_control(out)) << out;
  EXPECT_NE(out.find("test.vfx:1:9: error: unknown identifier 'zz'\n"
                     "    1 | let x = zz\\rlet y = 2 mm\\rdevice master = sim_master()\n"
                     "      |         ^~\n"),
            std::string::npos)
      << out;
  // CRLF line ends are line ends, not warned about.
  const CompileResult crlf = test::compile("device master = sim_master()\r\nmode m = position_following()\r\n");
  EXPECT_TRUE(crlf.ok()) << crlf.render();
  EXPECT_TRUE(crlf.diagnostics.empty()) << crlf.render();
}

TEST(OddBytes, ABareCrInACommentIsWarnedAbout) {
  // Saved with CR line ends, the comment runs on to the end of the file.
  const Parsed p = parse_text("# scene\rrate 1 kHz\r");
  ASSERT_EQ(p.messages.size(), 1u) << summaries(p.messages);
  EXPECT_TRUE(p.messages[0].warning);
  EXPECT_EQ(p.messages[0].column, 8u);
}

TEST(OddBytes, TheCaretSitsUnderAnEscapedCharacter) {
  Diagnostic d;
  d.file = "a.vfx";
  d.line = 1;
  d.column = 4;  // after "a", CR, "b": the x
  d.length = 1;
  d.summary = "s";
  d.source_line = "a\rbx\x1B\xFF" "y";
  EXPECT_EQ(d.render(),
            "a.vfx:1:4: error: s\n"
            "    1 | a\\rbx\\x1B\\xFFy\n"
            "      |     ^\n");
  d.column = 2;  // on the CR: the caret covers its escape
  EXPECT_EQ(d.render(),
            "a.vfx:1:2: error: s\n"
            "    1 | a\\rbx\\x1B\\xFFy\n"
            "      |  ^~\n");
  d.column = 6;  // on the byte that is not UTF-8
  d.length = 2;
  EXPECT_EQ(d.render(),
            "a.vfx:1:6: error: s\n"
            "    1 | a\\rbx\\x1B\\xFFy\n"
            "      |          ^~~~~\n");
}

TEST(OddBytes, PrintableEscapesWhatATerminalWouldNotShow) {
  EXPECT_EQ(printable("a\0b\rc\td\x7F"s), "a\\0b\\rc\td\\x7F");
  EXPECT_EQ(printable("x\ny"), "x\\ny");
  EXPECT_EQ(printable("x\ny", true), "x\ny");
  // Bidirectional overrides and zero-width characters would hide or reorder
  // the line; other non-ASCII text is kept.
  EXPECT_EQ(printable("a\u202Eb\u200Bc \u00b5m \u00e9"), "a\\u{202E}b\\u{200B}c \u00b5m \u00e9");
  EXPECT_EQ(printable("\xC2\x85"), "\\u{0085}");
  EXPECT_EQ(printable("\xC3("), "\\xC3(");
}

TEST(OddBytes, SummariesAndDetailsAreEscapedToo) {
  Diagnostic d;
  d.file = "a.vfx";
  d.summary = "cannot read 'a\0b'"s;
  d.detail = "one\ntwo\r"s;
  EXPECT_EQ(d.render(), "a.vfx: error: cannot read 'a\\0b'\n  one\ntwo\\r\n");
}

// --- nan and inf -------------------------------------------------------------

TEST(OddBytes, NanAndInfAreNotValues) {
  const Parsed p = parse_text(
      "device master = sim_master(period: inf s, point_a: (1, NaN, 2) mm)\n"
      "let a = -Infinity\nlet b = nan\nlet c = INF N\nlet d = 2 mm\n");
  ASSERT_EQ(p.messages.size(), 4u) << summaries(p.messages);
  EXPECT_EQ(summaries(p.messages),
            "1:36 a number must be finite; inf is not a value\n"
            "2:10 a number must be finite; Infinity is not a value\n"
            "3:9 a number must be finite; nan is not a value\n"
            "4:9 a number must be finite; INF is not a value\n");
  EXPECT_EQ(p.messages[3].length, 5u);  // the unit with it
  // Nothing about ')' and the statements after are read.
  EXPECT_EQ(p.stmts.back().name.name, "d");
  // The same through the compiler: no "unknown identifier".
  const CompileResult r = test::compile("let x = (1, nan, 2) mm\n"s + kScene);
  ASSERT_EQ(r.error_count, 1u) << r.render();
  EXPECT_EQ(r.diagnostics[0].summary, "a number must be finite; nan is not a value");
}

TEST(OddBytes, NanAndInfCannotBeNames) {
  const Parsed p = parse_text("let inf = 2 mm\nlet nanny = 3 mm\nlet x = nanny\n");
  ASSERT_EQ(p.messages.size(), 1u) << summaries(p.messages);
  EXPECT_EQ(p.messages[0].summary, "'inf' cannot be a name: it reads as a number");
  // An argument may still be called so, and a name may begin with one.
  EXPECT_TRUE(parse_text("device master = sim_master(inf: 1)").messages.empty());
}

}  // namespace
}  // namespace vfix::dsl::odd_bytes
