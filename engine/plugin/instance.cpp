#include "plugin/instance.hpp"

#include "core/check.hpp"
#include "model/model_library.hpp"

#include "plugin/names.hpp"
#include "plugin/text.hpp"

#include <utility>

namespace vfix::plugin {

Instance::Instance(std::shared_ptr<const Library> library, const vfix_plugin_descriptor* desc,
                   const vfix_plugin_factory* factory, uint32_t index, void* instance,
                   ParamSet params)
    : library_(std::move(library)),
      desc_(desc),
      factory_(factory),
      index_(index),
      instance_(instance),
      params_(std::move(params)) {}

void Instance::destroy() noexcept {
  if (instance_ != nullptr) factory_->destroy_plugin(factory_, index_, instance_);
  instance_ = nullptr;
}

std::optional<Instance> Instance::create(const PluginEntry& entry, vfix_kind kind,
                                         const ParamSet& params, const Host& host,
                                         std::string* error) {
  const std::string_view name = entry.desc->name;
  if (entry.kind != kind) {
    set_error(error, cat("'", name, "' is a ", kind_name(entry.kind), " plugin, not a ",
                         kind_name(kind)));
    return std::nullopt;
  }
  if (&params.descriptor() != entry.desc) {
    set_error(error, cat("parameters of '", params.descriptor().name, "' cannot create '", name,
                         "'"));
    return std::nullopt;
  }
  // MODEL and CURVE parameters must name a model of that kind in the scene:
  // said here, with the parameter, rather than by each plugin its own way.
  for (uint32_t i = 0; i < params.size(); ++i) {
    const vfix_param_desc& q = params.schema(i);
    if (q.type != VFIX_PARAM_MODEL && q.type != VFIX_PARAM_CURVE) continue;
    const char* wanted = params.value(i).string != nullptr ? params.value(i).string : "";
    if (wanted[0] == '\0') continue;  // "" binds no model: the plugin decides if it may
    const vfix_model_kind kind_wanted =
        q.type == VFIX_PARAM_MODEL ? VFIX_MODEL_SURFACE : VFIX_MODEL_CURVE;
    const char* what = q.type == VFIX_PARAM_MODEL ? "surface" : "curve";
    const model::Model* m = host.models() != nullptr ? host.models()->find(wanted) : nullptr;
    if (m == nullptr) {
      set_error(error, cat(name, ".", q.name, ": the scene has no ", what, " model named '",
                           wanted, "'"));
      return std::nullopt;
    }
    if (m->model_kind() != kind_wanted) {
      set_error(error, cat(name, ".", q.name, ": model '", wanted, "' is not a ", what));
      return std::nullopt;
    }
  }
  ErrorBuffer why;
  void* instance = entry.factory->create_plugin(entry.factory, entry.index, host.c_host(),
                                                params.data(), why.data(), why.size());
  if (instance == nullptr) {
    set_error(error, cat(kind_name(kind), " '", name, "' could not be created: ", why.reason()));
    return std::nullopt;
  }
  return Instance(entry.library, entry.desc, entry.factory, entry.index, instance, params);
}

Instance::Instance(Instance&& other) noexcept
    : library_(std::move(other.library_)),
      desc_(other.desc_),
      factory_(other.factory_),
      index_(other.index_),
      instance_(std::exchange(other.instance_, nullptr)),
      params_(std::move(other.params_)) {}

Instance& Instance::operator=(Instance&& other) noexcept {
  if (this != &other) {
    destroy();
    library_ = std::move(other.library_);
    desc_ = other.desc_;
    factory_ = other.factory_;
    index_ = other.index_;
    instance_ = std::exchange(other.instance_, nullptr);
    params_ = std::move(other.params_);
  }
  return *this;
}

Instance::~Instance() { destroy(); }

bool Instance::set_param(SetParamFn fn, std::string_view assignment, std::string* error) {
  const std::optional<ParamSet::Assignment> a = params_.split_assignment(assignment, error);
  if (!a) return false;
  ParamSet candidate = params_;
  if (!candidate.assign(a->name, a->value, error)) return false;
  return commit(fn, a->name, std::move(candidate), error);
}

bool Instance::set_param(SetParamFn fn, std::string_view name, double value, std::string* error) {
  ParamSet candidate = params_;
  if (!candidate.set(name, value, error)) return false;
  return commit(fn, name, std::move(candidate), error);
}

bool Instance::commit(SetParamFn fn, std::string_view name, ParamSet candidate,
                      std::string* error) {
  // Both callers assigned `name` to the candidate first, which looked it up.
  const std::optional<uint32_t> found = candidate.index_of(name);
  if (!VFIX_DEMAND(found.has_value(), "parameter '", name, "' of '", desc_->name,
                   "' was assigned but is not in its schema"))
    return set_error(error, cat(desc_->name, ".", name, ": not in the schema"));
  const uint32_t i = *found;
  const std::string who = cat(desc_->name, ".", name);
  if ((candidate.schema(i).flags & VFIX_PARAM_FLAG_RUNTIME) == 0)
    return set_error(error,
                     cat(who, " cannot change while the plugin runs (it is not flagged runtime)"));
  if (fn == nullptr) return set_error(error, cat(who, ": the plugin has no set_param"));
  ErrorBuffer why;
  if (fn(instance_, i, &candidate.data()[i], why.data(), why.size()) != 0)
    return set_error(error, cat(who, ": refused by the plugin: ", why.reason()));
  params_ = std::move(candidate);
  return true;
}

}  // namespace vfix::plugin
