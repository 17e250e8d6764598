#include "core/check.hpp"

#include <unistd.h>

#include <cstdlib>

namespace vfix::check {
namespace {

// The thread's latch: non-null exactly on a haptic thread. Constant
// initialised, so reading it never runs an initialiser.
thread_local Latch* t_latch = nullptr;

// write(2) until done or refused: no stdio buffer, no lock, usable from a
// thread whose state is already suspect.
void write_all(int fd, std::string_view s) noexcept {
  while (!s.empty()) {
    const ssize_t n = ::write(fd, s.data(), s.size());
    if (n <= 0) return;
    s.remove_prefix(static_cast<std::size_t>(n));
  }
}

// The line both the abort and the report print, into a fixed buffer.
template <class Out>
void compose(Out& out, const Site& site, std::string_view message) noexcept {
  out.append("invariant failed at ");
  out.append(source_path(site.file));
  out.append(":");
  out.append(site.line);
  out.append(": ");
  out.append(site.condition);
  if (!message.empty()) {
    out.append(" (");
    out.append(message);
    out.append(")");
  }
}

struct StringOut {
  std::string s;
  void append(std::string_view v) { s.append(v); }
  void append(const char* v) { s.append(v != nullptr ? v : "(null)"); }
  void append(int v) { s.append(std::to_string(v)); }
};

}  // namespace

const char* source_path(const char* file) noexcept {
  if (file == nullptr) return "(unknown)";
  for (;;) {
    if (file[0] == '.' && file[1] == '/') file += 2;
    else if (file[0] == '.' && file[1] == '.' && file[2] == '/') file += 3;
    else return file;
  }
}

bool Latch::trip(const Site& site, std::string_view message) noexcept {
  failures_.fetch_add(1, std::memory_order_relaxed);
  int expected = kClear;
  if (!state_.compare_exchange_strong(expected, kWriting, std::memory_order_acquire,
                                      std::memory_order_relaxed))
    return false;
  site_ = &site;
  const std::size_t n = message.size() < kMessageBytes ? message.size() : kMessageBytes;
  for (std::size_t i = 0; i < n; ++i) message_[i] = message[i];
  length_ = n;
  state_.store(kSet, std::memory_order_release);
  return true;
}

std::string Latch::text() const {
  const Site* s = site();
  return s != nullptr ? failure_text(*s, message()) : std::string();
}

void Latch::reset() noexcept {
  site_ = nullptr;
  length_ = 0;
  failures_.store(0, std::memory_order_relaxed);
  state_.store(kClear, std::memory_order_release);
}

std::string failure_text(const Site& site, std::string_view message) {
  StringOut out;
  compose(out, site, message);
  return std::move(out.s);
}

void set_thread_latch(Latch* latch) noexcept { t_latch = latch; }

Latch* thread_latch() noexcept { return t_latch; }

bool demand_failed(const Site& site, const FixedText& message) noexcept {
  if (Latch* latch = t_latch) {
    latch->trip(site, message.view());
    return false;
  }
  abort_on(site, message.view());
}

void abort_on(const Site& site, std::string_view message) noexcept {
  // Room for the site and a whole message: the file name and condition are
  // the compiler's strings, bounded in practice, cut here if not.
  struct Line {
    char buf[2 * kMessageBytes + 512];
    std::size_t n = 0;
    void append(std::string_view s) noexcept {
      for (char c : s) {
        if (n == sizeof buf) return;
        buf[n++] = c;
      }
    }
    void append(const char* s) noexcept { append(std::string_view(s != nullptr ? s : "(null)")); }
    void append(int v) noexcept {
      char tmp[16];
      const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
      append(std::string_view(tmp, static_cast<std::size_t>(r.ptr - tmp)));
    }
  } line;
  line.append("vfix: ");
  compose(line, site, message);
  line.append("\n");
  write_all(STDERR_FILENO, std::string_view(line.buf, line.n));
  std::abort();
}

}  // namespace vfix::check
