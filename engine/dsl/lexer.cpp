#include "dsl/lexer.hpp"
#include "dsl/text.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace vfix::dsl {
namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_ident_start(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool is_ident_char(char c) { return is_ident_start(c) || is_digit(c); }

Decoded decode(std::string_view s, std::size_t i) { return decode_utf8(s, i); }

// The two-byte sequences that begin a unit symbol: µ (micro sign), μ (Greek
// mu), ° (degree).
bool starts_unit_symbol(std::string_view s, std::size_t i) {
  if (i + 1 >= s.size()) return false;
  const auto a = static_cast<unsigned char>(s[i]);
  const auto b = static_cast<unsigned char>(s[i + 1]);
  return (a == 0xC2 && (b == 0xB5 || b == 0xB0)) || (a == 0xCE && b == 0xBC);
}

bool is_middle_dot(std::string_view s, std::size_t i) {
  return i + 1 < s.size() && static_cast<unsigned char>(s[i]) == 0xC2 &&
         static_cast<unsigned char>(s[i + 1]) == 0xB7;
}

std::string hex_cp(int32_t cp) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "U+%04X", static_cast<unsigned>(cp));
  return buf;
}

class Lexer {
 public:
  Lexer(const SourceSet& sources, uint32_t file, Reporter* reporter)
      : s_(sources[file].text), file_(file), reporter_(reporter) {}

  std::vector<Token> run() {
    for (;;) {
      skip_space_and_comments();
      if (i_ >= s_.size()) {
        push(Tok::kEnd, i_, i_);
        return std::move(out_);
      }
      lex_one();
    }
  }

