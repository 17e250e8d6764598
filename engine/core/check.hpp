// The engine's two kinds of checks (the design card: "checks of user input
// throw; checks of invariants abort").
//
// VFIX_THROW_UNLESS(cond, parts...)
//   Bad input from a user or a plugin: a script's value, a file's field, a
//   plugin's answer. Throws vfix::InputError (a std::invalid_argument, so
//   every command's existing `catch (const std::exception&)` prints it)
//   whose what() is the parts concatenated: write the message for the user,
//   naming the file/field, the value and what was expected. Main-thread
//   code only: it allocates.
//
// VFIX_DEMAND(cond, parts...)
//   The engine's own invariants: something the engine itself guarantees
//   (an index it computed, a pointer it set). Always on, Release too. It is
//   an expression: true when `cond` holds. When it does not:
//   - off the haptic thread it writes
//       vfix: invariant failed at engine/x.cpp:123: cond (message)
//     to stderr and aborts (a core dump for the bug, no unwinding through
//     code whose state is already wrong);
//   - on the haptic thread (the one HapticLoop runs, marked with
//     set_thread_latch) it records the failure in the loop's Latch and
//     returns false: no allocation, lock, system call or throw. The caller
//     takes its safe path (`if (!VFIX_DEMAND(...)) return 0;`); the loop
//     sees the latch after the phase, has the handler command zero force
//     (TickHandler::fail_safe: masters no force, slaves hold), stops after
//     the tick, and its report (and `vfix run`, which then exits 1) says
//     "invariant failed at engine/x.cpp:123: cond (message)".
//   The message parts are evaluated only on failure. Parts may be string
//   literals, std::string_view, std::string, integers, floating-point
//   numbers, bool and pointers; on the haptic thread they are formatted
//   into a fixed buffer (std::to_chars: no locale, no allocation) and cut
//   at kMessageBytes.
//
// Both are noexcept-safe to place in noexcept code: VFIX_DEMAND never
// throws; VFIX_THROW_UNLESS must not be used there.
#pragma once

#include <atomic>
#include <charconv>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

namespace vfix {

// Bad input: what() is the message for the user; file() and line() say
// which check of the engine refused it (for a bug report, not for the user).
class InputError : public std::invalid_argument {
 public:
  InputError(const std::string& message, const char* file, int line)
      : std::invalid_argument(message), file_(file), line_(line) {}
  const char* file() const noexcept { return file_; }
  int line() const noexcept { return line_; }

 private:
  const char* file_;
  int line_;
};

namespace check {

// Where a VFIX_DEMAND stands: a static constant of the check itself, so
// that recording a failure copies one pointer.
struct Site {
  const char* file;
  int line;
  const char* condition;
};

inline constexpr std::size_t kMessageBytes = 256;

// [any thread, real-time safe] A bounded text buffer: appends until full,
// then cuts. Never allocates.
class FixedText {
 public:
  void append(std::string_view s) noexcept {
    const std::size_t room = kMessageBytes - n_;
    const std::size_t k = s.size() < room ? s.size() : room;
    for (std::size_t i = 0; i < k; ++i) buf_[n_ + i] = s[i];
    n_ += k;
  }
  void append(const char* s) noexcept { append(s != nullptr ? std::string_view(s) : "(null)"); }
  void append(const std::string& s) noexcept { append(std::string_view(s)); }
  void append(bool b) noexcept { append(b ? std::string_view("true") : std::string_view("false")); }
  void append(char c) noexcept { append(std::string_view(&c, 1)); }
  template <class T>
    requires(std::integral<T> && !std::same_as<T, bool> && !std::same_as<T, char>)
  void append(T v) noexcept {
    char tmp[24];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
    append(std::string_view(tmp, static_cast<std::size_t>(r.ptr - tmp)));
  }
  template <std::floating_point T>
  void append(T v) noexcept {
    char tmp[32];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
    append(std::string_view(tmp, r.ec == std::errc{} ? static_cast<std::size_t>(r.ptr - tmp) : 0));
  }
  template <class T>
    requires std::is_enum_v<T>
  void append(T v) noexcept {
    append(static_cast<std::underlying_type_t<T>>(v));
  }
  void append(const void* p) noexcept {
    append("0x");
    char tmp[20];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, reinterpret_cast<std::uintptr_t>(p), 16);
    append(std::string_view(tmp, static_cast<std::size_t>(r.ptr - tmp)));
  }
  std::string_view view() const noexcept { return {buf_, n_}; }

