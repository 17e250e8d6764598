// The parser: each statement's tree, and recovery after errors.
#include "dsl/parser.hpp"

#include <gtest/gtest.h>

#include "dsl/lexer.hpp"

namespace vfix::dsl {
namespace {

struct Parsed {
  SourceSet sources;
  std::vector<Stmt> stmts;
  std::vector<Message> messages;
};

Parsed parse_text(std::string_view text) {
  Parsed out;
  out.sources.add("t.vfx", "/t.vfx", std::string(text));
  Reporter reporter(out.sources, 50);
  const std::vector<Token> tokens = lex(out.sources, 0, &reporter);
  out.stmts = parse(out.sources, tokens, &reporter);
  out.messages = reporter.take();
  return out;
}

std::string summaries(const Parsed& p) {
  std::string s;
  for (const Message& m : p.messages) s += std::to_string(m.line) + ": " + m.summary + "\n";
  return s;
}

TEST(Parser, PluginsIncludeAndSettings) {
  const Parsed p = parse_text(
      "plugins \"build/plugins\" include \"common/a.vfx\" rate 1 kHz "
      "ramp 0.5 s watchdog 30 ms");
  ASSERT_EQ(p.stmts.size(), 5u) << summaries(p);
  EXPECT_EQ(p.stmts[0].kind, Stmt::Kind::kPlugins);
  EXPECT_EQ(p.stmts[0].text, "build/plugins");
  EXPECT_EQ(p.stmts[1].kind, Stmt::Kind::kInclude);
  EXPECT_EQ(p.stmts[1].text, "common/a.vfx");
  EXPECT_EQ(p.stmts[2].kind, Stmt::Kind::kRate);
  ASSERT_EQ(p.stmts[2].value->kind, Expr::Kind::kNumber);
  EXPECT_EQ(p.stmts[2].value->number, 1);
  EXPECT_EQ(p.stmts[2].value->unit.text, "kHz");
  EXPECT_EQ(p.stmts[3].kind, Stmt::Kind::kRamp);
  EXPECT_EQ(p.stmts[4].kind, Stmt::Kind::kWatchdog);
  EXPECT_EQ(p.stmts[4].value->unit.text, "ms");
}

TEST(Parser, Definitions) {
  const Parsed p = parse_text(R"(
    let hold = -0.7 N
    device master = sim_master(trajectory: "line", point_a: (10, 31, 13.5) mm)
    model phantom = mesh("a.stl", units: mm, backend: embree)
    curve path = curve("p.csv", units: mm, on: phantom)
    fixture guide = priority(a, b) + gate(c, within: 5 mm)
    mode follow = model_mediated(fixtures: guide, force: hold)
    start follow
  )");
  ASSERT_EQ(p.stmts.size(), 7u) << summaries(p);
  const Stmt& let = p.stmts[0];
  EXPECT_EQ(let.kind, Stmt::Kind::kLet);
  EXPECT_EQ(let.name.name, "hold");
  EXPECT_EQ(let.value->number, -0.7);
  EXPECT_EQ(let.value->unit.text, "N");

  const Expr& dev = *p.stmts[1].value;
  ASSERT_EQ(dev.kind, Expr::Kind::kCall);
  EXPECT_EQ(dev.text, "sim_master");
  ASSERT_EQ(dev.args.size(), 2u);
  EXPECT_EQ(dev.args[0].name, "trajectory");
  EXPECT_EQ(dev.args[0].value->kind, Expr::Kind::kString);
  EXPECT_EQ(dev.args[1].value->kind, Expr::Kind::kVector);
  EXPECT_EQ(dev.args[1].value->items.size(), 3u);
  EXPECT_EQ(dev.args[1].value->unit.text, "mm");

  EXPECT_EQ(p.stmts[2].kind, Stmt::Kind::kModel);
  EXPECT_EQ(p.stmts[2].value->args[2].value->kind, Expr::Kind::kName);
  // `curve` is a keyword, and the builtin curve(); `on` a keyword, and an
  // argument's name.
  EXPECT_EQ(p.stmts[3].kind, Stmt::Kind::kCurve);
  EXPECT_EQ(p.stmts[3].value->text, "curve");
  EXPECT_EQ(p.stmts[3].value->args[2].name, "on");

  const Expr& fix = *p.stmts[4].value;
  ASSERT_EQ(fix.kind, Expr::Kind::kSum);
  ASSERT_EQ(fix.items.size(), 2u);
  EXPECT_EQ(fix.items[0]->text, "priority");
  EXPECT_EQ(fix.items[1]->args[1].name, "within");

  EXPECT_EQ(p.stmts[5].kind, Stmt::Kind::kMode);
  EXPECT_EQ(p.stmts[6].kind, Stmt::Kind::kStart);
  EXPECT_EQ(p.stmts[6].name.name, "follow");
}

TEST(Parser, SumsAreFlat) {
  // a + b + c is one sum of three, so that a long sum nests no deeper.
  const Parsed p = parse_text("fixture f = a + b + c + d");
  ASSERT_EQ(p.stmts.size(), 1u);
  EXPECT_EQ(p.stmts[0].value->items.size(), 4u);
}

TEST(Parser, Rules) {
  const Parsed p = parse_text(R"(
    on pedal("coag") in follow, scan -> scan
    on force(slave) >= 3 N -> free
    on done(scan) -> update(phantom, path, from: scan) -> follow
    on time > 5 s -> stop
  )");
  ASSERT_EQ(p.stmts.size(), 4u) << summaries(p);
  const Stmt& a = p.stmts[0];
  EXPECT_EQ(a.trigger->text, "pedal");
  EXPECT_FALSE(a.has_compare);
  ASSERT_EQ(a.in_modes.size(), 2u);
  EXPECT_EQ(a.in_modes[1].name, "scan");
  ASSERT_EQ(a.actions.size(), 1u);
  EXPECT_EQ(a.actions[0].expr->text, "scan");

  const Stmt& b = p.stmts[1];
  EXPECT_TRUE(b.has_compare);
  EXPECT_EQ(b.compare, CompareOp::kGreaterEqual);
  EXPECT_EQ(b.threshold->unit.text, "N");

  const Stmt& c = p.stmts[2];
  ASSERT_EQ(c.actions.size(), 2u);
  EXPECT_EQ(c.actions[0].expr->text, "update");
  EXPECT_EQ(c.actions[0].expr->args[2].name, "from");

  const Stmt& d = p.stmts[3];
  EXPECT_EQ(d.trigger->kind, Expr::Kind::kName);
  ASSERT_EQ(d.actions.size(), 1u);
  EXPECT_TRUE(d.actions[0].stop);
}

TEST(Parser, UnitExpressions) {
  const Parsed p = parse_text(
      "let a = 2 N*s/m\n"
      "let b = 2 N\u00b7s/m\n"
      "let c = 0.002 m/(N*s)\n"
      "let d = 3 m^-1\n"
      "let e = 1 mm/s\n");
  ASSERT_EQ(p.stmts.size(), 5u) << summaries(p);
  EXPECT_EQ(p.stmts[0].value->unit.text, "N*s/m");
  EXPECT_EQ(p.stmts[1].value->unit.text, "N\u00b7s/m");
  EXPECT_EQ(p.stmts[2].value->unit.text, "m/(N*s)");
  EXPECT_EQ(p.stmts[3].value->unit.text, "m^-1");
  EXPECT_EQ(p.stmts[4].value->unit.text, "mm/s");
}

TEST(Parser, NegativeVectorsAndParentheses) {
  const Parsed p = parse_text("let v = -(1, 2, 3) mm let w = (5) let x = [1, 2, 3]");
  ASSERT_EQ(p.stmts.size(), 3u) << summaries(p);
  EXPECT_EQ(p.stmts[0].value->kind, Expr::Kind::kNegate);
  EXPECT_EQ(p.stmts[1].value->kind, Expr::Kind::kNumber);
  EXPECT_EQ(p.stmts[2].value->kind, Expr::Kind::kVector);
}

TEST(Parser, MinusOnlyBeforeNumbersAndVectors) {
  const Parsed p = parse_text("let v = -hold");
  EXPECT_EQ(summaries(p), "1: '-' applies to a number or a vector only\n");
}

TEST(Parser, TrailingCommaInArguments) {
  const Parsed p = parse_text("mode m = position_following(scale: 1,)");
  ASSERT_EQ(p.stmts.size(), 1u) << summaries(p);
  EXPECT_EQ(p.stmts[0].value->args.size(), 1u);
}

TEST(Parser, RecoversAtTheNextStatementKeyword) {
  const Parsed p = parse_text(
      "device master = sim_master(\n"    // 1: unclosed
      "mode a = position_following()\n"  // 2: fine
      "foo\n"                            // 3: not a statement
      "mode b = x(on: y, curve: z\n"     // 4: keywords as argument names don't resync
      "let c = 1\n");                    // 5: fine
  EXPECT_EQ(summaries(p),
            "1: expected ')' to close '(' opened at 1:27\n"
            "3: expected a statement keyword, got 'foo'\n"
            "4: expected ')' to close '(' opened at 4:11\n");
  // Failed definitions stay, as broken ones, so that their names are defined.
  ASSERT_EQ(p.stmts.size(), 4u);
  EXPECT_EQ(p.stmts[0].kind, Stmt::Kind::kBroken);
  EXPECT_EQ(p.stmts[0].broken_kind, Stmt::Kind::kDevice);
  EXPECT_EQ(p.stmts[0].name.name, "master");
  EXPECT_EQ(p.stmts[1].name.name, "a");
  EXPECT_EQ(p.stmts[2].kind, Stmt::Kind::kBroken);
  EXPECT_EQ(p.stmts[3].name.name, "c");
}

TEST(Parser, AMissingTokenAtALineEndIsBlamedThere) {
  const Parsed p = parse_text("let a =\nlet b = 2");
  ASSERT_EQ(p.messages.size(), 1u);
  EXPECT_EQ(p.messages[0].summary, "expected a value, got 'let'");
  EXPECT_EQ(p.messages[0].line, 1u);
  EXPECT_EQ(p.messages[0].column, 8u);
}

TEST(Parser, KeywordsAndUnitSymbolsAreNotNames) {
  const Parsed p = parse_text("let mode = 1 let \u00b5m = 2");
  EXPECT_EQ(summaries(p),
            "1: 'mode' is a keyword and cannot be a name\n"
            "1: '\u00b5m' is a unit symbol, not a name\n");
}

TEST(Parser, NestingIsBounded) {
  std::string deep = "let x = " + std::string(10000, '(') + "1" + std::string(10000, ')');
  deep += "\nlet y = f(" + std::string(5000, '[') + "\nlet z = 1";
  const Parsed p = parse_text(deep);
  EXPECT_EQ(summaries(p), "1: nested too deeply\n2: nested too deeply\n");
  ASSERT_EQ(p.stmts.size(), 3u);
  EXPECT_EQ(p.stmts[2].name.name, "z");
}

TEST(Parser, NestingWithinTheLimitParses) {
  const std::string ok =
      "let x = " + std::string(kMaxDepth, '(') + "1" + std::string(kMaxDepth, ')');
  EXPECT_TRUE(parse_text(ok).messages.empty());
  const std::string over =
      "let x = " + std::string(kMaxDepth + 1, '(') + "1" + std::string(kMaxDepth + 1, ')');
  EXPECT_EQ(summaries(parse_text(over)), "1: nested too deeply\n");
}

TEST(Parser, LexicalErrorsAreNotReportedTwice) {
  const Parsed p = parse_text("device master = sim_master(trajectory: \"line)\nmode a = b()");
  EXPECT_EQ(summaries(p), "1: unterminated string\n");
  ASSERT_EQ(p.stmts.size(), 2u);
  EXPECT_EQ(p.stmts[1].name.name, "a");
}

}  // namespace
}  // namespace vfix::dsl
