#include "dsl/parser.hpp"
#include "core/units.hpp"
#include "dsl/text.hpp"

namespace vfix::dsl {
namespace {

constexpr const char* kStatementList =
    "a statement begins with plugins, include, rate, ramp, watchdog, let, device, simulate, "
    "model, curve, fixture, mode, start, population, condition, study or on";

// Nothing is thrown: a failed parse returns null (or false) after
// reporting, and every caller passes it up to the statement, which skips to
// the next one. Every such return has reported an error (or met a token the
// lexer reported), so a script never loses a statement silently.
class Parser {
 public:
  Parser(const SourceSet& sources, const std::vector<Token>& tokens, Reporter* reporter)
      : sources_(sources), toks_(tokens), reporter_(reporter) {}

  std::vector<Stmt> run() {
    std::vector<Stmt> out;
    while (!at(Tok::kEnd)) {
      const std::size_t before = pos_;
      Stmt s;
      if (statement(s)) {
        out.push_back(std::move(s));
      } else {
        if (defines_name(s.kind) && !s.name.name.empty()) {
          Stmt broken;
          broken.kind = Stmt::Kind::kBroken;
          broken.broken_kind = s.kind;
          broken.keyword = s.keyword;
          broken.name = std::move(s.name);
          out.push_back(std::move(broken));
        }
        synchronise();
      }
      if (pos_ == before) advance();  // never loop on a token nothing consumes
    }
    return out;
  }

 private:
  const Token& peek(std::size_t k = 0) const {
    const std::size_t i = pos_ + k;
    return i < toks_.size() ? toks_[i] : toks_.back();
  }
  bool at(Tok k) const { return peek().kind == k; }
  const Token& advance() {
    const Token& t = toks_[pos_];
    if (pos_ + 1 < toks_.size()) ++pos_;
    return t;
  }
  bool accept(Tok k) {
    if (!at(k)) return false;
    advance();
    return true;
  }
  Span previous_end() const {
    const Span p = pos_ > 0 ? toks_[pos_ - 1].span : toks_[0].span;
    return Span{p.file, p.end, p.end + 1};
  }

  // Where to put the caret for a token that is not what was expected: on
  // it, unless it is on a later line (the next statement's keyword, the end
  // of the file), where the caret goes right after the previous token, the
  // place something is missing.
  Span blame(const Token& got) const {
    if (pos_ == 0) return got.span;
    const Span prev = toks_[pos_ - 1].span;
    const SourceFile& f = sources_[got.span.file];
    if (got.kind == Tok::kEnd || f.position(got.span.begin).line > f.position(prev.end).line)
      return previous_end();
    return got.span;
  }

  // Reports "expected <what>" at the current token; a token that is itself
  // a lexical error has been reported already.
  void expected(const std::string& what, std::string detail = {}) {
    const Token& got = peek();
    if (got.kind == Tok::kError || reporter_ == nullptr) return;
    if (detail.empty()) {
      reporter_->error(blame(got), cat("expected ", what, ", got ", describe(got)));
    } else {
      reporter_->error(blame(got), cat("expected ", what, ", got ", describe(got)),
                       std::move(detail));
    }
  }

  void error(Span at, std::string summary, std::string detail = {}) {
    if (reporter_ != nullptr) reporter_->error(at, std::move(summary), std::move(detail));
  }

  void expected_close(Tok close, const Token& open) {
    const Token& got = peek();
    if (got.kind == Tok::kError || reporter_ == nullptr) return;
    reporter_->error(blame(got),
                     cat("expected ", spelling(close), " to close ", spelling(open.kind),
                         " opened at ", sources_.where(open.span, open.span.file)),
                     cat("got ", describe(got)));
  }

  // Keywords that are also the builtin a definition calls: `curve c =
  // curve(...)`, `study s = study(...)`.
  static bool is_call_keyword(Tok k) {
    return k == Tok::kCurve || k == Tok::kPopulation || k == Tok::kCondition || k == Tok::kStudy;
  }

  // A keyword that begins a statement, unless followed by ':' (an
  // argument's name, `on: surface`) or, for `curve`, by '(' (the builtin).
  bool at_statement_start() const {
    const Token& t = peek();
    return starts_statement(t.kind) && peek(1).kind != Tok::kColon &&
           !(is_call_keyword(t.kind) && peek(1).kind == Tok::kLParen);
  }

  // Skips to the next token that begins a statement.
  void synchronise() {
    while (!at(Tok::kEnd) && !at_statement_start()) advance();
  }

