#include "rig.hpp"

#include "model/model.hpp"
#include "model/model_api.hpp"

#include <utility>

namespace vfix::behtest {

Rig::Rig() {
  std::string error;
  model::SurfaceSource a_priori;
  a_priori.path = std::string(VFIX_ASSETS_DIR) + "/phantom.stl";
  EXPECT_NE(models.load_surface("surface", a_priori, &error), nullptr) << error;
  model::SurfaceSource truth;
  truth.path = std::string(VFIX_ASSETS_DIR) + "/phantom-deformed.ply";
  EXPECT_NE(models.load_surface("tissue", truth, &error), nullptr) << error;
  host.set_models(&models);
  registry.scan_directory(VFIX_BUILD_PLUGIN_DIR);
}

plugin::ParamSet Rig::params_for(vfix_kind kind, const std::string& name,
                                 const std::vector<std::string>& sets) {
  const plugin::PluginEntry* e = registry.find(kind, name);
  if (e == nullptr) {
    ADD_FAILURE() << name << " is not among the built plugins in " << VFIX_BUILD_PLUGIN_DIR;
    throw std::runtime_error("missing plugin " + name);
  }
  plugin::ParamSet ps(*e->desc);
  for (const auto& s : sets) {
    std::string why;
    EXPECT_TRUE(ps.parse_assignment(s, &why)) << name << ": " << why;
  }
  return ps;
}

void Rig::master(std::vector<std::string> sets) {
  std::string why;
  plugin::ParamSet ps = params_for(VFIX_KIND_DEVICE, "sim_master", sets);
  master_ = plugin::DeviceInstance::create(*registry.find(VFIX_KIND_DEVICE, "sim_master"), ps,
                                           host, &why);
  ASSERT_TRUE(master_) << why;
}

void Rig::slave(std::vector<std::string> sets) {
  std::string why;
  plugin::ParamSet ps = params_for(VFIX_KIND_DEVICE, "sim_slave", sets);
  slave_ = plugin::DeviceInstance::create(*registry.find(VFIX_KIND_DEVICE, "sim_slave"), ps,
                                          host, &why);
  ASSERT_TRUE(slave_) << why;
}

void Rig::fixture(const std::string& name, std::vector<std::string> sets) {
  std::string why;
  plugin::ParamSet ps = params_for(VFIX_KIND_FIXTURE, name, sets);
  auto f = plugin::FixtureInstance::create(*registry.find(VFIX_KIND_FIXTURE, name), ps, host, &why);
  ASSERT_TRUE(f) << why;
  fixtures_.push_back(std::move(*f));
}

void Rig::behavior(const std::string& name, std::vector<std::string> sets) {
  std::string why;
  plugin::ParamSet ps = params_for(VFIX_KIND_BEHAVIOR, name, sets);
  auto b =
      plugin::BehaviorInstance::create(*registry.find(VFIX_KIND_BEHAVIOR, name), ps, host, &why);
  ASSERT_TRUE(b) << why;
  behaviors_.push_back(std::move(*b));
  pending_modes_.push_back(&behaviors_.back());
}

void Rig::start(double ramp_s, double rate_hz) {
  std::string why;
  ASSERT_TRUE(master_ && slave_) << "master() and slave() first";
  ASSERT_TRUE(master_->configure(&why) && master_->activate(&why)) << why;
  ASSERT_TRUE(slave_->configure(&why) && slave_->activate(&why)) << why;
  std::vector<render::Composition::NodeId> leaves;
  for (auto& f : fixtures_) {
    leaves.push_back(composition_.leaf(
        render::ElementSource{&f,
                              [](void* self, const vfix_fixture_input& in, vfix_vf_element* out,
                                 uint32_t capacity) noexcept {
                                return static_cast<plugin::FixtureInstance*>(self)->evaluate(
                                    in, out, capacity);
                              }},
        std::string(f.name())));
  }
  composition_.priority(std::move(leaves));
  SceneOptions options;
  options.max_elements = 8 * static_cast<uint32_t>(std::max<std::size_t>(1, fixtures_.size()));
  scene_ = std::make_unique<TeleopScene>(*master_, &*slave_, composition_, options);
  modes_ = std::make_unique<ModeSet>(ramp_s);
  for (auto* b : pending_modes_) ASSERT_TRUE(modes_->add(std::string(b->name()), *b, &why)) << why;
  if (modes_->size() > 0) scene_->set_modes(modes_.get());
  dt_ = 1.0 / rate_hz;
  scene_->on_start();
}

void Rig::run(double seconds, const std::function<void(const Sample&)>& each) {
  const uint64_t n = static_cast<uint64_t>(seconds / dt_ + 0.5);
  for (uint64_t k = 0; k < n; ++k) {
    TickContext ctx;
    ctx.index = index_;
    ctx.t = static_cast<double>(index_) * dt_;
    ctx.dt = dt_;
    scene_->read(ctx);
    scene_->evaluate(ctx);
    scene_->write(ctx);
    t_ = ctx.t;
    ++index_;
    if (!each) continue;
    Sample s;
    s.t = ctx.t;
    s.p_master = as_vec3(scene_->master_state().p_WT);
    s.p_slave = as_vec3(scene_->slave_state().p_WT);
    s.f_master_cmd = as_vec3(scene_->master_command().f_T_W);
    s.f_slave_meas = as_vec3(scene_->slave_state().f_T_W);
    s.slave_mode = scene_->slave_command().mode;
    s.f_des = scene_->slave_command().f_des;
    s.active_mode = modes_->active();
    each(s);
  }
}

TruthPoint tissue_at(const Rig& rig, const Vec3& p) {
  vfix_surface_point sp{};
  sp.struct_size = sizeof sp;
  const double q[3] = {p.x(), p.y(), p.z()};
  TruthPoint t;
  if (model::model_api()->closest_surface(rig.models.find("tissue"), q, nullptr, &sp) != 0)
    return t;
  t.n = as_vec3(sp.n_W);
  t.p = as_vec3(sp.p_W);
  t.signed_distance = sp.signed_distance;
  return t;
}

}  // namespace vfix::behtest
