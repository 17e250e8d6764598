// The vfix C++ plugin SDK: one class and one macro per plugin.
//
//   #include <vfix/sdk.hpp>
//   class Wall final : public vfix::sdk::Fixture {
//    public:
//     static constexpr const char* kName = "wall";
//     static constexpr const char* kVersion = "1.0.0";
//     static constexpr const char* kDescription = "A plane the tool cannot enter.";
//     static constexpr auto kParams = vfix::sdk::schema(
//         vfix::sdk::real("stiffness", "N/m", 500, 0, 5000, "Spring into the wall."));
//     static constexpr uint32_t kStiffness = vfix::sdk::index_of(kParams, "stiffness");
//     using Fixture::Fixture;
//     uint32_t evaluate(const vfix::sdk::FixtureInput&, vfix::sdk::Elements) override;
//     vfix_fixture_info info() const override;
//   };
//   VFIX_FIXTURE_PLUGIN(Wall)
//
// The SDK is header-only: a plugin links nothing of the engine. It turns the
// C ABI of <vfix/abi.h> into virtual calls, keeps parameters in atomics so
// that set_param is safe while the haptic thread evaluates, tracks the device
// lifecycle, and catches every exception at the ABI boundary.
#pragma once

#include <vfix/abi.h>
#include <vfix/frames.hpp>

#include <array>
#include <cmath>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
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

// Thrown by a plugin's constructor or configure() to refuse with a reason.
struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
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

  // [thread-safe, real-time safe] A REAL, INT or BOOL parameter.
  double number(uint32_t i) const noexcept {
    return slots_[i].number.load(std::memory_order_relaxed);
  }
  bool flag(uint32_t i) const noexcept { return number(i) != 0.0; }
  // [thread-safe, real-time safe] A VEC3, never torn: all three components
  // come from one set() (a seqlock over two copies, so the reader finds a
  // stable copy even while the writer is preempted half-way through one).
  Vec3 vector(uint32_t i) const noexcept {
    Vec3 out = Vec3::Zero();
    for (int attempt = 0; attempt < kReadAttempts; ++attempt) {
      if (read_copy(slots_[i].copies[attempt & 1], out)) return out;
    }
    return out;  // unreachable unless set() runs back to back for the whole loop
  }
  // [main-thread] A STRING, MODEL or CURVE parameter (fixed at creation).
  const std::string& string(uint32_t i) const noexcept { return strings_[i]; }

  // [main-thread, one writer] Check and store a runtime update. Returns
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
        for (auto& copy : slots_[i].copies) write_copy(copy, v.vec);
        return true;
      default:
        return fail("type cannot change while running");
    }
  }

 private:
  static constexpr int kReadAttempts = 64;
  struct Copy {
    std::atomic<uint32_t> seq{0};  // odd while being written
    std::atomic<double> v[3];
  };
  struct Slot {
    std::atomic<double> number{0};
    Copy copies[2];
  };
  // A seqlock without fences (TSan has no model of them): the data are
  // stored with release and loaded with acquire, so a reader that sees any
  // value of a write also sees that write's opening increment when it
  // re-reads seq, and a reader that sees a write's closing seq sees its data.
  static bool read_copy(const Copy& c, Vec3& out) noexcept {
    const uint32_t s1 = c.seq.load(std::memory_order_acquire);
    if ((s1 & 1u) != 0) return false;
    for (int k = 0; k < 3; ++k) out[k] = c.v[k].load(std::memory_order_acquire);
    return c.seq.load(std::memory_order_relaxed) == s1;
  }
  static void write_copy(Copy& c, const double* v) noexcept {
    const uint32_t s = c.seq.fetch_add(1, std::memory_order_acq_rel);  // odd: writing
    for (int k = 0; k < 3; ++k) c.v[k].store(v[k], std::memory_order_release);
    c.seq.store(s + 2, std::memory_order_release);
  }

  const vfix_param_desc* desc_;
  uint32_t count_;
  std::unique_ptr<Slot[]> slots_;
  std::vector<std::string> strings_;
};

