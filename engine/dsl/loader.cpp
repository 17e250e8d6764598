#include "dsl/loader.hpp"

#include <cstring>
#include <optional>
#include <system_error>

#include "core/regular_file.hpp"
#include "dsl/lexer.hpp"
#include "dsl/parser.hpp"
#include "dsl/text.hpp"

namespace vfix::dsl {

std::filesystem::path absolute_normal(const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::path abs = std::filesystem::absolute(path, ec);
  if (ec) return path.lexically_normal();
  return abs.lexically_normal();
}

std::filesystem::path relative_to(const SourceFile& file, std::string_view written) {
  return (file.absolute.parent_path() / std::filesystem::path(written)).lexically_normal();
}

bool read_script_file(const std::filesystem::path& path, std::string& out, std::string& why) {
  // Only regular files, refused before they are opened: a FIFO blocks the
  // open and a device (/dev/zero) never ends (core/regular_file.hpp).
  FileError fe;
  std::optional<std::string> text = read_regular_file(path, &fe, kMaxScriptBytes);
  if (!text) {
    why = fe.code != 0 ? std::string(std::strerror(fe.code)) : cat("it ", fe.message);
    return false;
  }
  out = std::move(*text);
  return true;
}

namespace {

// What makes two includes the same file: symbolic links resolved where the
// file exists, so that a link cannot hide a cycle.
std::string file_identity(const std::filesystem::path& absolute) {
  std::error_code ec;
  std::filesystem::path c = std::filesystem::weakly_canonical(absolute, ec);
  return ec ? absolute.string() : c.string();
}

class Loader {
 public:
  Loader(SourceSet& sources, Reporter* reporter) : sources_(sources), reporter_(reporter) {}

  std::vector<Stmt> run(const MainScript& main) {
    const std::filesystem::path abs = absolute_normal(main.display);
    std::string text;
    if (main.text) {
      if (main.text->size() > kMaxScriptBytes) {
        if (reporter_ != nullptr)
          reporter_->error_in_file(main.display, "the script is too large",
                                   cat("at most ", std::to_string(kMaxScriptBytes >> 20), " MiB"));
        return {};
      }
      text = std::string(*main.text);
    } else {
      std::string why;
      if (!read_script_file(abs, text, why)) {
        if (reporter_ != nullptr)
          reporter_->error_in_file(main.display, cat("cannot read '", main.display, "': ", why));
        return {};
      }
    }
    if (const std::string bad = prepare_script_text(text); !bad.empty()) {
      if (reporter_ != nullptr) reporter_->error_in_file(main.display, bad);
      return {};
    }
    const uint32_t file = sources_.add(main.display, abs, std::move(text));
    seen_.push_back(file_identity(abs));
    stack_.push_back(Frame{seen_.back(), main.display});
    load(file);
    return std::move(out_);
  }

 private:
  struct Frame {
    std::string identity;
    std::string display;
  };

  void error(Span at, std::string summary, std::string detail = {}) {
    if (reporter_ != nullptr) reporter_->error(at, std::move(summary), std::move(detail));
  }

  void load(uint32_t file) {
    const std::vector<Token> tokens = lex(sources_, file, reporter_);
    std::vector<Stmt> stmts = parse(sources_, tokens, reporter_);
    const bool included = sources_[file].included;
    for (Stmt& s : stmts) {
      if (s.kind != Stmt::Kind::kInclude) {
        s.included = included;
        out_.push_back(std::move(s));
        continue;
      }
      include(file, s);
    }
  }

  void include(uint32_t from, const Stmt& s) {
    const SourceFile& f = sources_[from];
    const std::filesystem::path written(s.text);
    const std::string display =
        (std::filesystem::path(f.display).parent_path() / written).lexically_normal().string();
    const std::filesystem::path abs = relative_to(f, s.text);
    const std::string identity = file_identity(abs);
    for (std::size_t i = 0; i < stack_.size(); ++i) {
      if (stack_[i].identity != identity) continue;
      std::string chain = "include cycle: ";
      for (std::size_t k = i; k < stack_.size(); ++k) chain += stack_[k].display + " -> ";
      chain += display;
      error(s.text_span, std::move(chain), "a file cannot include itself, directly or not");
      return;
    }
    for (const std::string& done : seen_)
      if (done == identity) return;  // a diamond: its statements are in already
    if (stack_.size() >= kMaxIncludeDepth) {
      error(s.text_span, "includes nested too deeply",
            cat("at most ", std::to_string(kMaxIncludeDepth), " files in one another"));
      return;
    }
    std::string text;
    std::string why;
    if (!read_script_file(abs, text, why)) {
      error(s.text_span, cat("cannot read '", display, "': ", why),
            "an include's path is relative to the file that includes it");
      return;
    }
    if (const std::string bad = prepare_script_text(text); !bad.empty()) {
      error(s.text_span, cat(display, ": ", bad));
      return;
    }
    const uint32_t file = sources_.add(display, abs, std::move(text));
    sources_.at(file).included = true;
    seen_.push_back(identity);
    stack_.push_back(Frame{identity, display});
    load(file);
    stack_.pop_back();
  }

  SourceSet& sources_;
  Reporter* reporter_;
  std::vector<Frame> stack_;
  std::vector<std::string> seen_;
  std::vector<Stmt> out_;
};

}  // namespace

std::vector<Stmt> load_program(SourceSet& sources, Reporter* reporter, const MainScript& main) {
  return Loader(sources, reporter).run(main);
}

}  // namespace vfix::dsl
