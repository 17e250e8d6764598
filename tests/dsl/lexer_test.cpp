// The lexer: tokens, numbers, units, strings, comments, UTF-8 columns.
#include "dsl/lexer.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace vfix::dsl {
namespace {

struct Lexed {
  SourceSet sources;
  std::vector<Token> tokens;
  std::vector<Message> messages;
};

Lexed lex_text(std::string_view text) {
  Lexed out;
  out.sources.add("t.vfx", "/t.vfx", std::string(text));
  Reporter reporter(out.sources, 50);
  out.tokens = lex(out.sources, 0, &reporter);
  out.messages = reporter.take();
  return out;
}

std::vector<Tok> kinds(const Lexed& l) {
  std::vector<Tok> k;
  for (const Token& t : l.tokens) k.push_back(t.kind);
  return k;
}

TEST(Lexer, KeywordsNamesAndPunctuation) {
  const Lexed l = lex_text("fixture guide = priority(a, b) + c -> on: [x] < <= > >= * / ^ stop in");
  EXPECT_EQ(kinds(l),
            (std::vector<Tok>{Tok::kFixture,      Tok::kIdent, Tok::kAssign,    Tok::kIdent,
                              Tok::kLParen,       Tok::kIdent, Tok::kComma,     Tok::kIdent,
                              Tok::kRParen,       Tok::kPlus,  Tok::kIdent,     Tok::kArrow,
                              Tok::kOn,           Tok::kColon, Tok::kLBracket,  Tok::kIdent,
                              Tok::kRBracket,     Tok::kLess,  Tok::kLessEqual, Tok::kGreater,
                              Tok::kGreaterEqual, Tok::kStar,  Tok::kSlash,     Tok::kCaret,
                              Tok::kStop,         Tok::kIn,    Tok::kEnd}));
  EXPECT_TRUE(l.messages.empty());
  EXPECT_EQ(l.tokens[1].text, "guide");
}

TEST(Lexer, EveryKeyword) {
  const Lexed l = lex_text(
      "plugins include rate ramp watchdog let device model curve fixture mode start on in stop "
      "true false");
  EXPECT_EQ(kinds(l),
            (std::vector<Tok>{Tok::kPlugins, Tok::kInclude, Tok::kRate, Tok::kRamp, Tok::kWatchdog,
                              Tok::kLet, Tok::kDevice, Tok::kModel, Tok::kCurve, Tok::kFixture,
                              Tok::kMode, Tok::kStart, Tok::kOn, Tok::kIn, Tok::kStop, Tok::kTrue,
                              Tok::kFalse, Tok::kEnd}));
  for (const Token& t : l.tokens) {
    if (t.kind == Tok::kEnd) continue;
    EXPECT_TRUE(is_keyword(t.kind)) << t.text;
  }
  EXPECT_TRUE(starts_statement(Tok::kOn));
  EXPECT_FALSE(starts_statement(Tok::kIn));
  EXPECT_FALSE(starts_statement(Tok::kStop));
}

TEST(Lexer, Numbers) {
  const Lexed l = lex_text("12 0.7 .5 1e-3 2.5E+2 12. 3e");
  ASSERT_EQ(l.tokens.size(), 9u);
  const std::vector<double> want{12, 0.7, 0.5, 1e-3, 250, 12, 3};
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(l.tokens[i].kind, Tok::kNumber) << i;
    EXPECT_DOUBLE_EQ(l.tokens[i].number, want[i]) << i;
  }
  // "3e" is not an exponent: the number 3, then the name e.
  EXPECT_EQ(l.tokens[7].kind, Tok::kIdent);
  EXPECT_EQ(l.tokens[7].text, "e");
  EXPECT_TRUE(l.messages.empty());
}

TEST(Lexer, MinusIsAnOperatorAndArrowIsOneToken) {
  const Lexed l = lex_text("-5 ->-");
  EXPECT_EQ(kinds(l),
            (std::vector<Tok>{Tok::kMinus, Tok::kNumber, Tok::kArrow, Tok::kMinus, Tok::kEnd}));
}

TEST(Lexer, NumberOutOfRangeIsAnError) {
  const Lexed l = lex_text("1e999");
  EXPECT_EQ(l.tokens[0].kind, Tok::kError);
  ASSERT_EQ(l.messages.size(), 1u);
  EXPECT_EQ(l.messages[0].summary, "number 1e999 is out of range");
}