// What a constructor receives.
struct Context {
  const vfix_host* host;
  const vfix_param_desc* params;
  uint32_t param_count;
  const vfix_param_value* values;
};

// Real-time-safe logging through the host (copied into a lock-free queue).
inline void log(const vfix_host* host, vfix_log_level level, const char* text) noexcept {
  if (host != nullptr && host->log != nullptr) host->log(host, level, text);
}

// ---------------------------------------------------------------------------
// Models: the scene's surfaces and curves, queried at each tick
// ---------------------------------------------------------------------------

// [any thread] The tool is somewhere a fixture should act: finite and
// within a kilometre of the origin (no workspace is larger; beyond it
// squared distances lose all precision). A fixture returns 0 elements
// otherwise.
inline bool in_workspace(const Vec3& p_W) noexcept {
  return p_W.allFinite() && p_W.cwiseAbs().maxCoeff() <= 1e3;
}

struct SurfacePoint {
  Vec3 p_W = Vec3::Zero();   // m, closest point on the surface
  Vec3 n_W = Vec3::Zero();   // unit outward pseudonormal there
  double signed_distance = 0;  // m, + outside
  double stiffness = 0;      // N/m, the triangle's annotation; NaN when none
  uint32_t triangle = 0;
  vfix_feature feature = VFIX_FEATURE_NONE;

  // Within this distance of the surface the pseudonormal dominates
  // outward(); beyond it the direction from the closest point does.
  static constexpr double kBlend = 1e-5;  // m

  // [any thread] The outward unit direction at the tool p_W (whose closest
  // point this is): normalize(sign * (p_W - p_W_closest) + kBlend * n_W).
  // Away from the surface it is the gradient of the distance, so a bias or
  // a spring along it is a potential field even around edges and corners,
  // where the pseudonormal is constant over a wedge and would turn the
  // force at once; at the surface it is the pseudonormal. Continuous through
  // the surface: sign * (p - p_c) goes to zero from both sides and never
  // cancels kBlend * n, because the sign is that of n . (p - p_c).
  Vec3 outward(const Vec3& p_tool_W) const noexcept {
    const double sign = signed_distance < 0.0 ? -1.0 : 1.0;
    const Vec3 z = sign * (p_tool_W - p_W) + kBlend * n_W;
    const double n = z.norm();
    if (!(n > 0.0) || !std::isfinite(n)) return n_W;
    return z / n;
  }
};

struct CurvePoint {
  Vec3 p_W = Vec3::Zero();        // m, closest point on the curve
  Vec3 tangent_W = Vec3::Zero();  // unit, towards increasing s
  Vec3 n_W = Vec3::Zero();        // unit surface normal there, or zero
  double s = 0;                   // m, arc length
  double length = 0;              // m
  double distance = 0;            // m
};

namespace detail {
inline const vfix_model* find_model(const vfix_host* host, const std::string& name,
                                    vfix_model_kind kind) {
  if (host == nullptr || host->struct_size < offsetof(vfix_host, model_api) + sizeof(void*) ||
      host->find_model == nullptr || host->model_api == nullptr)
    throw Error("this engine offers no models (it predates ABI 1.1)");
  const vfix_model* m = host->find_model(host, name.c_str());
  const char* what = kind == VFIX_MODEL_SURFACE ? "surface" : "curve";
  if (m == nullptr) throw Error("no " + std::string(what) + " model named '" + name + "' in the scene");
  if (host->model_api->kind(m) != static_cast<uint32_t>(kind))
    throw Error("model '" + name + "' is not a " + what);
  return m;
}
}  // namespace detail

// A surface model. Bind on the main thread (constructor), query on the
// haptic thread with a cache the fixture owns.
class SurfaceModel {
 public:
  SurfaceModel() = default;  // unbound: every query fails
  // [main-thread] Throws sdk::Error naming the model when the scene has no
  // surface of that name.
  SurfaceModel(const vfix_host* host, const std::string& name)
      : model_(detail::find_model(host, name, VFIX_MODEL_SURFACE)), api_(host->model_api) {}

