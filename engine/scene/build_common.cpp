#include "scene/build_common.hpp"

#include "scene/spec_params.hpp"

namespace vfix {

std::string at_origin(const SpecOrigin& origin, const std::string& what) {
  const std::string where = origin.text();
  return where.empty() ? what : where + ": " + what;
}

bool build_failed(BuildError* error, BuildError::Kind kind, std::string message) {
  if (error != nullptr) *error = BuildError{kind, std::move(message)};
  return false;
}

bool build_failed(BuildError* error, BuildError::Kind kind, const SpecOrigin& origin,
                  std::string what) {
  if (error != nullptr) {
    *error = BuildError{kind, at_origin(origin, what), origin, {}};
    error->what = std::move(what);
  }
  return false;
}

const char* kind_name(vfix_kind kind) noexcept {
  switch (kind) {
    case VFIX_KIND_FIXTURE: return "fixture";
    case VFIX_KIND_BEHAVIOR: return "behavior";
    case VFIX_KIND_DEVICE: return "device";
  }
  return "plugin";
}

std::optional<ResolvedPlugin> resolve_plugin(const plugin::Registry& registry, vfix_kind kind,
                                             const PluginSpec& spec, const std::string& who,
                                             BuildError* error) {
  const plugin::PluginEntry* entry = registry.find(kind, spec.plugin);
  if (entry == nullptr) {
    std::string why = std::string("no ") + kind_name(kind) + " plugin named '" + spec.plugin + "'";
    const auto near = registry.suggest(kind, spec.plugin);
    if (!near.empty()) why += " (did you mean '" + near.front() + "'?)";
    build_failed(error, BuildError::Kind::kInvalid, spec.origin, who + ": " + why);
    return std::nullopt;
  }
  ResolvedPlugin r{entry, plugin::ParamSet(*entry->desc)};
  std::string why;
  for (const ParamValue& v : spec.params) {
    if (apply_param(r.params, v, &why)) continue;
    // The value's own origin is the more precise place when it has one.
    const SpecOrigin& where = v.origin.file.empty() ? spec.origin : v.origin;
    build_failed(error, BuildError::Kind::kInvalid, where, who + ": " + why);
    return std::nullopt;
  }
  return r;
}

}  // namespace vfix