TEST(Lexer, UnitsAfterNumbers) {
  // 2 N·s/m: the middle dot is a product; µ, μ and ° start unit symbols.
  const Lexed l = lex_text("2 N\u00b7s/m 5 \u00b5m 3 \u03bcs 90 \u00b0 1 mm");
  EXPECT_EQ(kinds(l),
            (std::vector<Tok>{Tok::kNumber, Tok::kIdent, Tok::kMiddleDot, Tok::kIdent, Tok::kSlash,
                              Tok::kIdent, Tok::kNumber, Tok::kIdent, Tok::kNumber, Tok::kIdent,
                              Tok::kNumber, Tok::kIdent, Tok::kNumber, Tok::kIdent, Tok::kEnd}));
  EXPECT_EQ(l.tokens[7].text, "\u00b5m");
  EXPECT_TRUE(l.tokens[7].unit_symbol);
  EXPECT_EQ(l.tokens[9].text, "\u03bcs");
  EXPECT_TRUE(l.tokens[11].unit_symbol);
  EXPECT_FALSE(l.tokens[13].unit_symbol);
  EXPECT_TRUE(l.messages.empty());
}

TEST(Lexer, StringsAndEscapes) {
  const Lexed l = lex_text(R"("plain" "a \"q\" \\ \n\t" "")");
  ASSERT_EQ(l.tokens.size(), 4u);
  EXPECT_EQ(l.tokens[0].value, "plain");
  EXPECT_EQ(l.tokens[1].value, "a \"q\" \\ \n\t");
  EXPECT_EQ(l.tokens[2].value, "");
  EXPECT_TRUE(l.messages.empty());
}

TEST(Lexer, UnterminatedStringStopsAtTheLineEnd) {
  const Lexed l = lex_text("let a = \"open\nlet b = 2");
  ASSERT_EQ(l.messages.size(), 1u);
  EXPECT_EQ(l.messages[0].summary, "unterminated string");
  EXPECT_EQ(l.messages[0].line, 1u);
  EXPECT_EQ(l.messages[0].column, 9u);
  // The next line lexes as usual.
  EXPECT_EQ(kinds(l),
            (std::vector<Tok>{Tok::kLet, Tok::kIdent, Tok::kAssign, Tok::kError, Tok::kLet,
                              Tok::kIdent, Tok::kAssign, Tok::kNumber, Tok::kEnd}));
}

TEST(Lexer, UnknownEscape) {
  const Lexed l = lex_text(R"("a\qb")");
  ASSERT_EQ(l.messages.size(), 1u);
  EXPECT_EQ(l.messages[0].summary, "unknown escape '\\q'");
  EXPECT_EQ(l.tokens[0].kind, Tok::kError);
}

TEST(Lexer, CommentsBothWays) {
  const Lexed l = lex_text("rate # one\n// two\n1 kHz // three\n# four");
  EXPECT_EQ(kinds(l), (std::vector<Tok>{Tok::kRate, Tok::kNumber, Tok::kIdent, Tok::kEnd}));
}

TEST(Lexer, SlashIsNotACommentAlone) {
  const Lexed l = lex_text("N/m//c");
  EXPECT_EQ(kinds(l), (std::vector<Tok>{Tok::kIdent, Tok::kSlash, Tok::kIdent, Tok::kEnd}));
}

TEST(Lexer, ColumnsCountCodePoints) {
  // "µm" and "é" take two bytes each; columns count characters.
  const Lexed l = lex_text("# caf\u00e9\nlet x = 5 \u00b5m + y");
  const SourceFile& f = l.sources[0];
  const Token& y = l.tokens[6];
  ASSERT_EQ(y.text, "y");
  const Position p = f.position(y.span.begin);
  EXPECT_EQ(p.line, 2u);
  EXPECT_EQ(p.column, 16u);
  EXPECT_EQ(f.position(static_cast<uint32_t>(f.text.find('\n'))).column, 7u);
}

TEST(Lexer, UnexpectedCharactersAreOneErrorPerRun) {
  const Lexed l = lex_text("let a = 1 @@@ let b = \xff\xfe 2");
  ASSERT_EQ(l.messages.size(), 2u);
  EXPECT_EQ(l.messages[0].summary, "unexpected character '@'");
  EXPECT_EQ(l.messages[0].length, 3u);
  EXPECT_EQ(l.messages[1].summary, "unexpected character byte 0xFF (not UTF-8)");
}

TEST(Lexer, ControlAndNonAsciiCharacters) {
  const Lexed l = lex_text(std::string("a \x01 \u00e9", 6));
  ASSERT_EQ(l.messages.size(), 2u);
  EXPECT_EQ(l.messages[0].summary, "unexpected character U+0001");
  EXPECT_EQ(l.messages[1].summary, "unexpected character '\u00e9' (U+00E9)");
}

TEST(Lexer, EmptyTextIsJustTheEnd) {
  const Lexed l = lex_text("");
  EXPECT_EQ(kinds(l), std::vector<Tok>{Tok::kEnd});
}

}  // namespace
}  // namespace vfix::dsl