  bool bound() const noexcept { return model_ != nullptr; }
  // [haptic-thread, one thread per cache] False for a non-finite query (out
  // untouched).
  bool closest(const Vec3& p_W, vfix_query_cache& cache, SurfacePoint& out) const noexcept {
    if (model_ == nullptr) return false;
    vfix_surface_point sp{};
    sp.struct_size = sizeof sp;
    const double q[3] = {p_W.x(), p_W.y(), p_W.z()};
    if (api_->closest_surface(model_, q, &cache, &sp) != 0) return false;
    // The engine answers finite queries with finite points; a NaN here would
    // be a bug, and must not reach a hand.
    if (!as_vec3(sp.p_W).allFinite() || !as_vec3(sp.n_W).allFinite() ||
        !std::isfinite(sp.signed_distance))
      return false;
    out.p_W = as_vec3(sp.p_W);
    out.n_W = as_vec3(sp.n_W);
    out.signed_distance = sp.signed_distance;
    out.stiffness = sp.stiffness;
    out.triangle = sp.triangle;
    out.feature = static_cast<vfix_feature>(sp.feature);
    return true;
  }
  // [thread-safe] Replacements of the geometry so far.
  uint64_t generation() const noexcept { return model_ != nullptr ? api_->generation(model_) : 0; }

 private:
  const vfix_model* model_ = nullptr;
  const vfix_model_api* api_ = nullptr;
};

class CurveModel {
 public:
  CurveModel() = default;
  // [main-thread] Throws sdk::Error naming the curve when the scene has none.
  CurveModel(const vfix_host* host, const std::string& name)
      : model_(detail::find_model(host, name, VFIX_MODEL_CURVE)), api_(host->model_api) {}

  bool bound() const noexcept { return model_ != nullptr; }
  // [haptic-thread, one thread per cache]
  bool closest(const Vec3& p_W, vfix_query_cache& cache, CurvePoint& out) const noexcept {
    if (model_ == nullptr) return false;
    vfix_curve_point cp{};
    cp.struct_size = sizeof cp;
    const double q[3] = {p_W.x(), p_W.y(), p_W.z()};
    if (api_->closest_curve(model_, q, &cache, &cp) != 0) return false;
    copy(cp, out);
    return true;
  }
  // [haptic-thread] The point at arc length s (clamped to the curve); false
  // for an engine before ABI 1.3 (no curve_at) or an empty curve.
  bool at(double s, CurvePoint& out) const noexcept {
    if (model_ == nullptr || api_->struct_size < offsetof(vfix_model_api, curve_at) + sizeof(void*) ||
        api_->curve_at == nullptr)
      return false;
    vfix_curve_point cp{};
    cp.struct_size = sizeof cp;
    if (api_->curve_at(model_, s, &cp) != 0) return false;
    copy(cp, out);
    return true;
  }
  uint64_t generation() const noexcept { return model_ != nullptr ? api_->generation(model_) : 0; }

 private:
  static void copy(const vfix_curve_point& cp, CurvePoint& out) noexcept {
    out.p_W = as_vec3(cp.p_W);
    out.tangent_W = as_vec3(cp.tangent_W);
    out.n_W = as_vec3(cp.n_W);
    out.s = cp.s;
    out.length = cp.length;
    out.distance = cp.distance;
  }

  const vfix_model* model_ = nullptr;
  const vfix_model_api* api_ = nullptr;
};

class PluginBase {
 public:
  explicit PluginBase(const Context& ctx)
      : host_(ctx.host), params_(ctx.params, ctx.param_count, ctx.values) {}
  virtual ~PluginBase() = default;
  PluginBase(const PluginBase&) = delete;
  PluginBase& operator=(const PluginBase&) = delete;

  Params& params() noexcept { return params_; }
  const Params& params() const noexcept { return params_; }
  const vfix_host* host() const noexcept { return host_; }