 private:
  void skip_space_and_comments() {
    while (i_ < s_.size()) {
      const char c = s_[i_];
      if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v') {
        if (c == '\r') bare_cr(i_);
        ++i_;
      } else if (c == '#' || (c == '/' && i_ + 1 < s_.size() && s_[i_ + 1] == '/')) {
        for (; i_ < s_.size() && s_[i_] != '\n'; ++i_)
          if (s_[i_] == '\r') bare_cr(i_);
      } else {
        return;
      }
    }
  }

  // A CR not before a LF is blank space, not a line break: said once a file,
  // since a file saved with CR line ends is one line to the lexer (and a
  // '#' comment in it runs to the end of the file).
  void bare_cr(std::size_t at) {
    if (warned_cr_ || (at + 1 < s_.size() && s_[at + 1] == '\n')) return;
    warned_cr_ = true;
    if (reporter_ != nullptr)
      reporter_->warning(Span{file_, static_cast<uint32_t>(at), static_cast<uint32_t>(at + 1)},
                         "a carriage return (\\r) without a line feed is not a line break",
                         "lines end with \\n or \\r\\n; save the file with those line ends");
  }

  Token& push(Tok kind, std::size_t begin, std::size_t end) {
    Token t;
    t.kind = kind;
    t.span = Span{file_, static_cast<uint32_t>(begin), static_cast<uint32_t>(end)};
    t.text = s_.substr(begin, end - begin);
    out_.push_back(std::move(t));
    return out_.back();
  }

  void error(std::size_t begin, std::size_t end, std::string summary, std::string detail = {}) {
    if (reporter_ != nullptr)
      reporter_->error(Span{file_, static_cast<uint32_t>(begin), static_cast<uint32_t>(end)},
                       std::move(summary), std::move(detail));
  }

  void lex_one() {
    const std::size_t start = i_;
    const char c = s_[i_];
    if (is_ident_start(c)) return identifier(start, false);
    if (starts_unit_symbol(s_, i_)) return identifier(start, true);
    if (is_digit(c) || (c == '.' && i_ + 1 < s_.size() && is_digit(s_[i_ + 1])))
      return number(start);
    if (c == '"') return string(start);
    if (is_middle_dot(s_, i_)) {
      i_ += 2;
      push(Tok::kMiddleDot, start, i_);
      return;
    }
    if (const Tok p = punctuation(); p != Tok::kError) {
      push(p, start, i_);
      return;
    }
    unexpected(start);
  }

  Tok punctuation() {
    const char c = s_[i_];
    const char next = i_ + 1 < s_.size() ? s_[i_ + 1] : '\0';
    auto two = [&](Tok t) {
      i_ += 2;
      return t;
    };
    auto one = [&](Tok t) {
      i_ += 1;
      return t;
    };
    switch (c) {
      case '(': return one(Tok::kLParen);
      case ')': return one(Tok::kRParen);
      case '[': return one(Tok::kLBracket);
      case ']': return one(Tok::kRBracket);
      case ',': return one(Tok::kComma);
      case ':': return one(Tok::kColon);
      case '=': return one(Tok::kAssign);
      case '+': return one(Tok::kPlus);
      case '*': return one(Tok::kStar);
      case '/': return one(Tok::kSlash);
      case '^': return one(Tok::kCaret);
      case '-': return next == '>' ? two(Tok::kArrow) : one(Tok::kMinus);
      case '<': return next == '=' ? two(Tok::kLessEqual) : one(Tok::kLess);
      case '>': return next == '=' ? two(Tok::kGreaterEqual) : one(Tok::kGreater);
      default: return Tok::kError;
    }
  }

  // A run of characters that begin no token becomes one error, not one per
  // byte (a binary file would otherwise bury every other message).
  void unexpected(std::size_t start) {
    const Decoded first = decode(s_, start);
    std::size_t j = start;
    while (j < s_.size()) {
      const char c = s_[j];
      if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '#' || c == '"' ||
          is_ident_start(c) || is_digit(c) || starts_unit_symbol(s_, j) || is_middle_dot(s_, j))
        break;
      const std::size_t saved = i_;
      i_ = j;
      const bool punct = punctuation() != Tok::kError;
      i_ = saved;
      if (punct) break;
      j += decode(s_, j).len;
    }
    i_ = j;
    std::string what;
    if (first.cp < 0) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "0x%02X",
                    static_cast<unsigned>(static_cast<unsigned char>(s_[start])));
      what = cat("byte ", buf, " (not UTF-8)");
    } else if (first.cp >= 0x20 && first.cp != 0x7F) {
      what = cat("'", s_.substr(start, first.len), "'");
      if (first.cp >= 0x80) what += cat(" (", hex_cp(first.cp), ")");
    } else if (first.cp == 0) {
      what = "U+0000 (a NUL byte)";
    } else {
      what = hex_cp(first.cp);
    }
    error(start, j, cat("unexpected character ", what),
          first.cp == 0 ? "a script is text: a NUL byte comes from a binary file or a broken save"
                        : "names are ASCII letters, digits and '_'; text goes in quotes");
    push(Tok::kError, start, j);
  }

  void identifier(std::size_t start, bool unit) {
    i_ += unit ? 2 : 1;
    while (i_ < s_.size() && is_ident_char(s_[i_])) ++i_;
    const std::string_view word = s_.substr(start, i_ - start);
    Token& t = push(unit ? Tok::kIdent : keyword_of(word), start, i_);
    t.unit_symbol = unit;
  }

  void digits() {
    while (i_ < s_.size() && is_digit(s_[i_])) ++i_;
  }

  void number(std::size_t start) {
    digits();
    if (i_ < s_.size() && s_[i_] == '.') {
      ++i_;
      digits();
    }
    if (i_ < s_.size() && (s_[i_] == 'e' || s_[i_] == 'E')) {
      const std::size_t k = i_ + 1;
      const bool sign = k < s_.size() && (s_[k] == '+' || s_[k] == '-');
      const std::size_t d = sign ? k + 1 : k;
      if (d < s_.size() && is_digit(s_[d])) {
        i_ = d;
        digits();
      }
    }
    const std::string_view text = s_.substr(start, i_ - start);
    double x = 0;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), x);
    if (r.ec != std::errc() || r.ptr != text.data() + text.size() || !std::isfinite(x)) {
      error(start, i_, cat("number ", text.substr(0, 40), " is out of range"),
            "a number must fit a double (about 1e-308 to 1e308)");
      push(Tok::kError, start, i_);
      return;
    }
    push(Tok::kNumber, start, i_).number = x;
  }

  void string(std::size_t start) {
    ++i_;
    std::string value;
    bool bad = false;
    for (;;) {
      if (i_ >= s_.size() || s_[i_] == '\n') {
        error(start, i_, "unterminated string",
              "a string ends with '\"' on the same line (write a line break as \\n)");
        push(Tok::kError, start, i_);
        return;
      }
      const char c = s_[i_];
      if (c == '"') {
        ++i_;
        break;
      }
      if (c == '\\') {
        if (i_ + 1 >= s_.size() || s_[i_ + 1] == '\n') {
          ++i_;
          continue;  // reported as unterminated above
        }
        const char e = s_[i_ + 1];
        if (e == '"' || e == '\\') {
          value += e;
        } else if (e == 'n') {
          value += '\n';
        } else if (e == 't') {
          value += '\t';
        } else {
          const Decoded d = decode(s_, i_ + 1);
          const std::string shown = d.cp >= 0x20 && d.cp != 0x7F
                                        ? cat("'\\", s_.substr(i_ + 1, d.len), "'")
                                        : cat("'\\' before ", hex_cp(d.cp < 0 ? 0xFFFD : d.cp));
          error(i_, i_ + 1 + d.len, cat("unknown escape ", shown),
                "a string knows \\\" \\\\ \\n and \\t");
          bad = true;
          i_ += 1 + d.len;
          continue;
        }
        i_ += 2;
        continue;
      }
      if (c == '\r' && i_ + 1 < s_.size() && s_[i_ + 1] == '\n') {
        ++i_;  // a CRLF line end: reported as unterminated above
        continue;
      }
      const auto u = static_cast<unsigned char>(c);
      if ((u < 0x20 && c != '\t') || u == 0x7F) {
        // A raw control byte would travel in the value into messages and
        // paths; a CR here is a line break the string does not end at.
        error(i_, i_ + 1, cat("control character ", hex_cp(u), " in a string"),
              "a string holds printable text and tabs; write a line break as \\n");
        bad = true;
        ++i_;
        continue;
      }
      value += c;
      ++i_;
    }
    Token& t = push(bad ? Tok::kError : Tok::kString, start, i_);
    t.value = std::move(value);
  }

  std::string_view s_;
  uint32_t file_;
  Reporter* reporter_;
  std::size_t i_ = 0;
  bool warned_cr_ = false;
  std::vector<Token> out_;
};

}  // namespace

std::vector<Token> lex(const SourceSet& sources, uint32_t file, Reporter* reporter) {
  return Lexer(sources, file, reporter).run();
}

}  // namespace vfix::dsl
