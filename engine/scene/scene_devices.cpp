#include "scene/scene_devices.hpp"

#include <cstdio>

namespace vfix {

namespace {

bool same_value(const ParamValue& a, const ParamValue& b) {
  return a.name == b.name && a.type == b.type && a.number == b.number && a.vec == b.vec &&
         a.text == b.text;
}

// Equal but for where they were written: a comment added above a device
// moves its origin, and that is no reason to restart.
bool same_device(const std::optional<DeviceSpec>& a, const std::optional<DeviceSpec>& b) {
  if (a.has_value() != b.has_value()) return false;
  if (!a) return true;
  if (a->role != b->role || a->plugin.plugin != b->plugin.plugin) return false;
  const auto& pa = a->plugin.params;
  const auto& pb = b->plugin.params;
  if (pa.size() != pb.size()) return false;
  for (std::size_t i = 0; i < pa.size(); ++i)
    if (!same_value(pa[i], pb[i])) return false;
  return true;
}

const SurfaceSpec* find_surface(const SceneSpec& s, const std::string& name) {
  for (const SurfaceSpec& x : s.surfaces)
    if (x.name == name) return &x;
  return nullptr;
}

const CurveSpec* find_curve(const SceneSpec& s, const std::string& name) {
  for (const CurveSpec& x : s.curves)
    if (x.name == name) return &x;
  return nullptr;
}

bool same_surface(const SurfaceSpec* a, const SurfaceSpec* b) {
  if (a == nullptr || b == nullptr) return a == b;
  return a->source.path == b->source.path &&
         a->source.metres_per_unit == b->source.metres_per_unit &&
         a->source.backend == b->source.backend;
}

bool same_curve(const SceneSpec& sa, const CurveSpec* a, const SceneSpec& sb,
                const CurveSpec* b) {
  if (a == nullptr || b == nullptr) return a == b;
  const model::CurveSource& x = a->source;
  const model::CurveSource& y = b->source;
  return x.path == y.path && x.metres_per_unit == y.metres_per_unit && x.fit == y.fit &&
         x.bernstein_order == y.bernstein_order && x.on_surface == y.on_surface &&
         a->plan == b->plan &&
         (x.on_surface.empty() ||
          same_surface(find_surface(sa, x.on_surface), find_surface(sb, y.on_surface)));
}

// The models a device's MODEL/CURVE parameters name, changed between the two.
std::optional<std::string> bound_model_changed(const std::optional<DeviceSpec>& device,
                                               const SceneSpec& running, const SceneSpec& next) {
  if (!device) return std::nullopt;
  for (const ParamValue& v : device->plugin.params) {
    if (v.text.empty()) continue;
    bool same = true;
    if (v.type == VFIX_PARAM_MODEL)
      same = same_surface(find_surface(running, v.text), find_surface(next, v.text));
    if (v.type == VFIX_PARAM_CURVE)
      same = same_curve(running, find_curve(running, v.text), next, find_curve(next, v.text));
    if (!same)
      return "model '" + v.text + "', which the " + device->role + " device binds, changed";
  }
  return std::nullopt;
}

}  // namespace

std::unique_ptr<SceneDevices> SceneDevices::create(const SceneSpec& spec,
                                                   const plugin::Registry& registry,
                                                   std::shared_ptr<SceneModels> models,
                                                   BuildError* error) {
  if (!spec.master) {
    build_failed(error, BuildError::Kind::kInvalid, "the scene has no master device");
    return nullptr;
  }
  std::unique_ptr<SceneDevices> d(new SceneDevices());
  d->models_ = std::move(models);
  d->master_spec_ = spec.master;
  d->slave_spec_ = spec.slave;
  for (const std::optional<DeviceSpec>* s : {&spec.master, &spec.slave}) {
    if (!s->has_value()) continue;
    const DeviceSpec& ds = **s;
    const std::string who = ds.role + " " + ds.plugin.plugin;
    auto resolved = resolve_plugin(registry, VFIX_KIND_DEVICE, ds.plugin, ds.role, error);
    if (!resolved) return nullptr;
    std::string why;
    auto inst = plugin::DeviceInstance::create(*resolved->entry, resolved->params,
                                               d->models_->host, &why);
    if (!inst) {
      build_failed(error, BuildError::Kind::kInvalid, ds.plugin.origin, who + ": " + why);
      return nullptr;
    }
    (s == &spec.master ? d->master_ : d->slave_) = std::move(inst);
    d->plugins_.push_back(BuiltPlugin{ds.role, ds.role, ds.plugin.plugin,
                                      resolved->entry->desc->version, ds.plugin.origin});
  }
  return d;
}

bool SceneDevices::configure(BuildError* error) {
  std::string why;
  for (std::optional<plugin::DeviceInstance>* d : {&master_, &slave_}) {
    if (!d->has_value() || (*d)->state() != plugin::DeviceState::kUnconfigured) continue;
    const DeviceSpec& ds = d == &master_ ? *master_spec_ : *slave_spec_;
    if (!(*d)->configure(&why))
      return build_failed(error, BuildError::Kind::kResource, ds.plugin.origin,
                          ds.role + " " + ds.plugin.plugin + ": " + why);
  }
  return true;
}

std::unique_ptr<SceneDevices> SceneDevices::open(const SceneSpec& spec,
                                                 const plugin::Registry& registry,
                                                 std::shared_ptr<SceneModels> models,
                                                 BuildError* error) {
  std::unique_ptr<SceneDevices> d = create(spec, registry, std::move(models), error);
  if (!d || !d->configure(error)) return nullptr;
  return d;
}

SceneDevices::~SceneDevices() { deactivate(); }

bool SceneDevices::activate(BuildError* error) {
  std::string why;
  if (!master_->activate(&why))
    return build_failed(error, BuildError::Kind::kResource, master_spec_->plugin.origin,
                        "master " + master_spec_->plugin.plugin + ": " + why);
  if (slave_ && !slave_->activate(&why))
    return build_failed(error, BuildError::Kind::kResource, slave_spec_->plugin.origin,
                        "slave " + slave_spec_->plugin.plugin + ": " + why);
  return true;
}

std::optional<std::string> SceneDevices::deactivate() {
  std::optional<std::string> first;
  std::string why;
  for (std::optional<plugin::DeviceInstance>* d : {&master_, &slave_}) {
    if (!d->has_value() || (*d)->state() != plugin::DeviceState::kActive) continue;
    if (!(*d)->deactivate(&why) && !first) first = why;
  }
  return first;
}

std::optional<std::string> restart_reason(const SceneSpec& running, const SceneSpec& next) {
  if (!same_device(running.master, next.master)) return "the master device changed";
  if (!same_device(running.slave, next.slave)) return "the slave device changed";
  if (running.rate_hz != next.rate_hz) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "the rate changed from %g to %g Hz", running.rate_hz,
                  next.rate_hz);
    return std::string(buf);
  }
  if (auto why = bound_model_changed(running.master, running, next)) return why;
  if (auto why = bound_model_changed(running.slave, running, next)) return why;
  return std::nullopt;
}

}  // namespace vfix