 private:
  const vfix_host* host_;
  Params params_;
};

// ---------------------------------------------------------------------------
// Fixtures
// ---------------------------------------------------------------------------

struct FixtureInput {
  double t;
  Vec3 p_WT;
  Mat3 R_WT;
  Vec3 v_WT_W;
  Vec3 w_WT_W;
};

using Elements = std::span<vfix_vf_element>;

// Fill an element: frame C and zero gains. Set gains on the result.
inline vfix_vf_element make_element(const Mat3& R_WC, const Vec3& p_WC) noexcept {
  vfix_vf_element e{};
  store(R_WC, e.R_WC);
  store(p_WC, e.p_WC);
  return e;
}

// What info() returns: the bounds the renderer and the conformance suite
// hold the fixture to (see vfix_fixture_info in <vfix/abi.h>).
constexpr vfix_fixture_info fixture_info(uint32_t max_elements, double max_stiffness,
                                         double max_damping, double max_force,
                                         uint32_t flags = 0) noexcept {
  vfix_fixture_info i{};
  i.struct_size = sizeof(vfix_fixture_info);
  i.max_elements = max_elements;
  i.max_stiffness = max_stiffness;
  i.max_damping = max_damping;
  i.max_force = max_force;
  i.flags = flags;
  return i;
}

class Fixture : public PluginBase {
 public:
  using PluginBase::PluginBase;
  // [haptic-thread] Write elements into `out`; return how many. Must not
  // allocate, lock or block. An exception is caught and counted as a fault.
  virtual uint32_t evaluate(const FixtureInput& in, Elements out) = 0;
  // [thread-safe]
  virtual vfix_fixture_info info() const = 0;
};

// ---------------------------------------------------------------------------
// Devices
// ---------------------------------------------------------------------------

enum class Lifecycle : uint32_t { kUnconfigured, kInactive, kActive };

class Device : public PluginBase {
 public:
  using PluginBase::PluginBase;
  // [main-thread] unconfigured -> inactive. Throw sdk::Error to refuse.
  virtual void configure() {}
  // [main-thread] inactive -> active. Throw sdk::Error to refuse.
  virtual void activate() {}
  // [main-thread] active -> inactive. Must leave the device at zero force.
  virtual void deactivate() {}
  // [haptic-thread & inactive|active]
  virtual vfix_rw_status read(double t, vfix_device_state& state) = 0;
  // [haptic-thread & active]
  virtual vfix_rw_status write(double t, const vfix_device_command& cmd) = 0;
  // [thread-safe]
  virtual vfix_device_info info() const = 0;
  // [thread-safe] A networked device's link counters (ABI 1.4): fill `out`
  // (struct_size is set by the glue) and return true; false: no link.
  virtual bool link_stats(vfix_device_link_stats& /*out*/) const { return false; }

  Lifecycle lifecycle() const noexcept { return state_.load(std::memory_order_acquire); }

 private:
  template <class T>
  friend struct DeviceGlue;
  std::atomic<Lifecycle> state_{Lifecycle::kUnconfigured};
};

// ---------------------------------------------------------------------------
// Behaviours (ABI 1.2)
// ---------------------------------------------------------------------------

// What a behaviour sees at one tick (vfix_behavior_input, as Eigen types).
struct BehaviorInput {
  double t;          // s, loop time
  double dt;         // s, loop period
  double t_entered;  // s, loop time of enter()
  uint32_t flags;    // VFIX_BEHAVIOR_*
  const vfix_device_state* master;  // never null
  const vfix_device_state* slave;   // null without a slave