  bool name(NameRef& out, const char* what) {
    const Token& t = peek();
    if (t.kind == Tok::kIdent && !t.unit_symbol) {
      out = NameRef{std::string(t.text), t.span};
      advance();
      return true;
    }
    if (t.kind == Tok::kIdent) {
      error(t.span, cat("'", t.text, "' is a unit symbol, not a name"), cat("expected ", what));
      return false;
    }
    if (is_keyword(t.kind)) {
      error(t.span, cat("'", t.text, "' is a keyword and cannot be a name"),
            cat("expected ", what));
      advance();  // or the skip to the next statement would stop right here
      return false;
    }
    expected(what);
    return false;
  }

  bool statement(Stmt& s) {
    const Token& t = peek();
    s.keyword = t.span;
    reported_depth_ = false;
    switch (t.kind) {
      case Tok::kPlugins:
      case Tok::kInclude: {
        s.kind = t.kind == Tok::kPlugins ? Stmt::Kind::kPlugins : Stmt::Kind::kInclude;
        advance();
        if (!at(Tok::kString)) {
          expected("a quoted path");
          return false;
        }
        s.text = peek().value;
        s.text_span = advance().span;
        return true;
      }
      case Tok::kRate:
      case Tok::kRamp:
      case Tok::kWatchdog:
        s.kind = t.kind == Tok::kRate   ? Stmt::Kind::kRate
                 : t.kind == Tok::kRamp ? Stmt::Kind::kRamp
                                        : Stmt::Kind::kWatchdog;
        advance();
        s.value = expr();
        return s.value != nullptr;
      case Tok::kLet: return definition(s, Stmt::Kind::kLet);
      case Tok::kDevice: return definition(s, Stmt::Kind::kDevice);
      case Tok::kSimulate: return definition(s, Stmt::Kind::kSimulate);
      case Tok::kModel: return definition(s, Stmt::Kind::kModel);
      case Tok::kCurve: return definition(s, Stmt::Kind::kCurve);
      case Tok::kFixture: return definition(s, Stmt::Kind::kFixture);
      case Tok::kMode: return definition(s, Stmt::Kind::kMode);
      case Tok::kPopulation: return definition(s, Stmt::Kind::kPopulation);
      case Tok::kCondition: return definition(s, Stmt::Kind::kCondition);
      case Tok::kStudy: return definition(s, Stmt::Kind::kStudy);
      case Tok::kStart:
        s.kind = Stmt::Kind::kStart;
        advance();
        return name(s.name, "the name of the start mode");
      case Tok::kOn: return rule(s);
      default:
        if (t.kind != Tok::kError && reporter_ != nullptr)
          reporter_->error(t.span, cat("expected a statement keyword, got ", describe(t)),
                           kStatementList);
        return false;
    }
  }

  bool definition(Stmt& s, Stmt::Kind kind) {
    s.kind = kind;
    advance();
    if (!name(s.name, "a name")) return false;
    if (spells_non_finite(s.name.name))
      error(s.name.span, cat("'", s.name.name, "' cannot be a name: it reads as a number"),
            "nan, inf and infinity (in any case) are not finite values; choose another name");
    if (!accept(Tok::kAssign)) {
      expected(cat("'=' after '", s.name.name, "'"));
      return false;
    }
    s.value = expr();
    return s.value != nullptr;
  }

  bool rule(Stmt& s) {
    s.kind = Stmt::Kind::kOn;
    advance();
    s.trigger = expr();
    if (s.trigger == nullptr) return false;
    if (const Tok k = peek().kind;
        k == Tok::kLess || k == Tok::kLessEqual || k == Tok::kGreater || k == Tok::kGreaterEqual) {
      s.has_compare = true;
      s.compare = k == Tok::kLess        ? CompareOp::kLess
                  : k == Tok::kLessEqual ? CompareOp::kLessEqual
                  : k == Tok::kGreater   ? CompareOp::kGreater
                                         : CompareOp::kGreaterEqual;
      s.compare_span = advance().span;
      s.threshold = expr();
      if (s.threshold == nullptr) return false;
    }
    if (accept(Tok::kIn)) {
      do {
        NameRef m;
        if (!name(m, "the name of a mode")) return false;
        s.in_modes.push_back(std::move(m));
      } while (accept(Tok::kComma));
    }
    if (!at(Tok::kArrow)) {
      expected(s.in_modes.empty() && !s.has_compare ? "'->', a comparison or 'in'" : "'->'",
               "a rule is: on <trigger> [in <modes>] -> <action> [-> <action> ...]");
      return false;
    }
    while (accept(Tok::kArrow)) {
      ActionAst a;
      a.span = peek().span;
      if (accept(Tok::kStop)) {
        a.stop = true;
      } else {
        a.expr = expr();
        if (a.expr == nullptr) return false;
        a.span = a.expr->span;
      }
      s.actions.push_back(std::move(a));
    }
    return true;
  }

