#include "scene/teleop_scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

#include "plugin/behavior_instance.hpp"
#include "plugin/device_instance.hpp"
#include "plugin/fixture_instance.hpp"
#include "render/algorithm1.hpp"
#include "scene/mode_set.hpp"
#include "scene/telemetry.hpp"
#include "explore/exploration_log.hpp"

namespace vfix {

namespace {

void init_state(vfix_device_state& s) {
  s = vfix_device_state{};
  s.struct_size = sizeof(vfix_device_state);
  store_identity(s.R_WT);
}

void init_command(vfix_device_command& c) {
  c = vfix_device_command{};
  c.struct_size = sizeof(vfix_device_command);
  c.mode = VFIX_CMD_NONE;
  store_identity(c.R_des_WT);
}

// A fixture instance as a composition leaf.
uint32_t evaluate_fixture(void* self, const vfix_fixture_input& in, vfix_vf_element* out,
                          uint32_t capacity) noexcept {
  return static_cast<FixtureInstance*>(self)->evaluate(in, out, capacity);
}

}  // namespace

TeleopScene::TeleopScene(DeviceInstance& master, DeviceInstance* slave,
                         std::vector<FixtureInstance*> fixtures, SceneOptions options)
    : master_(master), slave_(slave), owned_(std::make_unique<render::Composition>()) {
  std::vector<render::Composition::NodeId> leaves;
  for (FixtureInstance* f : fixtures) {
    leaves.push_back(owned_->leaf(render::ElementSource{f, &evaluate_fixture},
                                  std::string(f->name())));
  }
  owned_->sum(std::move(leaves));
  fixtures_ = owned_.get();
  const uint32_t per = std::max<uint32_t>(1, options.max_elements_per_fixture);
  options.max_elements = std::max<uint32_t>(1, per * static_cast<uint32_t>(fixtures.size()));
  init(options);
}

TeleopScene::TeleopScene(DeviceInstance& master, DeviceInstance* slave,
                         render::Composition& fixtures, SceneOptions options)
    : master_(master), slave_(slave), fixtures_(&fixtures) {
  init(options);
}

void TeleopScene::init(const SceneOptions& options) {
  fixture_capacity_ = std::max<uint32_t>(1, options.max_elements);
  max_behavior_elements_ = options.max_behavior_elements;
  elements_.resize(fixture_capacity_);
  const vfix_device_info mi = master_.info();
  master_max_force_ = mi.max_force > 0 ? mi.max_force : 0;
  master_takes_ci_ = (mi.command_modes & VFIX_CMD_SERVO_CI) != 0;
  master_watchdog_ = options.watchdog_s > 0 ? options.watchdog_s : mi.watchdog;
  if (slave_ != nullptr) {
    const vfix_device_info si = slave_->info();
    slave_watchdog_ = options.watchdog_s > 0 ? options.watchdog_s : si.watchdog;
  }
  if (master_watchdog_ <= 0) master_watchdog_ = 0.030;  // the dVRK's PC-FPGA watchdog
  if (slave_watchdog_ <= 0) slave_watchdog_ = 0.030;
  if (options.fault_after_s > 0) fault_after_s_ = options.fault_after_s;
  if (options.recovery_ramp_s > 0) recovery_ramp_s_ = options.recovery_ramp_s;
  init_state(master_state_);
  init_state(slave_state_);
  init_command(master_cmd_);
  init_command(slave_cmd_);
  stats_.master_p_min_z = std::numeric_limits<double>::infinity();
  // The trial fixtures: one per distinct label, in leaf order.
  leaf_slot_.assign(fixtures_->leaf_count(), kNoSlot);
  for (uint32_t i = 0; i < fixtures_->leaf_count(); ++i) {
    const std::string& label = fixtures_->leaf_label(i);
    if (label.empty()) continue;
    const auto it = std::find(trial_labels_.begin(), trial_labels_.end(), label);
    if (it != trial_labels_.end()) {
      leaf_slot_[i] = static_cast<uint8_t>(it - trial_labels_.begin());
    } else if (trial_labels_.size() < record::kMaxTrialFixtures) {
      leaf_slot_[i] = static_cast<uint8_t>(trial_labels_.size());
      trial_labels_.push_back(label);
    } else {
      bool seen = false;  // counted once per label, though several leaves may share it
      for (uint32_t j = 0; j < i && !seen; ++j)
        seen = leaf_slot_[j] == kNoSlot && fixtures_->leaf_label(j) == label;
      if (!seen) ++trial_labels_over_;
    }
  }
  // Attribution runs every tick (the report's per-fixture activity, the
  // view's forces): its buffers are made here, never on the haptic thread.
  leaf_of_.assign(fixture_capacity_, 0);
  fixture_tick_.assign(fixtures_->leaf_count(), FixtureTick{});
  fixture_stats_.assign(fixtures_->leaf_count(), FixtureStats{});
  leaf_live_.assign(fixtures_->leaf_count(), 0);
}

void TeleopScene::set_trial_event(TrialEvent event) noexcept {
  if (trial_tap_ == nullptr || event.code == TrialEventCode::none) return;
  if (trial_event_count_ == kTrialEventQueue) {
    ++stats_.trial_events_dropped;
    return;
  }
  trial_events_[(trial_event_head_ + trial_event_count_) % kTrialEventQueue] = event;
  ++trial_event_count_;
}

void TeleopScene::set_trial_perceived(const Vec3& p_W) noexcept {
  trial_perceived_ = p_W;
  trial_has_perceived_ = true;
}

void TeleopScene::attribute_fixtures(const vfix_vf_element* elements, uint32_t count) noexcept {
  const std::size_t leaves = fixture_tick_.size();
  for (std::size_t l = 0; l < leaves; ++l) {
    FixtureTick& t = fixture_tick_[l];
    t.f_W.setZero();
    t.active = fixtures_->leaf_returned(static_cast<uint32_t>(l)) > 0;
    t.chosen = false;
    leaf_live_[l] = 0;
  }
  const Vec3 p = as_vec3(master_state_.p_WT);
  const Vec3 v = as_vec3(master_state_.v_WT_W);
  for (uint32_t i = 0; i < count; ++i) {
    const uint16_t leaf = leaf_of_[i];
    if (leaf >= leaves) continue;
    FixtureTick& t = fixture_tick_[leaf];
    t.chosen = true;
    t.f_W += render::element_force(elements[i], p, v);
    if (!render::element_inert(elements[i])) leaf_live_[leaf] = 1;
  }
  // As render() would saturate these elements alone.
  auto saturate = [this](Vec3& f) {
    const double fn = f.norm();
    if (!(master_max_force_ > 0)) {
      f.setZero();
    } else if (fn > master_max_force_) {
      f *= master_max_force_ / fn;
    }
  };
  if (trial_tap_ != nullptr) {
    // A trial fixture is a label: its leaves' forces summed, then saturated.
    std::array<Vec3, record::kMaxTrialFixtures> f;
    for (Vec3& x : f) x.setZero();
    for (std::size_t l = 0; l < leaves && l < leaf_slot_.size(); ++l)
      if (leaf_slot_[l] != kNoSlot) f[leaf_slot_[l]] += fixture_tick_[l].f_W;
    const std::size_t n = trial_labels_.size();
    trial_.fixture_count = static_cast<uint8_t>(n);
    for (std::size_t k = 0; k < n; ++k) {
      saturate(f[k]);
      for (int a = 0; a < 3; ++a) trial_.fixture_f[k][a] = f[k][a];
    }
  }
  for (std::size_t l = 0; l < leaves; ++l) {
    FixtureTick& t = fixture_tick_[l];
    if (!t.chosen) {
      // Nothing rendered: zero force, nothing to saturate.
      if (t.active) ++fixture_stats_[l].active_ticks;
      continue;
    }
    saturate(t.f_W);
    if (!t.active) continue;
    FixtureStats& st = fixture_stats_[l];
    ++st.active_ticks;
    const double fn = t.f_W.norm();
    st.force_sum += fn;
    st.force_max = std::max(st.force_max, fn);
    ++st.chosen_ticks;
    if (leaf_live_[l] == 0) ++st.inert_ticks;
  }
}

void TeleopScene::push_trial_sample(const TickContext& ctx) noexcept {
  record::TrialSample& s = trial_;
  s.t = ctx.t;
  const Eigen::Quaterniond qm(Mat3(as_mat3(master_state_.R_WT)));
  for (int a = 0; a < 3; ++a) {
    s.master_p[a] = master_state_.p_WT[a];
    s.master_v[a] = master_state_.v_WT_W[a];
    s.master_f[a] = last_master_f_[a];
  }
  s.master_q = {qm.x(), qm.y(), qm.z(), qm.w()};
  s.master_buttons = master_state_.buttons;
  s.has_slave = slave_ != nullptr;
  if (slave_ != nullptr) {
    const Eigen::Quaterniond qs(Mat3(as_mat3(slave_state_.R_WT)));
    // The slave's commanded position: servo_cp's and admittance's x_des;
    // holding (NONE), where it is.
    const bool has_x_des =
        slave_cmd_.mode == VFIX_CMD_SERVO_CP || slave_cmd_.mode == VFIX_CMD_ADMITTANCE;
    const double* x_des = has_x_des ? slave_cmd_.p_des_WT : slave_state_.p_WT;
    const Eigen::Quaterniond qd(Mat3(as_mat3(has_x_des ? slave_cmd_.R_des_WT : slave_state_.R_WT)));
    for (int a = 0; a < 3; ++a) {
      s.slave_p[a] = slave_state_.p_WT[a];
      s.slave_f[a] = slave_state_.f_T_W[a];
      s.setpoint_p[a] = x_des[a];
    }
    s.slave_q = {qs.x(), qs.y(), qs.z(), qs.w()};
    s.setpoint_q = {qd.x(), qd.y(), qd.z(), qd.w()};
    s.slave_buttons = slave_state_.buttons;
  }
  s.mode = active_ == ModeSet::kNone ? record::kNoTrialMode : active_;
  s.event_code = 0;
  s.event_arg = 0;
  if (trial_event_count_ > 0) {
    const TrialEvent e = trial_events_[trial_event_head_];
    trial_event_head_ = (trial_event_head_ + 1) % kTrialEventQueue;
    --trial_event_count_;
    s.event_code = static_cast<uint16_t>(e.code);
    s.event_arg = e.arg;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int a = 0; a < 3; ++a) s.perceived[a] = trial_has_perceived_ ? trial_perceived_[a] : nan;
  trial_has_perceived_ = false;
  if (!trial_tap_->push(s)) ++stats_.trial_samples_dropped;
  s.fixture_count = 0;  // the next tick's attribution sets them again
  for (auto& f : s.fixture_f) f = {0, 0, 0};
}

void TeleopScene::on_start() {
  // The first read happens here, outside the timed ticks, so the watchdog
  // starts from a real sample and not from zero.
  master_.read(0.0, master_state_);
  if (slave_ != nullptr) slave_->read(0.0, slave_state_);
}

bool TeleopScene::silent(const vfix_device_state& s, double t, double watchdog) const noexcept {
  // A sample from the future or a non-finite stamp is as bad as an old one.
  const double age = t - s.t_sample;
  return !(age <= watchdog) || age < -watchdog;
}

void TeleopScene::read(const TickContext& ctx) noexcept {
  const vfix_rw_status mr = master_.read(ctx.t, master_state_);
  if (mr != VFIX_RW_OK && mr != VFIX_RW_FAULT) ++stats_.master_read_errors;
  vfix_rw_status sr = VFIX_RW_OK;
  if (slave_ != nullptr) {
    sr = slave_->read(ctx.t, slave_state_);
    if (sr != VFIX_RW_OK && sr != VFIX_RW_FAULT) ++stats_.slave_read_errors;
  }

  // A faulted device's state is stale, and its silence is the fault's, not
  // the watchdog's.
  const bool m_silent = silent(master_state_, ctx.t, master_watchdog_);
  const bool s_silent = slave_ != nullptr && silent(slave_state_, ctx.t, slave_watchdog_);
  watch_read(master_, mr, m_silent, ctx.t, master_watch_);
  if (slave_ != nullptr) watch_read(*slave_, sr, s_silent, ctx.t, slave_watch_);
  update_fault_state(ctx.t);
  const bool m_counted = m_silent && !master_watch_.faulted;
  const bool s_counted = s_silent && !slave_watch_.faulted;
  if (m_counted && !master_silent_) ++stats_.watchdog_trips;
  if (s_counted && !slave_silent_) ++stats_.watchdog_trips;
  if (m_counted || s_counted) ++stats_.watchdog_ticks;
  master_silent_ = m_silent || master_watch_.faulted;
  slave_silent_ = s_silent || slave_watch_.faulted;
}

void TeleopScene::watch_read(DeviceInstance& d, vfix_rw_status r, bool is_silent, double t,
                             FaultWatch& w) noexcept {
  if (w.faulted) {
    if (d.faulted()) return;
    // Back from a recovery (the main thread opened the gate): the streaks
    // start again now.
    w.last_read_ok = w.last_write_ok = w.last_fresh = t;
  }
  if (r == VFIX_RW_FAULT) return;  // the gate is closed already
  if (r == VFIX_RW_OK) w.last_read_ok = t;
  if (!is_silent) w.last_fresh = t;
  // Only atomics: DeviceInstance::fault is one compare-exchange.
  if (t - w.last_read_ok > fault_after_s_) {
    d.fault(plugin::DeviceFault::kErrors);
  } else if (t - w.last_fresh > fault_after_s_) {
    d.fault(plugin::DeviceFault::kLost);
  }
}

void TeleopScene::watch_write(DeviceInstance& d, vfix_rw_status r, double t,
                              FaultWatch& w) noexcept {
  if (w.faulted || r == VFIX_RW_FAULT) return;
  if (r == VFIX_RW_OK) w.last_write_ok = t;
  if (t - w.last_write_ok > fault_after_s_) d.fault(plugin::DeviceFault::kErrors);
}

void TeleopScene::update_fault_state(double t) noexcept {
  const bool mf = master_.faulted();
  const bool sf = slave_ != nullptr && slave_->faulted();
  if (mf && !master_watch_.faulted) ++stats_.master_faults;
  if (sf && !slave_watch_.faulted) ++stats_.slave_faults;
  master_watch_.faulted = mf;
  slave_watch_.faulted = sf;
  const bool any = mf || sf;
  if (any) ++stats_.fault_ticks;
  if (faulted_ && !any) {
    // Every device is back (recovered on the main thread): the second phase
    // of the switch, here between two ticks. The force comes back through a
    // ramp from zero; with modes the active one is entered again, so it
    // starts from where the devices are now.
    ++stats_.recoveries;
    recovery_ramp_ = true;
    recovered_at_ = t;
    if (modes_ != nullptr && active_ < modes_->size()) {
      previous_ = ModeSet::kNone;
      handed_over_ = false;
      ramping_ = true;
      ramp_start_ = t;
      t_entered_ = t;
      slave_at_switch_.p_WT = as_vec3(slave_state_.p_WT);
      slave_at_switch_.f_applied_W = -as_vec3(slave_state_.f_T_W);
      if (!slave_at_switch_.p_WT.allFinite()) slave_at_switch_.p_WT.setZero();
      if (!slave_at_switch_.f_applied_W.allFinite()) slave_at_switch_.f_applied_W.setZero();
    } else {
      slave_at_switch_.p_WT = as_vec3(slave_state_.p_WT);
      slave_at_switch_.f_applied_W = Vec3::Zero();
      if (!slave_at_switch_.p_WT.allFinite()) slave_at_switch_.p_WT.setZero();
    }
  }
  faulted_ = any;
}

double TeleopScene::recovery_weight(double t) noexcept {
  if (!recovery_ramp_) return 1.0;
  const double w = scene::ramp_weight((t - recovered_at_) / recovery_ramp_s_);
  if (w >= 1.0) {
    recovery_ramp_ = false;
    return 1.0;
  }
  ++stats_.recovery_ramp_ticks;
  return w;
}

void TeleopScene::set_modes(ModeSet* modes) {
  modes_ = modes;
  if (modes_ == nullptr) return;
  // Room for the fixtures and what a behaviour adds (the most any mode
  // declares, at least the options' default); the fading mode gets a buffer
  // of its own, so both can be evaluated in one tick.
  uint32_t extra = max_behavior_elements_;
  for (uint32_t i = 0; i < modes_->size(); ++i)
    extra = std::max(extra, modes_->behavior(i).info().max_master_elements);
  elements_.resize(fixture_capacity_ + static_cast<std::size_t>(extra));
  prev_elements_.resize(elements_.size());
  init_command(next_cmd_);
  init_command(prev_cmd_);
}

void TeleopScene::evaluate(const TickContext& ctx) noexcept {
  ++stats_.ticks;
  const Vec3 p_WT = as_vec3(master_state_.p_WT);

  vfix_fixture_input in{};
  in.struct_size = sizeof(in);
  in.t = ctx.t;
  std::copy_n(master_state_.p_WT, 3, in.p_WT);
  std::copy_n(master_state_.R_WT, 9, in.R_WT);
  std::copy_n(master_state_.v_WT_W, 3, in.v_WT_W);
  std::copy_n(master_state_.w_WT_W, 3, in.w_WT_W);

  if (modes_ != nullptr && modes_->size() > 0) {
    // Each mode renders its own fixtures: evaluated once the switch (if
    // any) is decided.
    fixture_in_ = in;
    evaluate_modes(ctx);
  } else {
    const std::span<vfix_vf_element> fixture_room(elements_.data(), fixture_capacity_);
    element_count_ = fixtures_->evaluate_observed(fixtures_->root(), in, fixture_room, leaf_of_);
    fixture_count_ = element_count_;
    attribute_fixtures(elements_.data(), element_count_);
    if (element_count_ > 0) ++stats_.active_element_ticks;
    const render::RenderResult r = render::render(
        std::span<const vfix_vf_element>(elements_.data(), element_count_), p_WT,
        as_vec3(master_state_.v_WT_W), master_max_force_);
    evaluate_fixed(ctx, r);
  }

  if (slave_ != nullptr) {
    stats_.slave_force_max = std::max(stats_.slave_force_max, as_vec3(slave_state_.f_T_W).norm());
    stats_.slave_p_final = as_vec3(slave_state_.p_WT);
  }
  stats_.master_p_final = p_WT;
  stats_.master_p_min_z = std::min(stats_.master_p_min_z, p_WT.z());
  if (telemetry_ != nullptr) publish_telemetry(ctx);
  if (exploration_ != nullptr && slave_ != nullptr) {
    explore::TapSample t;
    t.t = ctx.t;
    for (int i = 0; i < 3; ++i) {
      t.tool_W[i] = slave_state_.p_WT[i];
      t.force_W[i] = slave_state_.f_T_W[i];
    }
    for (int i = 0; i < 9; ++i) t.R_WT[i] = slave_state_.R_WT[i];
    t.mode = active_;
    exploration_->tap_push(t);  // a full ring drops and counts: never waits
  }
  if (trial_tap_ != nullptr) push_trial_sample(ctx);
}

void TeleopScene::publish_telemetry(const TickContext& ctx) noexcept {
  // Filled in place: the slot is the one copy of the tick (and it holds an
  // older tick's values, so every field is set).
  TelemetrySample& s = telemetry_->begin_publish();
  s.tick = ctx.index;
  s.t = ctx.t;
  s.master_p_W = as_vec3(master_state_.p_WT);
  s.master_v_W = as_vec3(master_state_.v_WT_W);
  s.master_f_W = last_master_f_;
  std::copy_n(master_state_.R_WT, 9, s.master_R_WT);
  s.master_buttons = master_state_.buttons;
  s.master_silent = master_silent_;
  s.has_slave = slave_ != nullptr;
  if (slave_ != nullptr) {
    s.slave_p_W = as_vec3(slave_state_.p_WT);
    s.slave_v_W = as_vec3(slave_state_.v_WT_W);
    s.slave_f_W = as_vec3(slave_state_.f_T_W);
    std::copy_n(slave_state_.R_WT, 9, s.slave_R_WT);
    s.slave_buttons = slave_state_.buttons;
    s.slave_silent = slave_silent_;
  } else {
    s.slave_p_W.setZero();
    s.slave_v_W.setZero();
    s.slave_f_W.setZero();
    s.slave_buttons = 0;
    s.slave_silent = false;
  }
  s.mode = active_;
  s.t_mode_entered = t_entered_;
  s.ramping = ramping_;
  // The composed elements, up to the cap, each with its fixture leaf
  // (elements past fixture_count_ are a behaviour's); each leaf's part of
  // this tick (fixture_tick_, computed in evaluate).
  s.element_total = element_count_;
  s.element_count = std::min<uint32_t>(element_count_, kMaxTelemetryElements);
  std::copy_n(elements_.data(), s.element_count, s.elements);
  for (uint32_t i = 0; i < s.element_count; ++i)
    s.element_leaf[i] = i < fixture_count_ && i < leaf_of_.size() ? leaf_of_[i] : kTelemetryNoLeaf;
  s.fixture_count =
      std::min<uint32_t>(static_cast<uint32_t>(fixture_tick_.size()), kMaxTelemetryFixtures);
  for (uint32_t k = 0; k < s.fixture_count; ++k) {
    s.fixtures[k].f_W = fixture_tick_[k].f_W;
    s.fixtures[k].active = fixture_tick_[k].active;
    s.fixtures[k].chosen = fixture_tick_[k].chosen;
  }
  telemetry_->commit_publish();
}

void TeleopScene::hand_over_from(const TeleopScene& old) noexcept {
  handed_over_ = true;
  handover_f_ = old.last_master_f_;
  handover_cmd_ = old.slave_cmd_;
  last_master_f_ = old.last_master_f_;
  have_last_master_f_ = old.have_last_master_f_;
  // The old scene's last reads: the watchdog and the first behaviour input
  // start from real samples (on_start is not called for a swapped-in scene).
  master_state_ = old.master_state_;
  slave_state_ = old.slave_state_;
  // The error state carries over: a fault is the devices', which both
  // scenes share.
  master_watch_ = old.master_watch_;
  slave_watch_ = old.slave_watch_;
  faulted_ = old.faulted_;
  recovery_ramp_ = old.recovery_ramp_;
  recovered_at_ = old.recovered_at_;
}

uint32_t TeleopScene::evaluate_fixtures(uint32_t mode, vfix_vf_element* buffer,
                                        uint16_t* stamps, bool observe) noexcept {
  const uint32_t which = mode == ModeSet::kNone ? ModeSet::kNoFixtures : modes_->fixtures(mode);
  if (which == ModeSet::kNoFixtures) {
    if (observe) fixtures_->clear_observation();
    return 0;
  }
  const std::span<vfix_vf_element> room(buffer, fixture_capacity_);
  const std::span<uint16_t> leaf_of(stamps, stamps != nullptr ? fixture_capacity_ : 0);
  const render::Composition::NodeId root =
      which == ModeSet::kSceneFixtures ? fixtures_->root() : which;
  if (observe) return fixtures_->evaluate_observed(root, fixture_in_, room, leaf_of);
  return which == ModeSet::kSceneFixtures ? fixtures_->evaluate(fixture_in_, room, leaf_of)
                                          : fixtures_->evaluate_from(which, fixture_in_, room, leaf_of);
}

void TeleopScene::commit_master(const Vec3& f, bool saturated, const vfix_vf_element* elements,
                                uint32_t count, bool exact) noexcept {
  if (saturated) ++stats_.saturated_ticks;
  // A silent master gets zero force: its position is unknown, so is the
  // right force. So does every master while a device is faulted.
  init_command(master_cmd_);
  const bool zero = master_silent_ || faulted_;
  const Vec3 sent = zero ? Vec3::Zero() : f;
  if (!zero) {
    master_cmd_.mode = VFIX_CMD_SERVO_CF;
    store(sent, master_cmd_.f_T_W);
    if (master_takes_ci_) {
      // Both the elements and the force: the device renders the elements
      // at its own rate when it can express them, and streams the force
      // when it cannot (more elements than it renders, a behaviour's extra
      // force, a blend, saturation).
      master_cmd_.mode = VFIX_CMD_SERVO_CI;
      const uint32_t n = elements != nullptr ? std::min(count, VFIX_MAX_CI_ELEMENTS) : 0;
      std::copy_n(elements, n, master_cmd_.ci);
      master_cmd_.ci_count = n;
      master_cmd_.ci_flags =
          exact && !saturated && n == count && elements != nullptr ? VFIX_CI_EXACT : 0u;
    }
  }
  const double fn = sent.norm();
  stats_.master_force_max = std::max(stats_.master_force_max, fn);
  stats_.master_force_sum += fn;
  if (have_last_master_f_)
    stats_.master_force_step_max =
        std::max(stats_.master_force_step_max, (sent - last_master_f_).norm());
  last_master_f_ = sent;
  have_last_master_f_ = true;
}

void TeleopScene::evaluate_fixed(const TickContext& ctx, const render::RenderResult& r) noexcept {
  // After a recovery the force ramps in (elements and force no longer agree
  // meanwhile: a force, not the elements, for servo_ci).
  const double w = recovery_weight(ctx.t);
  commit_master(w * r.f_T_W, r.saturated, elements_.data(), element_count_,
                r.rejected == 0 && w >= 1.0);
  if (slave_ != nullptr) {
    init_command(slave_cmd_);
    if (!master_silent_ && !slave_silent_ && !faulted_) {
      // Position following: the slave goes where the master is (master,
      // slave and model frames registered to W). A silent device's slave
      // holds still rather than chase a stale target.
      vfix_device_command& target = w < 1.0 ? next_cmd_ : slave_cmd_;
      init_command(target);
      target.mode = VFIX_CMD_SERVO_CP;
      std::copy_n(master_state_.p_WT, 3, target.p_des_WT);
      std::copy_n(master_state_.R_WT, 9, target.R_des_WT);
      std::copy_n(master_state_.v_WT_W, 3, target.v_des_WT_W);
      if (w < 1.0) {
        // From holding where it stood at the recovery to following.
        init_command(prev_cmd_);
        scene::blend_slave_command(prev_cmd_, next_cmd_, slave_at_switch_, w, slave_cmd_);
      }
    }
  }
}

Vec3 TeleopScene::run_behavior(uint32_t mode, const vfix_behavior_input& in,
                               vfix_vf_element* buffer, uint32_t fixture_count,
                               vfix_device_command& slave_cmd, uint32_t* flags,
                               Rendered* rendered) noexcept {
  init_command(slave_cmd);
  if (rendered != nullptr) *rendered = Rendered{0, true};
  if (mode == ModeSet::kNone) return Vec3::Zero();  // "no mode": zero force, slave holds
  vfix_behavior_output out{};
  out.struct_size = sizeof(out);
  out.master_elements = buffer;
  out.master_capacity = static_cast<uint32_t>(elements_.size());
  out.master_count = fixture_count;
  out.slave = slave_ != nullptr ? &slave_cmd : nullptr;
  modes_->behavior(mode).evaluate(in, out);
  *flags = out.flags;

  Vec3 extra = as_vec3(out.master_f_W);
  if (!extra.allFinite() || !scene::slave_command_finite(slave_cmd)) {
    // A corrupt output must not push the hand or the tissue: keep the
    // fixtures (already checked by the renderer), no extra force, hold.
    ++stats_.behavior_rejected;
    extra = Vec3::Zero();
    init_command(slave_cmd);
  }
  slave_cmd.struct_size = sizeof(slave_cmd);
  const render::RenderResult r =
      render::render(std::span<const vfix_vf_element>(buffer, out.master_count),
                     as_vec3(master_state_.p_WT), as_vec3(master_state_.v_WT_W),
                     master_max_force_);
  if (rendered != nullptr)
    *rendered = Rendered{out.master_count, r.rejected == 0 && !r.saturated && extra.isZero(0.0)};
  return r.f_T_W + extra;
}

void TeleopScene::evaluate_modes(const TickContext& ctx) noexcept {
  // A switch is performed here, between two ticks' evaluations; one
  // requested during a ramp waits for the ramp's end.
  const uint32_t wanted = modes_->requested();
  if (!ramping_ && wanted != active_ && wanted < modes_->size()) {
    previous_ = active_;
    active_ = wanted;
    ramping_ = true;
    ramp_start_ = ctx.t;
    t_entered_ = ctx.t;
    slave_at_switch_.p_WT = as_vec3(slave_state_.p_WT);
    slave_at_switch_.f_applied_W = -as_vec3(slave_state_.f_T_W);
    if (!slave_at_switch_.p_WT.allFinite()) slave_at_switch_.p_WT.setZero();
    if (!slave_at_switch_.f_applied_W.allFinite()) slave_at_switch_.f_applied_W.setZero();
    modes_->publish_done(active_, false);
  }

  vfix_behavior_input in{};
  in.struct_size = sizeof(in);
  in.t = ctx.t;
  in.dt = ctx.dt;
  in.t_entered = t_entered_;
  in.master = &master_state_;
  in.slave = slave_ != nullptr ? &slave_state_ : nullptr;
  in.flags = (master_silent_ ? VFIX_BEHAVIOR_MASTER_SILENT : 0u) |
             (slave_silent_ ? VFIX_BEHAVIOR_SLAVE_SILENT : 0u) |
             (slave_ == nullptr ? VFIX_BEHAVIOR_NO_SLAVE : 0u);
  if (ramping_ && ctx.t == ramp_start_) {
    modes_->behavior(active_).enter(in);
    modes_->publish_active(active_);
    ++stats_.mode_entries;
  }

  // Each mode's fixtures into its own buffer; the fading mode's are a copy
  // when both render the same ones (taken before the active behaviour may
  // overwrite them in place).
  fixture_count_ = evaluate_fixtures(active_, elements_.data(), leaf_of_.data(), true);
  element_count_ = fixture_count_;
  // The fixtures' own forces, before the behaviour may change the elements
  // in place; the fading mode's, in a ramp, are not the attributed ones.
  attribute_fixtures(elements_.data(), fixture_count_);
  if (fixture_count_ > 0) ++stats_.active_element_ticks;
  uint32_t prev_count = 0;
  if (ramping_ && previous_ != ModeSet::kNone) {
    if (modes_->fixtures(previous_) == modes_->fixtures(active_)) {
      std::copy_n(elements_.data(), fixture_count_, prev_elements_.data());
      prev_count = fixture_count_;
    } else {
      prev_count = evaluate_fixtures(previous_, prev_elements_.data());
    }
  }
  uint32_t flags = 0;
  Rendered rendered;
  const Vec3 f_next =
      run_behavior(active_, in, elements_.data(), fixture_count_, next_cmd_, &flags, &rendered);
  modes_->publish_done(active_, (flags & VFIX_BEHAVIOR_DONE) != 0);

  Vec3 f = f_next;
  vfix_device_command* slave_out = &next_cmd_;
  if (ramping_) {
    const double w = scene::ramp_weight((ctx.t - ramp_start_) / modes_->ramp_time());
    if (w >= 1.0) {
      ramping_ = false;
    } else {
      ++stats_.ramp_ticks;
      vfix_behavior_input fading = in;
      fading.flags |= VFIX_BEHAVIOR_RAMPING_OUT;
      uint32_t prev_flags = 0;
      Vec3 f_prev = Vec3::Zero();
      if (previous_ == ModeSet::kNone && handed_over_) {
        // The scene this one replaced: its last outputs, held.
        f_prev = handover_f_;
        prev_cmd_ = handover_cmd_;
      } else {
        f_prev = run_behavior(previous_, fading, prev_elements_.data(), prev_count, prev_cmd_,
                              &prev_flags);
      }
      f = (1.0 - w) * f_prev + w * f_next;
      scene::blend_slave_command(prev_cmd_, next_cmd_, slave_at_switch_, w, slave_cmd_);
      slave_out = &slave_cmd_;
    }
  }

  // The extra force is added after the renderer's saturation: saturate the
  // sum again, direction kept.
  bool saturated = false;
  const double fn = f.norm();
  if (!(master_max_force_ > 0)) {
    f.setZero();
  } else if (fn > master_max_force_) {
    f *= master_max_force_ / fn;
    saturated = true;
  }
  // A blend of two modes is a force, not one mode's elements.
  commit_master(f, saturated, elements_.data(), rendered.count,
                rendered.exact && slave_out != &slave_cmd_);

  if (slave_ != nullptr) {
    if (slave_out != &slave_cmd_) slave_cmd_ = *slave_out;
    std::copy_n(master_state_.R_WT, 9, slave_cmd_.R_des_WT);
    if (master_silent_ || slave_silent_ || faulted_) init_command(slave_cmd_);
  }
}

void TeleopScene::fail_safe(const TickContext& ctx) noexcept {
  // Whatever evaluate computed came from state an invariant says is wrong:
  // none of it is sent. NONE is "no force" to a master and "hold" to a
  // slave (abi.h), the same commands a silent device gets.
  init_command(master_cmd_);
  init_command(slave_cmd_);
  last_master_f_ = Vec3::Zero();
  if (master_.write(ctx.t, master_cmd_) != VFIX_RW_OK) ++stats_.master_write_errors;
  if (slave_ != nullptr && slave_->write(ctx.t, slave_cmd_) != VFIX_RW_OK)
    ++stats_.slave_write_errors;
}

void TeleopScene::write(const TickContext& ctx) noexcept {
  if (faulted_)
    stats_.fault_force_max = std::max(stats_.fault_force_max, as_vec3(master_cmd_.f_T_W).norm());
  const vfix_rw_status mw = master_.write(ctx.t, master_cmd_);
  if (mw != VFIX_RW_OK && mw != VFIX_RW_FAULT) ++stats_.master_write_errors;
  watch_write(master_, mw, ctx.t, master_watch_);
  if (slave_ != nullptr) {
    const vfix_rw_status sw = slave_->write(ctx.t, slave_cmd_);
    if (sw != VFIX_RW_OK && sw != VFIX_RW_FAULT) ++stats_.slave_write_errors;
    watch_write(*slave_, sw, ctx.t, slave_watch_);
  }
}

}  // namespace vfix