  double t_mode() const noexcept { return t - t_entered; }  // s since enter()
  bool has_slave() const noexcept { return slave != nullptr; }
  bool master_silent() const noexcept { return (flags & VFIX_BEHAVIOR_MASTER_SILENT) != 0; }
  bool slave_silent() const noexcept { return (flags & VFIX_BEHAVIOR_SLAVE_SILENT) != 0; }
  Vec3 p_master_W() const noexcept { return as_vec3(master->p_WT); }  // m
  Vec3 v_master_W() const noexcept { return as_vec3(master->v_WT_W); }  // m/s
  Mat3 R_master_W() const noexcept { return as_mat3(master->R_WT); }
  // Slave state; zero without a slave.
  Vec3 p_slave_W() const noexcept { return slave ? Vec3(as_vec3(slave->p_WT)) : Vec3(Vec3::Zero()); }
  Vec3 v_slave_W() const noexcept { return slave ? Vec3(as_vec3(slave->v_WT_W)) : Vec3(Vec3::Zero()); }
  // measured_cf: the force the environment exerts on the slave's tool (N, W).
  Vec3 f_slave_W() const noexcept { return slave ? Vec3(as_vec3(slave->f_T_W)) : Vec3(Vec3::Zero()); }
};

// What a behaviour writes at one tick: a view on vfix_behavior_output.
class BehaviorOutput {
 public:
  explicit BehaviorOutput(vfix_behavior_output& out) noexcept : out_(out) {}

  // The master's elements: the scene's fixtures, preloaded by the host.
  std::span<vfix_vf_element> master_elements() noexcept {
    return {out_.master_elements, out_.master_count};
  }
  // Drop the fixtures (the master renders only what this behaviour adds).
  void clear_master_elements() noexcept { out_.master_count = 0; }
  // Append one element; false when the host's buffer is full.
  bool add_master_element(const vfix_vf_element& e) noexcept {
    if (out_.master_count >= out_.master_capacity) return false;
    out_.master_elements[out_.master_count++] = e;
    return true;
  }
  // A force on the master's tool, spatial (N, W), added to the rendered one.
  void set_master_force(const Vec3& f_W) noexcept { store(f_W, out_.master_f_W); }

  bool has_slave() const noexcept { return out_.slave != nullptr; }
  // The slave holds where it is (the host's preset).
  void slave_hold() noexcept {
    if (out_.slave != nullptr) out_.slave->mode = VFIX_CMD_NONE;
  }
  // Motion control: the slave goes to p_des (m, W) with a feed-forward velocity.
  void slave_servo_cp(const Vec3& p_des_W, const Vec3& v_des_W = Vec3::Zero()) noexcept {
    if (out_.slave == nullptr) return;
    out_.slave->mode = VFIX_CMD_SERVO_CP;
    store(p_des_W, out_.slave->p_des_WT);
    store(v_des_W, out_.slave->v_des_WT_W);
  }
  // Hybrid motion/force (the paper's Fig. 3): motion to p_des across n_d,
  // the probe applying f_des (N) along n_d (unit, W); admittance_gain
  // (m/(N*s)) 0 = the slave's default.
  void slave_admittance(const Vec3& p_des_W, const Vec3& v_des_W, const Vec3& n_d_W, double f_des,
                        double admittance_gain = 0.0) noexcept {
    if (out_.slave == nullptr) return;
    out_.slave->mode = VFIX_CMD_ADMITTANCE;
    store(p_des_W, out_.slave->p_des_WT);
    store(v_des_W, out_.slave->v_des_WT_W);
    store(n_d_W, out_.slave->n_d_W);
    out_.slave->f_des = f_des;
    out_.slave->admittance_gain = admittance_gain;
  }
  // Say the behaviour has finished (a scan's pattern is complete).
  void set_done() noexcept { out_.flags |= VFIX_BEHAVIOR_DONE; }

  vfix_behavior_output& raw() noexcept { return out_; }

 private:
  vfix_behavior_output& out_;
};

// What info() returns (see vfix_behavior_info in <vfix/abi.h>).
constexpr vfix_behavior_info behavior_info(double max_master_force, double max_slave_force,
                                           uint32_t max_master_elements = 0,
                                           double max_stiffness = 0, double max_damping = 0,
                                           uint32_t flags = 0) noexcept {
  vfix_behavior_info i{};
  i.struct_size = sizeof(vfix_behavior_info);
  i.flags = flags;
  i.max_master_force = max_master_force;
  i.max_slave_force = max_slave_force;
  i.max_master_elements = max_master_elements;
  i.max_stiffness = max_stiffness;
  i.max_damping = max_damping;
  return i;
}

