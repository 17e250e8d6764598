// <vfix/sdk/params.hpp>: parameter schemas (real, integer, ...), index_of,
// sdk::Error, and Params, the values a plugin reads on the haptic thread.
// Part of the vfix C++ plugin SDK: a plugin includes <vfix/sdk.hpp>, which
// includes every part.
#pragma once

#include <vfix/abi.h>
#include <vfix/frames.hpp>

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace vfix::sdk {

// ---------------------------------------------------------------------------
// Schema declaration
// ---------------------------------------------------------------------------

constexpr vfix_param_desc real(const char* name, const char* unit, double def, double min,
                               double max, const char* doc,
                               uint32_t flags = VFIX_PARAM_FLAG_RUNTIME) {
  return vfix_param_desc{name, VFIX_PARAM_REAL, flags, unit, def, {0, 0, 0}, min, max, "", doc};
}
constexpr vfix_param_desc integer(const char* name, double def, double min, double max,
                                  const char* doc, uint32_t flags = 0) {
  return vfix_param_desc{name, VFIX_PARAM_INT, flags, "", def, {0, 0, 0}, min, max, "", doc};
}
constexpr vfix_param_desc boolean(const char* name, bool def, const char* doc,
                                  uint32_t flags = VFIX_PARAM_FLAG_RUNTIME) {
  return vfix_param_desc{name, VFIX_PARAM_BOOL, flags, "", def ? 1.0 : 0.0, {0, 0, 0}, 0, 1,
                         "", doc};
}
constexpr vfix_param_desc text(const char* name, const char* def, const char* doc) {
  return vfix_param_desc{name, VFIX_PARAM_STRING, 0, "", 0, {0, 0, 0}, 0, 0, def, doc};
}
constexpr vfix_param_desc vec3(const char* name, const char* unit, double x, double y, double z,
                               double min, double max, const char* doc,
                               uint32_t flags = VFIX_PARAM_FLAG_RUNTIME) {
  return vfix_param_desc{name, VFIX_PARAM_VEC3, flags, unit, 0, {x, y, z}, min, max, "", doc};
}

// A surface model (MODEL) or curve model (CURVE) of the scene, by name.
// Bound once at creation (SurfaceModel::bind); never runtime.
constexpr vfix_param_desc model(const char* name, const char* default_model, const char* doc) {
  return vfix_param_desc{name, VFIX_PARAM_MODEL, 0, "", 0, {0, 0, 0}, 0, 0, default_model, doc};
}
constexpr vfix_param_desc curve(const char* name, const char* default_curve, const char* doc) {
  return vfix_param_desc{name, VFIX_PARAM_CURVE, 0, "", 0, {0, 0, 0}, 0, 0, default_curve, doc};
}

template <class... D>
constexpr std::array<vfix_param_desc, sizeof...(D)> schema(D... d) {
  return {d...};
}

namespace detail {
constexpr bool same(const char* a, const char* b) {
  while (*a != 0 && *a == *b) {
    ++a;
    ++b;
  }
  return *a == *b;
}
}  // namespace detail

// Compile-time index of a parameter; an unknown name does not compile.
template <std::size_t N>
consteval uint32_t index_of(const std::array<vfix_param_desc, N>& params, const char* name) {
  for (std::size_t i = 0; i < N; ++i) {
    if (detail::same(params[i].name, name)) return static_cast<uint32_t>(i);
  }
  throw "vfix::sdk::index_of: no parameter of that name";
}

// Thrown by a plugin's constructor or a device's lifecycle call to refuse
// with a reason.
struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Thrown by a device's lifecycle call (configure, activate, ...) when the
// device is faulted, not merely refusing: the call returns
// VFIX_LIFECYCLE_ERROR and the host goes to on_error. An Error returns
// VFIX_LIFECYCLE_FAILURE (the state is unchanged).
struct Fault : Error {
  using Error::Error;
};

// ---------------------------------------------------------------------------
// Parameters: written on the main thread, read lock-free on the haptic thread
// ---------------------------------------------------------------------------

class Params {
 public:
  Params(const vfix_param_desc* desc, uint32_t count, const vfix_param_value* values)
      : desc_(desc), count_(count), slots_(new Slot[count]) {
    strings_.resize(count);
    for (uint32_t i = 0; i < count; ++i) {
      slots_[i].number.store(values[i].number, std::memory_order_relaxed);
      for (auto& copy : slots_[i].copies)
        for (int c = 0; c < 3; ++c) copy.v[c].store(values[i].vec[c], std::memory_order_relaxed);
      if (values[i].string != nullptr) strings_[i] = values[i].string;
    }
  }

  // [thread-safe] A REAL, INT or BOOL parameter.
  double number(uint32_t i) const noexcept {
    return slots_[i].number.load(std::memory_order_relaxed);
  }
  bool flag(uint32_t i) const noexcept { return number(i) != 0.0; }
  // [thread-safe] A VEC3, never torn: all three components come from one
  // set(). Two copies under a sequence number each, and a count of the
  // readers inside vector(): set() writes one copy at a time and starts a
  // copy only when no reader is inside, so a reader overlaps at most one
  // copy's write, whatever it is preempted for, and the other copy is
  // stable. The second attempt therefore always succeeds; the reader is
  // wait-free (two attempts, no loop on the writer) and the writer, on the
  // main thread, waits at most for a reader's few loads.
  Vec3 vector(uint32_t i) const noexcept {
    const Slot& s = slots_[i];
    Vec3 out = Vec3::Zero();
    s.readers.fetch_add(1, std::memory_order_seq_cst);
    const bool stable = read_copy(s.copies[0], out) || read_copy(s.copies[1], out);
    s.readers.fetch_sub(1, std::memory_order_release);
    // Unreachable by the argument above; counted rather than trusted, so a
    // test (and the conformance suite's param-thread-safety) can see it.
    if (!stable) torn_reads_.fetch_add(1, std::memory_order_relaxed);
    return out;
  }
  // [thread-safe] vector() calls that found no stable copy (must stay 0).
  uint64_t torn_reads() const noexcept { return torn_reads_.load(std::memory_order_relaxed); }
  // [main-thread] A STRING, MODEL or CURVE parameter (fixed at creation).
  const std::string& string(uint32_t i) const noexcept { return strings_[i]; }

  // [main-thread] (one writer) Check and store a runtime update. Returns
  // false with a reason naming the parameter and the expected range.
  bool set(uint32_t i, const vfix_param_value& v, char* error, std::size_t error_size) {
    auto fail = [&](const char* why) {
      if (error != nullptr && error_size > 0) {
        if (i < count_ && desc_[i].type != VFIX_PARAM_STRING)
          std::snprintf(error, error_size, "parameter '%s': %s (expected %g to %g%s%s)",
                        desc_[i].name, why, desc_[i].min, desc_[i].max,
                        desc_[i].unit[0] != 0 ? " " : "", desc_[i].unit);
        else
          std::snprintf(error, error_size, "parameter '%s': %s",
                        i < count_ ? desc_[i].name : "?", why);
      }
      return false;
    };
    if (i >= count_) return fail("index out of range");
    const vfix_param_desc& d = desc_[i];
    if ((d.flags & VFIX_PARAM_FLAG_RUNTIME) == 0) return fail("cannot change while running");
    auto in_range = [&](double x) { return x == x && x >= d.min && x <= d.max; };
    switch (d.type) {
      case VFIX_PARAM_REAL:
      case VFIX_PARAM_INT:
      case VFIX_PARAM_BOOL:
        if (!in_range(v.number)) return fail("value outside its range");
        if (d.type != VFIX_PARAM_REAL && v.number != static_cast<double>(static_cast<int64_t>(v.number)))
          return fail("value is not a whole number");
        slots_[i].number.store(v.number, std::memory_order_relaxed);
        return true;
      case VFIX_PARAM_VEC3:
        for (int c = 0; c < 3; ++c)
          if (!in_range(v.vec[c])) return fail("component outside its range");
        for (Copy& copy : slots_[i].copies) {
          wait_for_no_reader(slots_[i]);
          write_copy(copy, v.vec);
        }
        return true;
      default:
        return fail("type cannot change while running");
    }
  }

 private:
  struct Copy {
    std::atomic<uint32_t> seq{0};  // odd while being written
    std::atomic<double> v[3];
  };
  struct Slot {
    std::atomic<double> number{0};
    Copy copies[2];
    mutable std::atomic<uint32_t> readers{0};  // inside vector() now
  };
  // The writer is the main thread: it may wait, the haptic thread never.
  static void wait_for_no_reader(const Slot& s) noexcept {
    while (s.readers.load(std::memory_order_seq_cst) != 0) std::this_thread::yield();
  }
  // A seqlock without fences (TSan has no model of them): the data are
  // stored with release and loaded with acquire, so a reader that sees any
  // value of a write also sees that write's opening increment when it
  // re-reads seq, and a reader that sees a write's closing seq sees its data.
  // The closing store and the reader's first load are seq_cst: set() reads
  // `readers` right after closing a copy, a reader bumps `readers` right
  // before opening one, and with weaker orders (x86's store buffer) the
  // writer could see no reader while the reader still saw the copy open,
  // then find the other copy open too (a torn read, seen once in 133k by
  // the conformance suite's param-thread-safety). seq_cst orders the pair.
  static bool read_copy(const Copy& c, Vec3& out) noexcept {
    const uint32_t s1 = c.seq.load(std::memory_order_seq_cst);
    if ((s1 & 1u) != 0) return false;
    for (int k = 0; k < 3; ++k) out[k] = c.v[k].load(std::memory_order_acquire);
    return c.seq.load(std::memory_order_relaxed) == s1;
  }
  static void write_copy(Copy& c, const double* v) noexcept {
    const uint32_t s = c.seq.fetch_add(1, std::memory_order_acq_rel);  // odd: writing
    for (int k = 0; k < 3; ++k) c.v[k].store(v[k], std::memory_order_release);
    c.seq.store(s + 2, std::memory_order_seq_cst);
  }

  const vfix_param_desc* desc_;
  uint32_t count_;
  std::unique_ptr<Slot[]> slots_;
  std::vector<std::string> strings_;
  mutable std::atomic<uint64_t> torn_reads_{0};
};

}  // namespace vfix::sdk
