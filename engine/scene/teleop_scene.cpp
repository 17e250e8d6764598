#include "scene/teleop_scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

#include "plugin/device_instance.hpp"
#include "plugin/fixture_instance.hpp"
#include "render/algorithm1.hpp"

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
  elements_.resize(std::max<uint32_t>(1, options.max_elements));
  const vfix_device_info mi = master_.info();
  master_max_force_ = mi.max_force > 0 ? mi.max_force : 0;
  master_watchdog_ = options.watchdog_s > 0 ? options.watchdog_s : mi.watchdog;
  if (slave_ != nullptr) {
    const vfix_device_info si = slave_->info();
    slave_watchdog_ = options.watchdog_s > 0 ? options.watchdog_s : si.watchdog;
  }
  if (master_watchdog_ <= 0) master_watchdog_ = 0.030;  // the dVRK's PC-FPGA watchdog
  if (slave_watchdog_ <= 0) slave_watchdog_ = 0.030;
  init_state(master_state_);
  init_state(slave_state_);
  init_command(master_cmd_);
  init_command(slave_cmd_);
  stats_.master_p_min_z = std::numeric_limits<double>::infinity();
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
  if (master_.read(ctx.t, master_state_) != VFIX_RW_OK) ++stats_.master_read_errors;
  if (slave_ != nullptr && slave_->read(ctx.t, slave_state_) != VFIX_RW_OK)
    ++stats_.slave_read_errors;

  const bool m_silent = silent(master_state_, ctx.t, master_watchdog_);
  const bool s_silent = slave_ != nullptr && silent(slave_state_, ctx.t, slave_watchdog_);
  if (m_silent && !master_silent_) ++stats_.watchdog_trips;
  if (s_silent && !slave_silent_) ++stats_.watchdog_trips;
  if (m_silent || s_silent) ++stats_.watchdog_ticks;
  master_silent_ = m_silent;
  slave_silent_ = s_silent;
}

void TeleopScene::evaluate(const TickContext& ctx) noexcept {
  ++stats_.ticks;
  const Vec3 p_WT = as_vec3(master_state_.p_WT);
  const Vec3 v_WT_W = as_vec3(master_state_.v_WT_W);

  vfix_fixture_input in{};
  in.struct_size = sizeof(in);
  in.t = ctx.t;
  std::copy_n(master_state_.p_WT, 3, in.p_WT);
  std::copy_n(master_state_.R_WT, 9, in.R_WT);
  std::copy_n(master_state_.v_WT_W, 3, in.v_WT_W);
  std::copy_n(master_state_.w_WT_W, 3, in.w_WT_W);

  element_count_ = fixtures_->evaluate(in, elements_);
  if (element_count_ > 0) ++stats_.active_element_ticks;

  const render::RenderResult r = render::render(
      std::span<const vfix_vf_element>(elements_.data(), element_count_), p_WT, v_WT_W,
      master_max_force_);
  if (r.saturated) ++stats_.saturated_ticks;

  // A silent master gets zero force: its position is unknown, so is the
  // right force. Its slave holds still rather than chase a stale target.
  init_command(master_cmd_);
  if (!master_silent_) {
    master_cmd_.mode = VFIX_CMD_SERVO_CF;
    store(r.f_T_W, master_cmd_.f_T_W);
  }
  const double fn = r.f_T_W.norm();
  stats_.master_force_max = std::max(stats_.master_force_max, master_silent_ ? 0.0 : fn);
  stats_.master_force_sum += master_silent_ ? 0.0 : fn;

  if (slave_ != nullptr) {
    init_command(slave_cmd_);
    if (!master_silent_ && !slave_silent_) {
      // Position following, the foundation's behaviour: the slave goes where
      // the master is (master, slave and model frames registered to W).
      slave_cmd_.mode = VFIX_CMD_SERVO_CP;
      std::copy_n(master_state_.p_WT, 3, slave_cmd_.p_des_WT);
      std::copy_n(master_state_.R_WT, 9, slave_cmd_.R_des_WT);
      std::copy_n(master_state_.v_WT_W, 3, slave_cmd_.v_des_WT_W);
    }
    stats_.slave_force_max = std::max(stats_.slave_force_max, as_vec3(slave_state_.f_T_W).norm());
    stats_.slave_p_final = as_vec3(slave_state_.p_WT);
  }
  stats_.master_p_final = p_WT;
  stats_.master_p_min_z = std::min(stats_.master_p_min_z, p_WT.z());
}

void TeleopScene::write(const TickContext& ctx) noexcept {
  if (master_.write(ctx.t, master_cmd_) != VFIX_RW_OK) ++stats_.master_write_errors;
  if (slave_ != nullptr && slave_->write(ctx.t, slave_cmd_) != VFIX_RW_OK)
    ++stats_.slave_write_errors;
}

}  // namespace vfix