class Behavior : public PluginBase {
 public:
  using PluginBase::PluginBase;
  // [haptic-thread] This behaviour becomes the active one (see
  // vfix_behavior_api.enter). Must not allocate, lock or block.
  virtual void enter(const BehaviorInput& in) { (void)in; }
  // [haptic-thread] One tick. Must not allocate, lock or block. An
  // exception is caught: the master then gets the preloaded fixtures only
  // and the slave holds.
  virtual void evaluate(const BehaviorInput& in, BehaviorOutput& out) = 0;
  // [thread-safe]
  virtual vfix_behavior_info info() const = 0;
};

// ---------------------------------------------------------------------------
// ABI glue (what the macros expand to)
// ---------------------------------------------------------------------------

namespace detail {

inline void write_error(char* error, std::size_t size, const char* text) {
  if (error != nullptr && size > 0) std::snprintf(error, size, "%s", text);
}

template <class T, class Base>
void* create(const vfix_host* host, const vfix_param_value* values, char* error,
             std::size_t error_size) {
  try {
    Context ctx{host, T::kParams.data(), static_cast<uint32_t>(T::kParams.size()), values};
    Base* p = new T(ctx);
    return p;
  } catch (const std::exception& e) {
    write_error(error, error_size, e.what());
  } catch (...) {
    write_error(error, error_size, "unknown exception in constructor");
  }
  return nullptr;
}

template <class Base>
void destroy(void* instance) {
  delete static_cast<Base*>(instance);
}

template <class T, class Base, uint32_t Kind, const void* (*GetInterface)(const char*)>
const vfix_plugin_descriptor* descriptor() {
  static const vfix_plugin_descriptor d{VFIX_ABI_VERSION,
                                        static_cast<uint32_t>(sizeof(vfix_plugin_descriptor)),
                                        Kind,
                                        static_cast<uint32_t>(T::kParams.size()),
                                        T::kName,
                                        T::kVersion,
                                        T::kDescription,
                                        T::kParams.data(),
                                        &create<T, Base>,
                                        &destroy<Base>,
                                        GetInterface};
  return &d;
}

}  // namespace detail

template <class T>
struct FixtureGlue {
  static uint32_t evaluate(void* self, const vfix_fixture_input* in, vfix_vf_element* out,
                           uint32_t capacity) {
    try {
      FixtureInput fi{in->t, as_vec3(in->p_WT), as_mat3(in->R_WT), as_vec3(in->v_WT_W),
                      as_vec3(in->w_WT_W)};
      const uint32_t n = static_cast<Fixture*>(self)->evaluate(fi, Elements(out, capacity));
      return n <= capacity ? n : capacity;
    } catch (...) {
      return 0;  // a fault: the conformance suite reports the throw itself
    }
  }
  static int32_t set_param(void* self, uint32_t index, const vfix_param_value* v, char* error,
                           std::size_t error_size) {
    try {
      return static_cast<Fixture*>(self)->params().set(index, *v, error, error_size) ? 0 : 1;
    } catch (...) {
      detail::write_error(error, error_size, "exception in set_param");
      return 1;
    }
  }
  static void get_info(void* self, vfix_fixture_info* out) {
    // The host says how much room it has in struct_size; a host that leaves
    // it 0 predates the field and gets the ABI 1.0 fields.
    constexpr std::size_t kV10 = offsetof(vfix_fixture_info, flags);
    const std::size_t asked = out->struct_size == 0 ? kV10 : out->struct_size;
    const std::size_t room = asked < sizeof(vfix_fixture_info) ? asked : sizeof(vfix_fixture_info);
    vfix_fixture_info i{};
    try {
      i = static_cast<Fixture*>(self)->info();
    } catch (...) {
      i = vfix_fixture_info{};
    }
    i.struct_size = static_cast<uint32_t>(room);
    std::memcpy(out, &i, room);
  }
  static const void* get_interface(const char* id) {
    static const vfix_fixture_api api{sizeof(vfix_fixture_api), 0, &evaluate, &set_param,
                                      &get_info};
    return std::strcmp(id, VFIX_FIXTURE_INTERFACE) == 0 ? &api : nullptr;
  }
};