 private:
  char buf_[kMessageBytes];
  std::size_t n_ = 0;
};

// The first invariant failure on a haptic thread, held for the loop that
// owns the thread. Written wait-free by the failing thread, read by the
// loop between phases and by the main thread after the loop has joined.
class Latch {
 public:
  // [haptic, real-time safe] Records the failure if it is the first; counts
  // it either way. False when an earlier failure is already held.
  bool trip(const Site& site, std::string_view message) noexcept;
  // [any] Whether a failure is held (acquire: site() and message() are then
  // complete).
  bool tripped() const noexcept { return state_.load(std::memory_order_acquire) == kSet; }
  // [any, once tripped()] The first failure.
  const Site* site() const noexcept { return tripped() ? site_ : nullptr; }
  std::string_view message() const noexcept {
    return tripped() ? std::string_view(message_, length_) : std::string_view();
  }
  // [any] Every failure recorded, the first included.
  uint64_t failures() const noexcept { return failures_.load(std::memory_order_relaxed); }
  // [main] "invariant failed at engine/x.cpp:123: cond (message)", or "" when
  // none is held. Allocates.
  std::string text() const;
  // [main, no thread using the latch] Forgets the failure.
  void reset() noexcept;

 private:
  static constexpr int kClear = 0, kWriting = 1, kSet = 2;
  std::atomic<int> state_{kClear};
  std::atomic<uint64_t> failures_{0};
  const Site* site_ = nullptr;      // written once, before state_ becomes kSet (release)
  char message_[kMessageBytes] = {};
  std::size_t length_ = 0;
};

// [any thread, real-time safe] `file` (a __FILE__) from the source tree's
// root: the build maps the tree's absolute prefix away
// (-ffile-prefix-map), and ccache's base_dir makes a header's path relative
// to the build directory ("../../engine/core/x.hpp"); the leading "./" and
// "../" go here.
const char* source_path(const char* file) noexcept;

// "invariant failed at FILE:LINE: COND (MESSAGE)"; no parentheses for an
// empty message. [main] allocates.
std::string failure_text(const Site& site, std::string_view message);

// [any thread] Marks the calling thread as a haptic thread whose failures
// go to `latch` (HapticLoop does this at the start of its thread); null
// unmarks it. Touches the thread-local before the rt guard is armed, so
// that no later access can allocate.
void set_thread_latch(Latch* latch) noexcept;
// [any thread, real-time safe] The calling thread's latch, or null.
Latch* thread_latch() noexcept;

// The slow path of VFIX_DEMAND: on a marked thread trips its latch and
// returns false; elsewhere prints and aborts.
[[gnu::cold]] bool demand_failed(const Site& site, const FixedText& message) noexcept;
[[noreturn, gnu::cold]] void abort_on(const Site& site, std::string_view message) noexcept;

template <class... A>
void format_into(FixedText& text, const A&... parts) noexcept {
  (text.append(parts), ...);
}

template <class... A>
[[noreturn, gnu::cold]] void throw_input(const char* file, int line, const A&... parts) {
  std::ostringstream s;
  (s << ... << parts);
  throw InputError(s.str(), source_path(file), line);
}

}  // namespace check
}  // namespace vfix

// The parts are evaluated only when the check fails: a message may call
// something that would be wasted on the common path.
#define VFIX_THROW_UNLESS(cond, ...)                                                     \
  do {                                                                                   \
    if (!static_cast<bool>(cond)) [[unlikely]]                                           \
      ::vfix::check::throw_input(__FILE__, __LINE__ __VA_OPT__(, ) __VA_ARGS__);         \
  } while (0)

#define VFIX_DEMAND(cond, ...)                                                           \
  (__builtin_expect(static_cast<bool>(cond), 1) ? true : [&]() noexcept -> bool {        \
    static constexpr ::vfix::check::Site vfix_demand_site_{__FILE__, __LINE__, #cond};   \
    ::vfix::check::FixedText vfix_demand_text_;                                          \
    ::vfix::check::format_into(vfix_demand_text_ __VA_OPT__(, ) __VA_ARGS__);            \
    return ::vfix::check::demand_failed(vfix_demand_site_, vfix_demand_text_);           \
  }())
