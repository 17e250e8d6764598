#include "conform/subject.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "conform/rng.hpp"
#include "plugin/instance.hpp"

namespace vfix::conform {

std::unique_ptr<Subject> Subject::load(const std::filesystem::path& file, const Reference& ref,
                                       std::string* error, uint32_t which) {
  std::unique_ptr<Subject> s(new Subject());
  s->ref_ = &ref;
  s->host_.set_models(&ref.models);
  const bool whole = s->registry_.load_file(file);
  auto entries = s->registry_.entries();
  if (!whole && entries.empty()) {
    if (error != nullptr)
      *error = s->registry_.refusals().empty() ? "refused" : s->registry_.refusals().back().reason;
    return nullptr;
  }
  // A library of several with some refused: the others are subjects still,
  // and descriptor-valid reports the refusals.
  for (const plugin::Refusal& r : s->registry_.refusals())
    s->refused_ += (s->refused_.empty() ? "" : "; ") + r.reason;
  if (entries.empty()) {
    if (error != nullptr) *error = "loaded, but nothing was registered";
    return nullptr;
  }
  // In the factory's order: plugin `which` of a library of several.
  std::sort(entries.begin(), entries.end(),
            [](const plugin::PluginEntry* a, const plugin::PluginEntry* b) {
              return a->index < b->index;
            });
  if (which >= entries.size()) {
    if (error != nullptr)
      *error = "the library registers " + std::to_string(entries.size()) + " plugins, no #" +
               std::to_string(which);
    return nullptr;
  }
  s->entry_ = entries[which];
  s->count_ = static_cast<uint32_t>(entries.size());
  return s;
}

plugin::ParamSet Subject::defaults() const {
  plugin::ParamSet p(desc());
  for (uint32_t i = 0; i < p.size(); ++i) {
    const uint32_t type = p.schema(i).type;
    if (type == VFIX_PARAM_MODEL) p.set_string(p.schema(i).name, kSurfaceName, nullptr);
    if (type == VFIX_PARAM_CURVE) p.set_string(p.schema(i).name, kCurveName, nullptr);
  }
  return p;
}

namespace {

double draw(const vfix_param_desc& q, Rng& rng) {
  switch (q.type) {
    case VFIX_PARAM_BOOL: return static_cast<double>(rng.below(2));
    case VFIX_PARAM_INT: {
      const double span = q.max - q.min;
      if (!(span >= 1)) return q.min;
      const uint64_t n = span > 1e15 ? (1ull << 50) : static_cast<uint64_t>(span) + 1;
      return q.min + static_cast<double>(rng.below(n));
    }
    default: return std::clamp(rng.uniform(q.min, q.max), q.min, q.max);
  }
}

}  // namespace

plugin::ParamSet Subject::random_params(Rng& rng) const {
  plugin::ParamSet p = defaults();
  for (uint32_t i = 0; i < p.size(); ++i) {
    const vfix_param_desc& q = p.schema(i);
    if (q.type == VFIX_PARAM_VEC3) {
      p.set_vec3(q.name, {draw(q, rng), draw(q, rng), draw(q, rng)}, nullptr);
    } else if (q.type == VFIX_PARAM_REAL || q.type == VFIX_PARAM_INT || q.type == VFIX_PARAM_BOOL) {
      p.set(q.name, draw(q, rng), nullptr);
    }
  }
  return p;
}

plugin::ParamSet Subject::extreme_params(bool low) const {
  plugin::ParamSet p = defaults();
  for (uint32_t i = 0; i < p.size(); ++i) {
    const vfix_param_desc& q = p.schema(i);
    const double x = low ? q.min : q.max;
    if (q.type == VFIX_PARAM_VEC3) {
      p.set_vec3(q.name, {x, x, x}, nullptr);
    } else if (q.type == VFIX_PARAM_REAL || q.type == VFIX_PARAM_INT || q.type == VFIX_PARAM_BOOL) {
      p.set(q.name, x, nullptr);
    }
  }
  return p;
}

std::string Subject::describe(const plugin::ParamSet& p) {
  std::string out;
  for (uint32_t i = 0; i < p.size(); ++i) {
    const vfix_param_desc& q = p.schema(i);
    const vfix_param_value& v = p.value(i);
    char buf[160];
    if (q.type == VFIX_PARAM_VEC3)
      std::snprintf(buf, sizeof buf, "%s=(%.17g, %.17g, %.17g)", q.name, v.vec[0], v.vec[1], v.vec[2]);
    else if (plugin::is_text(q.type))
      std::snprintf(buf, sizeof buf, "%s=\"%s\"", q.name, v.string != nullptr ? v.string : "");
    else
      std::snprintf(buf, sizeof buf, "%s=%.17g", q.name, v.number);
    if (!out.empty()) out += ", ";
    out += buf;
  }
  return out.empty() ? std::string("(no parameters)") : out;
}

std::unique_ptr<Instance> Instance::create(const Subject& s, const plugin::ParamSet& params,
                                           std::string* error) {
  plugin::ErrorBuffer why;
  const plugin::PluginEntry& e = s.entry();
  void* p = e.factory->create_plugin(e.factory, e.index, s.host().c_host(), params.data(),
                                     why.data(), why.size());
  if (p == nullptr) {
    if (error != nullptr) *error = why.reason();
    return nullptr;
  }
  std::unique_ptr<Instance> out(new Instance());
  out->factory_ = e.factory;
  out->index_ = e.index;
  out->instance_ = p;
  if (s.entry().kind == VFIX_KIND_FIXTURE)
    out->fixture_ = static_cast<const vfix_fixture_api*>(s.entry().api);
  else if (s.entry().kind == VFIX_KIND_DEVICE)
    out->device_ = static_cast<const vfix_device_api*>(s.entry().api);
  else if (s.entry().kind == VFIX_KIND_BEHAVIOR)
    out->behavior_ = static_cast<const vfix_behavior_api*>(s.entry().api);
  return out;
}

Instance::~Instance() {
  if (instance_ != nullptr) factory_->destroy_plugin(factory_, index_, instance_);
}

vfix_fixture_info Instance::info() const {
  vfix_fixture_info i{};
  i.struct_size = sizeof i;
  if (fixture_ != nullptr) fixture_->get_info(instance_, &i);
  return i;
}

vfix_behavior_info Instance::behavior_info() const {
  vfix_behavior_info i{};
  i.struct_size = sizeof i;
  if (behavior_ != nullptr) behavior_->get_info(instance_, &i);
  return i;
}

namespace {

using SetParamFn = int32_t (*)(void*, uint32_t, const vfix_param_value*, char*, size_t);

}  // namespace

bool Instance::has_set_param() const noexcept {
  return (fixture_ != nullptr && fixture_->set_param != nullptr) ||
         (device_ != nullptr && device_->set_param != nullptr) ||
         (behavior_ != nullptr && behavior_->set_param != nullptr);
}

int32_t Instance::set_param(uint32_t index, const vfix_param_value& v, std::string* error) const {
  plugin::ErrorBuffer why;
  SetParamFn fn = nullptr;
  if (fixture_ != nullptr) fn = fixture_->set_param;
  if (device_ != nullptr) fn = device_->set_param;
  if (behavior_ != nullptr) fn = behavior_->set_param;
  if (fn == nullptr) {
    if (error != nullptr) *error = "no set_param";
    return -1;
  }
  const int32_t rc = fn(instance_, index, &v, why.data(), why.size());
  if (error != nullptr) {
    why.data()[why.size() - 1] = '\0';
    *error = why.data();
  }
  return rc;
}

vfix_fixture_input make_input(double t, const Vec3& p, const Vec3& v) {
  vfix_fixture_input in{};
  in.struct_size = sizeof in;
  in.t = t;
  for (int i = 0; i < 3; ++i) {
    in.p_WT[i] = p[i];
    in.v_WT_W[i] = v[i];
  }
  in.R_WT[0] = in.R_WT[4] = in.R_WT[8] = 1.0;
  return in;
}

uint32_t element_capacity(const vfix_fixture_info& info) {
  return std::clamp<uint32_t>(info.max_elements + 1, 64u, 1024u);
}

}  // namespace vfix::conform