template <class T>
struct DeviceGlue {
  static Device* dev(void* self) { return static_cast<Device*>(self); }
  static int32_t configure(void* self, char* error, std::size_t size) {
    Device* d = dev(self);
    if (d->lifecycle() != Lifecycle::kUnconfigured) {
      detail::write_error(error, size, "configure: device is not unconfigured");
      return 1;
    }
    try {
      d->configure();
    } catch (const std::exception& e) {
      detail::write_error(error, size, e.what());
      return 1;
    } catch (...) {
      detail::write_error(error, size, "unknown exception in configure");
      return 1;
    }
    d->state_.store(Lifecycle::kInactive, std::memory_order_release);
    return 0;
  }
  static int32_t activate(void* self, char* error, std::size_t size) {
    Device* d = dev(self);
    if (d->lifecycle() != Lifecycle::kInactive) {
      detail::write_error(error, size, "activate: device is not inactive");
      return 1;
    }
    try {
      d->activate();
    } catch (const std::exception& e) {
      detail::write_error(error, size, e.what());
      return 1;
    } catch (...) {
      detail::write_error(error, size, "unknown exception in activate");
      return 1;
    }
    d->state_.store(Lifecycle::kActive, std::memory_order_release);
    return 0;
  }
  static int32_t deactivate(void* self) {
    Device* d = dev(self);
    if (d->lifecycle() != Lifecycle::kActive) return 1;
    // Refuse commands first, so a write racing with us cannot re-arm a force.
    d->state_.store(Lifecycle::kInactive, std::memory_order_release);
    try {
      d->deactivate();
    } catch (...) {
      return 1;
    }
    return 0;
  }
  static int32_t read(void* self, double t, vfix_device_state* s) {
    Device* d = dev(self);
    if (d->lifecycle() == Lifecycle::kUnconfigured) return VFIX_RW_ERROR;
    try {
      return d->read(t, *s);
    } catch (...) {
      return VFIX_RW_ERROR;
    }
  }
  static int32_t write(void* self, double t, const vfix_device_command* c) {
    Device* d = dev(self);
    if (d->lifecycle() != Lifecycle::kActive) return VFIX_RW_ERROR;
    try {
      return d->write(t, *c);
    } catch (...) {
      return VFIX_RW_ERROR;
    }
  }
  static void get_info(void* self, vfix_device_info* out) {
    try {
      *out = dev(self)->info();
      out->struct_size = sizeof(vfix_device_info);
    } catch (...) {
      *out = vfix_device_info{sizeof(vfix_device_info), 0, 0, 0, 0, 0};
    }
  }
  static int32_t set_param(void* self, uint32_t index, const vfix_param_value* v, char* error,
                           std::size_t error_size) {
    try {
      return dev(self)->params().set(index, *v, error, error_size) ? 0 : 1;
    } catch (...) {
      detail::write_error(error, error_size, "exception in set_param");
      return 1;
    }
  }
  static int32_t get_link_stats(void* self, vfix_device_link_stats* out) {
    if (out == nullptr || out->struct_size < sizeof(uint64_t) * 2) return 1;
    try {
      vfix_device_link_stats full{};
      full.struct_size = sizeof(full);
      if (!dev(self)->link_stats(full)) return 1;
      const std::size_t n = out->struct_size < sizeof(full) ? out->struct_size : sizeof(full);
      const uint32_t size = out->struct_size;
      std::memcpy(out, &full, n);
      out->struct_size = size;
      return 0;
    } catch (...) {
      return 1;
    }
  }
  static const void* get_interface(const char* id) {
    static const vfix_device_api api{sizeof(vfix_device_api), 0,     &configure, &activate,
                                     &deactivate,             &read, &write,     &get_info,
                                     &set_param,              &get_link_stats};
    return std::strcmp(id, VFIX_DEVICE_INTERFACE) == 0 ? &api : nullptr;
  }
};