  // expr := operand { '+' operand }
  ExprPtr expr() {
    ExprPtr first = operand();
    if (first == nullptr || !at(Tok::kPlus)) return first;
    auto sum = std::make_unique<Expr>();
    sum->kind = Expr::Kind::kSum;
    sum->span = first->span;
    sum->items.push_back(std::move(first));
    while (accept(Tok::kPlus)) {
      ExprPtr next = operand();
      if (next == nullptr) return nullptr;
      sum->span = join(sum->span, next->span);
      sum->items.push_back(std::move(next));
    }
    return sum;
  }

  // operand := '-' (number | vector) | primary
  ExprPtr operand() {
    if (!at(Tok::kMinus)) return primary();
    const Span minus = advance().span;
    ExprPtr e = primary();
    if (e == nullptr) return nullptr;
    if (e->kind == Expr::Kind::kNumber) {
      e->number = -e->number;
      e->span = join(minus, e->span);
      return e;
    }
    if (e->kind == Expr::Kind::kNegate) {  // -(-v): v again
      ExprPtr inner = std::move(e->items[0]);
      inner->span = join(minus, e->span);
      return inner;
    }
    if (e->kind != Expr::Kind::kVector) {
      error(join(minus, e->span), "'-' applies to a number or a vector only");
      return nullptr;
    }
    auto neg = std::make_unique<Expr>();
    neg->kind = Expr::Kind::kNegate;
    neg->span = join(minus, e->span);
    neg->items.push_back(std::move(e));
    return neg;
  }

  // Counts one level of nesting for as long as it lives.
  class Nest {
   public:
    explicit Nest(Parser& p) : p_(p) { ++p_.depth_; }
    ~Nest() { --p_.depth_; }
    Nest(const Nest&) = delete;
    Nest& operator=(const Nest&) = delete;
    bool too_deep(Span at) {
      if (p_.depth_ <= kMaxDepth) return false;
      if (!p_.reported_depth_) {
        p_.reported_depth_ = true;
        p_.error(at, "nested too deeply",
                 cat("at most ", std::to_string(kMaxDepth),
                     " levels of parentheses, brackets and calls in one another"));
      }
      return true;
    }

   private:
    Parser& p_;
  };

  ExprPtr primary() {
    const Token& t = peek();
    auto e = std::make_unique<Expr>();
    e->span = t.span;
    switch (t.kind) {
      case Tok::kNumber:
        e->kind = Expr::Kind::kNumber;
        e->number = t.number;
        advance();
        if (at(Tok::kIdent) && !unit(e->unit)) return nullptr;
        if (e->unit.present()) e->span = join(e->span, e->unit.span);
        return e;
      case Tok::kString:
        e->kind = Expr::Kind::kString;
        e->text = t.value;
        advance();
        return e;
      case Tok::kTrue:
      case Tok::kFalse:
        e->kind = Expr::Kind::kBool;
        e->flag = t.kind == Tok::kTrue;
        advance();
        return e;
      case Tok::kLParen:
      case Tok::kLBracket: return bracketed();
      case Tok::kCurve:
      case Tok::kPopulation:
      case Tok::kCondition:
      case Tok::kStudy:
        if (peek(1).kind == Tok::kLParen) return call();
        break;
      case Tok::kIdent:
        if (peek(1).kind == Tok::kLParen && !t.unit_symbol) return call();
        if (!t.unit_symbol && spells_non_finite(t.text)) return non_finite();
        // A unit symbol stands alone only as `units: µm`; eval() refuses it
        // anywhere else.
        e->kind = Expr::Kind::kName;
        e->flag = t.unit_symbol;
        e->text = std::string(t.text);
        advance();
        return e;
      default: break;
    }
    expected("a value");
    return nullptr;
  }

  // nan, inf, infinity in any case: what a C library prints for a value
  // that is not a number, and so what gets pasted into a script. They name
  // nothing (a definition of one is refused), so reading
  // them as a name would say "unknown identifier" and, before a unit,
  // "expected ')'". For the same reason no definition may take one as its
  // name.
  static bool spells_non_finite(std::string_view w) {
    auto is = [&](std::string_view word) {
      if (w.size() != word.size()) return false;
      for (std::size_t i = 0; i < w.size(); ++i)
        if ((w[i] | 0x20) != word[i]) return false;
      return true;
    };
    return is("nan") || is("inf") || is("infinity");
  }

