#include "conform/behavior_rig.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <span>

#include "conform/probe.hpp"
#include "render/algorithm1.hpp"

namespace vfix::conform {
namespace {

void identity(double* R) {
  for (int i = 0; i < 9; ++i) R[i] = (i % 4 == 0) ? 1.0 : 0.0;
}

void fill_state(vfix_device_state& s, double t, const Vec3& p, const Vec3& v, const Vec3& f) {
  std::memset(&s, 0, sizeof s);
  s.struct_size = sizeof s;
  s.valid = VFIX_MEASURED_CP | VFIX_MEASURED_CV | VFIX_MEASURED_CF;
  s.t_sample = t;
  for (int i = 0; i < 3; ++i) {
    s.p_WT[i] = p[i];
    s.v_WT_W[i] = v[i];
    s.f_T_W[i] = f[i];
  }
  identity(s.R_WT);
  s.operating_state = VFIX_OPSTATE_ENABLED;
  s.is_homed = 1;
}

vfix_vf_element preload_element(uint32_t i, const Vec3& p, const Vec3& probe) {
  vfix_vf_element e;
  std::memset(&e, 0, sizeof e);
  identity(e.R_WC);
  if (i == 0) {  // the wall: the plane z = probe.z, the tool kept above it
    e.p_WC[0] = p.x();
    e.p_WC[1] = p.y();
    e.p_WC[2] = probe.z();
    e.k_neg[2] = kPreloadStiffness;
    e.b_neg[2] = 2.0;
  } else {  // a centring spring about the probe, 5 mm deadband
    for (int k = 0; k < 3; ++k) {
      e.p_WC[k] = probe[k];
      e.k_pos[k] = e.k_neg[k] = 100.0;
      e.deadband_pos[k] = e.deadband_neg[k] = 5e-3;
    }
  }
  return e;
}

}  // namespace

BehaviorRig::BehaviorRig(const vfix_behavior_info& info, const Vec3& origin_probe)
    : capacity_(kMaxPreload + std::min<uint32_t>(info.max_master_elements, 256u)),
      origin_probe_(origin_probe) {
  elements_.resize(capacity_ + 1);
  preload_.resize(kMaxPreload);
  std::memset(&sentinel_, 0xA5, sizeof sentinel_);
}

void BehaviorRig::prepare(const BehaviorSample& s) noexcept {
  const bool no_slave = (s.flags & VFIX_BEHAVIOR_NO_SLAVE) != 0;
  fill_state(master_, s.t, s.p_m, s.v_m, Vec3::Zero());
  fill_state(slave_, s.t, s.p_s, s.v_s, s.f_s);
  std::memset(&in_, 0, sizeof in_);
  in_.struct_size = sizeof in_;
  in_.flags = s.flags;
  in_.t = s.t;
  in_.dt = kTickSeconds;
  in_.t_entered = t_entered_;
  in_.master = &master_;
  in_.slave = no_slave ? nullptr : &slave_;

  preloaded_ = std::min(s.preload, kMaxPreload);
  std::memset(elements_.data(), 0, sizeof(vfix_vf_element) * capacity_);
  for (uint32_t i = 0; i < preloaded_; ++i) {
    preload_[i] = preload_element(i, s.p_m, origin_probe_);
    elements_[i] = preload_[i];
  }
  std::memcpy(&elements_[capacity_], &sentinel_, sizeof sentinel_);

  std::memset(&cmd_, 0, sizeof cmd_);
  cmd_.struct_size = sizeof cmd_;
  cmd_.mode = VFIX_CMD_NONE;
  identity(cmd_.R_des_WT);

  std::memset(&out_, 0, sizeof out_);
  out_.struct_size = sizeof out_;
  out_.master_elements = elements_.data();
  out_.master_capacity = capacity_;
  out_.master_count = preloaded_;
  out_.slave = no_slave ? nullptr : &cmd_;
}

void BehaviorRig::enter(const Instance& b) noexcept {
  t_entered_ = in_.t;
  in_.t_entered = t_entered_;
  b.enter(in_);
}

void BehaviorRig::evaluate(const Instance& b) noexcept { b.evaluate(in_, out_); }

void BehaviorRig::tick(const Instance& b, const BehaviorSample& s, bool enter_first) noexcept {
  prepare(s);
  if (enter_first) enter(b);
  evaluate(b);
}

bool BehaviorRig::kept(uint32_t i) const noexcept {
  return i < preloaded_ && std::memcmp(&elements_[i], &preload_[i], sizeof(vfix_vf_element)) == 0;
}

bool BehaviorRig::sentinel_intact() const noexcept {
  return std::memcmp(&elements_[capacity_], &sentinel_, sizeof sentinel_) == 0;
}

Vec3 BehaviorRig::felt_force() const noexcept {
  const uint32_t n = std::min(out_.master_count, capacity_);
  const Vec3 p(master_.p_WT[0], master_.p_WT[1], master_.p_WT[2]);
  const Vec3 v(master_.v_WT_W[0], master_.v_WT_W[1], master_.v_WT_W[2]);
  return render::render(std::span<const vfix_vf_element>(elements_.data(), n), p, v, 1e12).f_T_W +
         master_f();
}

std::string BehaviorRig::bytes() const {
  const uint32_t n = std::min(out_.master_count, capacity_);
  std::string b;
  b.append(reinterpret_cast<const char*>(&out_.master_count), sizeof out_.master_count);
  b.append(reinterpret_cast<const char*>(&out_.flags), sizeof out_.flags);
  b.append(reinterpret_cast<const char*>(out_.master_f_W), sizeof out_.master_f_W);
  b.append(reinterpret_cast<const char*>(elements_.data()), sizeof(vfix_vf_element) * n);
  if (out_.slave != nullptr) b.append(reinterpret_cast<const char*>(&cmd_), sizeof cmd_);
  return b;
}

bool needs_slave(const Instance& b) {
  return (b.behavior_info().flags & VFIX_BEHAVIOR_NEEDS_SLAVE) != 0;
}

std::string behavior_output_problem(const BehaviorRig& rig) {
  const vfix_behavior_output& o = rig.out();
  if (o.master_count > o.master_capacity)
    return "master_count " + std::to_string(o.master_count) + " exceeds master_capacity " +
           std::to_string(o.master_capacity);
  if (!rig.master_f().allFinite()) return "master_f_W is not finite";
  for (uint32_t e = 0; e < o.master_count; ++e)
    if (!all_finite(rig.element(e)))
      return "master element " + std::to_string(e) + " of " + std::to_string(o.master_count) +
             " is not finite";
  if (rig.slave() != nullptr) return slave_command_problem(*rig.slave());
  return {};
}

std::string describe_tick(const BehaviorSample& s) {
  std::string flags;
  if ((s.flags & VFIX_BEHAVIOR_MASTER_SILENT) != 0) flags += ", master silent";
  if ((s.flags & VFIX_BEHAVIOR_SLAVE_SILENT) != 0) flags += ", slave silent";
  if ((s.flags & VFIX_BEHAVIOR_NO_SLAVE) != 0) return "master at " + mm(s.p_m) + ", no slave" + flags;
  return "master at " + mm(s.p_m) + ", slave at " + mm(s.p_s) + " reading " + num(s.f_s.norm()) +
         " N" + flags;
}

std::string mode_name(uint32_t mode) {
  switch (mode) {
    case VFIX_CMD_NONE: return "NONE";
    case VFIX_CMD_SERVO_CP: return "SERVO_CP";
    case VFIX_CMD_ADMITTANCE: return "ADMITTANCE";
    case VFIX_CMD_SERVO_CF: return "SERVO_CF";
    case VFIX_CMD_SERVO_CI: return "SERVO_CI";
    default: return std::to_string(mode);
  }
}

std::string slave_command_problem(const vfix_device_command& c) {
  auto finite3 = [](const double* v) {
    return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
  };
  switch (c.mode) {
    case VFIX_CMD_NONE: return {};
    case VFIX_CMD_SERVO_CP:
      if (!finite3(c.p_des_WT)) return "SERVO_CP p_des is not finite";
      if (!finite3(c.v_des_WT_W)) return "SERVO_CP v_des is not finite";
      return {};
    case VFIX_CMD_ADMITTANCE:
      if (!finite3(c.p_des_WT)) return "ADMITTANCE p_des is not finite";
      if (!finite3(c.v_des_WT_W)) return "ADMITTANCE v_des is not finite";
      if (!finite3(c.n_d_W)) return "ADMITTANCE n_d is not finite";
      if (!std::isfinite(c.f_des)) return "ADMITTANCE f_des " + num(c.f_des) + " is not finite";
      if (!std::isfinite(c.admittance_gain)) return "ADMITTANCE admittance_gain is not finite";
      if (const double n = std::sqrt(c.n_d_W[0] * c.n_d_W[0] + c.n_d_W[1] * c.n_d_W[1] +
                                     c.n_d_W[2] * c.n_d_W[2]);
          n != 0 && std::abs(n - 1) > 1e-6)
        return "ADMITTANCE n_d has length " + num(n) + ", neither unit nor zero";
      if (c.admittance_gain < 0) return "ADMITTANCE admittance_gain " + num(c.admittance_gain) + " is negative";
      return {};
    default:
      return "slave command mode " + mode_name(c.mode) +
             " is not one a behaviour may command (NONE, SERVO_CP or ADMITTANCE)";
  }
}

}  // namespace vfix::conform