template <class T>
struct BehaviorGlue {
  static BehaviorInput input(const vfix_behavior_input* in) noexcept {
    return BehaviorInput{in->t, in->dt, in->t_entered, in->flags, in->master, in->slave};
  }
  static void enter(void* self, const vfix_behavior_input* in) {
    try {
      static_cast<Behavior*>(self)->enter(input(in));
    } catch (...) {
      // a fault: the conformance suite reports the throw itself
    }
  }
  static void evaluate(void* self, const vfix_behavior_input* in, vfix_behavior_output* out) {
    const uint32_t preloaded = out->master_count;
    try {
      BehaviorOutput o(*out);
      static_cast<Behavior*>(self)->evaluate(input(in), o);
    } catch (...) {
      out->master_count = preloaded < out->master_count ? preloaded : out->master_count;
      out->master_f_W[0] = out->master_f_W[1] = out->master_f_W[2] = 0.0;
      if (out->slave != nullptr) out->slave->mode = VFIX_CMD_NONE;
    }
  }
  static int32_t set_param(void* self, uint32_t index, const vfix_param_value* v, char* error,
                           std::size_t error_size) {
    try {
      return static_cast<Behavior*>(self)->params().set(index, *v, error, error_size) ? 0 : 1;
    } catch (...) {
      detail::write_error(error, error_size, "exception in set_param");
      return 1;
    }
  }
  static void get_info(void* self, vfix_behavior_info* out) {
    const std::size_t asked = out->struct_size == 0 ? sizeof(vfix_behavior_info) : out->struct_size;
    const std::size_t room = asked < sizeof(vfix_behavior_info) ? asked : sizeof(vfix_behavior_info);
    vfix_behavior_info i{};
    try {
      i = static_cast<Behavior*>(self)->info();
    } catch (...) {
      i = vfix_behavior_info{};
    }
    i.struct_size = static_cast<uint32_t>(room);
    std::memcpy(out, &i, room);
  }
  static const void* get_interface(const char* id) {
    static const vfix_behavior_api api{sizeof(vfix_behavior_api), 0, &enter, &evaluate,
                                       &set_param, &get_info};
    return std::strcmp(id, VFIX_BEHAVIOR_INTERFACE) == 0 ? &api : nullptr;
  }
};

}  // namespace vfix::sdk

#define VFIX_DEFINE_ENTRY_(DESCRIPTOR_EXPR)                                            \
  extern "C" VFIX_EXPORT const vfix_plugin_descriptor* vfix_plugin_entry(void) {        \
    return DESCRIPTOR_EXPR;                                                            \
  }

// One fixture class per shared library.
#define VFIX_FIXTURE_PLUGIN(Class)                                                     \
  VFIX_DEFINE_ENTRY_((::vfix::sdk::detail::descriptor<                                  \
                      Class, ::vfix::sdk::Fixture, VFIX_KIND_FIXTURE,                  \
                      &::vfix::sdk::FixtureGlue<Class>::get_interface>()))

// One device class per shared library.
#define VFIX_DEVICE_PLUGIN(Class)                                                      \
  VFIX_DEFINE_ENTRY_((::vfix::sdk::detail::descriptor<                                  \
                      Class, ::vfix::sdk::Device, VFIX_KIND_DEVICE,                    \
                      &::vfix::sdk::DeviceGlue<Class>::get_interface>()))

// One behaviour class per shared library.
#define VFIX_BEHAVIOR_PLUGIN(Class)                                                    \
  VFIX_DEFINE_ENTRY_((::vfix::sdk::detail::descriptor<                                  \
                      Class, ::vfix::sdk::Behavior, VFIX_KIND_BEHAVIOR,                \
                      &::vfix::sdk::BehaviorGlue<Class>::get_interface>()))