  // The word and a unit after it, as a number would have them, refused.
  ExprPtr non_finite() {
    const Token& t = advance();
    Span where = t.span;
    UnitText u;
    if (at(Tok::kIdent)) {
      if (!unit(u)) return nullptr;
      if (u.present()) where = join(where, u.span);
    }
    error(where, units::non_finite_message(t.text),
          "write a finite number, with its unit where the value has one");
    return nullptr;
  }

  // '(' expr ')' | '(' expr ',' expr {',' expr} ')' [unit] | '[' ... ']' [unit]
  ExprPtr bracketed() {
    const Token& open = advance();
    Nest nest(*this);
    if (nest.too_deep(open.span)) return nullptr;
    const Tok close = open.kind == Tok::kLParen ? Tok::kRParen : Tok::kRBracket;
    ExprPtr first = expr();
    if (first == nullptr) return nullptr;
    if (open.kind == Tok::kLParen && accept(Tok::kRParen)) return first;
    auto v = std::make_unique<Expr>();
    v->kind = Expr::Kind::kVector;
    v->open = open.span;
    v->items.push_back(std::move(first));
    while (accept(Tok::kComma)) {
      if (at_statement_start()) break;  // the closing bracket is missing
      ExprPtr next = expr();
      if (next == nullptr) return nullptr;
      v->items.push_back(std::move(next));
    }
    if (!at(close)) {
      expected_close(close, open);
      return nullptr;
    }
    v->span = join(open.span, advance().span);
    if (at(Tok::kIdent) && !unit(v->unit)) return nullptr;
    if (v->unit.present()) v->span = join(v->span, v->unit.span);
    return v;
  }

  ExprPtr call() {
    const Token& callee = advance();
    const Token& open = advance();  // '('
    Nest nest(*this);
    if (nest.too_deep(open.span)) return nullptr;
    auto c = std::make_unique<Expr>();
    c->kind = Expr::Kind::kCall;
    c->text = std::string(callee.text);
    c->name_span = callee.span;
    c->open = open.span;
    while (!at(Tok::kRParen)) {
      if (at_statement_start()) break;  // the ')' is missing
      Arg a;
      const Token& t = peek();
      if ((t.kind == Tok::kIdent || is_keyword(t.kind)) && peek(1).kind == Tok::kColon) {
        a.name = std::string(t.text);
        a.name_span = t.span;
        advance();
        advance();
      }
      a.value = expr();
      if (a.value == nullptr) return nullptr;
      a.span = a.name.empty() ? a.value->span : join(a.name_span, a.value->span);
      c->args.push_back(std::move(a));
      if (!accept(Tok::kComma)) break;
    }
    if (!at(Tok::kRParen)) {
      expected_close(Tok::kRParen, open);
      return nullptr;
    }
    c->span = join(callee.span, advance().span);
    return c;
  }

  // unit := factor { ('*' | '·' | '/') factor }, the tokens' spelling kept
  // for units::parse, which gives the meaning.
  bool unit(UnitText& u) {
    u.span = peek().span;
    if (!unit_factor(u)) return false;
    while (at(Tok::kStar) || at(Tok::kMiddleDot) || at(Tok::kSlash)) {
      append(u, advance());
      if (!unit_factor(u)) return false;
    }
    return true;
  }

  // factor := (symbol | '(' unit ')') ['^' ['-' | '+'] integer]
  bool unit_factor(UnitText& u) {
    if (at(Tok::kIdent)) {
      append(u, advance());
    } else if (at(Tok::kLParen)) {
      const Token& open = advance();
      Nest nest(*this);
      if (nest.too_deep(open.span)) return false;
      append(u, open);
      if (!unit(u)) return false;
      if (!at(Tok::kRParen)) {
        expected_close(Tok::kRParen, open);
        return false;
      }
      append(u, advance());
    } else {
      expected("a unit symbol");
      return false;
    }
    if (at(Tok::kCaret)) {
      append(u, advance());
      if (at(Tok::kMinus) || at(Tok::kPlus)) append(u, advance());
      if (!at(Tok::kNumber)) {
        expected("an integer exponent");
        return false;
      }
      append(u, advance());
    }
    return true;
  }

  static void append(UnitText& u, const Token& t) {
    u.pieces.emplace_back(static_cast<uint32_t>(u.text.size()), t.span);
    u.text += t.text;
    u.span = join(u.span, t.span);
  }

  const SourceSet& sources_;
  const std::vector<Token>& toks_;
  Reporter* reporter_;
  std::size_t pos_ = 0;
  uint32_t depth_ = 0;
  bool reported_depth_ = false;
};

}  // namespace

std::vector<Stmt> parse(const SourceSet& sources, const std::vector<Token>& tokens,
                        Reporter* reporter) {
  return Parser(sources, tokens, reporter).run();
}

}  // namespace vfix::dsl
