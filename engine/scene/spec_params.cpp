#include "scene/spec_params.hpp"

#include <algorithm>

#include "core/units.hpp"
#include "plugin/names.hpp"
#include "plugin/suggest.hpp"

namespace vfix {

namespace {

const char* type_name(uint32_t type) {
  switch (type) {
    case VFIX_PARAM_REAL: return "a number";
    case VFIX_PARAM_INT: return "an integer";
    case VFIX_PARAM_BOOL: return "true or false";
    case VFIX_PARAM_STRING: return "a string";
    case VFIX_PARAM_VEC3: return "three numbers";
    case VFIX_PARAM_MODEL: return "a surface model";
    case VFIX_PARAM_CURVE: return "a curve model";
  }
  return "a value of an unknown type";
}

}  // namespace

bool apply_param(plugin::ParamSet& set, const ParamValue& v, std::string* error) {
  const std::optional<uint32_t> i = set.index_of(v.name);
  // An unknown name: ParamSet's own message (the name, a did-you-mean).
  if (!i) return set.set_string(v.name, v.text, error);
  const uint32_t want = set.schema(*i).type;
  if (want != v.type) {
    if (error != nullptr)
      *error = std::string(set.descriptor().name) + "." + v.name + ": the spec gives " +
               type_name(v.type) + ", the plugin expects " + type_name(want);
    return false;
  }
  switch (want) {
    case VFIX_PARAM_REAL:
    case VFIX_PARAM_INT: return set.set(v.name, v.number, error);
    case VFIX_PARAM_BOOL: return set.set_bool(v.name, v.number != 0, error);
    case VFIX_PARAM_VEC3: return set.set_vec3(v.name, v.vec, error);
    default: return set.set_string(v.name, v.text, error);
  }
}

bool apply_params(plugin::ParamSet& set, const std::vector<ParamValue>& values,
                  std::string* error) {
  for (const ParamValue& v : values)
    if (!apply_param(set, v, error)) return false;
  return true;
}

ParamValue read_param(const plugin::ParamSet& set, uint32_t index) {
  const vfix_param_desc& q = set.schema(index);
  const vfix_param_value& x = set.value(index);
  ParamValue v;
  v.name = q.name;
  v.type = q.type;
  if (plugin::is_text(q.type)) {
    v.text = x.string != nullptr ? x.string : "";
  } else if (q.type == VFIX_PARAM_VEC3) {
    for (int c = 0; c < 3; ++c) v.vec[static_cast<std::size_t>(c)] = x.vec[c];
  } else {
    v.number = x.number;
  }
  return v;
}

}  // namespace vfix

namespace vfix {

namespace {

// The instances of a spec in instance_params' order, each with what a
// message calls it ("fixture on_surface", "mode follow", "master").
struct Instance {
  std::string name, role, who;
  vfix_kind kind;
  PluginSpec* plugin;
};

std::vector<Instance> instances_of(SceneSpec& spec) {
  std::vector<Instance> out;
  for (std::optional<DeviceSpec>* d : {&spec.master, &spec.slave})
    if (d->has_value())
      out.push_back({(*d)->role, (*d)->role, (*d)->role, VFIX_KIND_DEVICE, &(*d)->plugin});
  for (FixtureSpec& f : spec.fixtures)
    out.push_back({f.name, "fixture", "fixture " + f.name, VFIX_KIND_FIXTURE, &f.plugin});
  for (ModeSpec& m : spec.modes)
    out.push_back({m.name, "behavior", "mode " + m.name, VFIX_KIND_BEHAVIOR, &m.plugin});
  return out;
}

// The instance's values: the schema's defaults with the spec's applied.
std::optional<plugin::ParamSet> values_of(const plugin::Registry& registry, const Instance& in,
                                          std::string* error) {
  const plugin::PluginEntry* entry = registry.find(in.kind, in.plugin->plugin);
  if (entry == nullptr) {
    if (error != nullptr)
      *error = in.who + ": its plugin '" + in.plugin->plugin + "' is not loaded";
    return std::nullopt;
  }
  plugin::ParamSet set(*entry->desc);
  std::string why;
  if (!apply_params(set, in.plugin->params, &why)) {
    if (error != nullptr) *error = in.who + ": " + why;
    return std::nullopt;
  }
  return set;
}

}  // namespace

std::string param_text(const ParamValue& v, std::string_view unit) {
  switch (v.type) {
    case VFIX_PARAM_BOOL: return v.number != 0 ? "true" : "false";
    case VFIX_PARAM_INT:
    case VFIX_PARAM_REAL: return units::format_quantity(v.number, unit);
    case VFIX_PARAM_VEC3: {
      std::string xyz = "(" + units::format_number(v.vec[0]) + ", " +
                        units::format_number(v.vec[1]) + ", " + units::format_number(v.vec[2]) +
                        ")";
      return unit.empty() || unit == "1" ? xyz : xyz + " " + std::string(unit);
    }
    default: return v.text;
  }
}

std::vector<InstanceParams> instance_params(const SceneSpec& spec,
                                            const plugin::Registry& registry) {
  // instances_of points into the spec it is given; a copy keeps `spec` const.
  SceneSpec copy = spec;
  std::vector<InstanceParams> out;
  for (const Instance& in : instances_of(copy)) {
    InstanceParams ip{in.name, in.role, in.plugin->plugin, {}};
    if (const std::optional<plugin::ParamSet> set = values_of(registry, in, nullptr)) {
      for (uint32_t i = 0; i < set->size(); ++i) {
        const vfix_param_desc& q = set->schema(i);
        ShownParam p;
        p.value = read_param(*set, i);
        p.unit = q.unit != nullptr ? q.unit : "";
        p.ranged = plugin::has_range(q.type);
        p.min = q.min;
        p.max = q.max;
        p.doc = q.doc != nullptr ? q.doc : "";
        p.text = param_text(p.value, p.unit);
        if (p.ranged) p.range = plugin::with_unit(plugin::range_text(q), q);
        ip.params.push_back(std::move(p));
      }
    }
    out.push_back(std::move(ip));
  }
  return out;
}

bool change_spec_param(SceneSpec& spec, const plugin::Registry& registry, std::string_view target,
                       std::string_view value_text, std::string* error, std::string* what,
                       bool* changed) {
  auto fail = [&](std::string message) {
    if (error != nullptr) *error = std::move(message);
    return false;
  };
  const std::size_t dot = target.find('.');
  if (dot == std::string_view::npos || dot == 0 || dot + 1 == target.size())
    return fail("expected INSTANCE.PARAMETER (e.g. on_surface.stiffness), got '" +
                std::string(target) + "'");
  const std::string name(target.substr(0, dot));
  const std::string param(target.substr(dot + 1));
  SceneSpec next = spec;
  const std::vector<Instance> all = instances_of(next);
  const Instance* in = nullptr;
  for (const Instance& i : all)
    if (i.name == name) {
      in = &i;
      break;
    }
  if (in == nullptr) {
    for (const CompositionNode& n : spec.nodes)
      if (!n.name.empty() && n.name == name)
        return fail("fixture " + name +
                    " is a composition of fixtures, not a plugin instance: change the "
                    "parameters of the fixtures in it");
    std::vector<std::string_view> names;
    for (const Instance& i : all) names.emplace_back(i.name);
    std::string hint = plugin::did_you_mean(plugin::suggest_names(name, names));
    if (hint.empty()) {
      hint = " (it has ";
      for (std::size_t k = 0; k < all.size(); ++k)
        hint += (k > 0 ? ", " : "") + all[k].who;
      hint += ")";
    }
    return fail("no fixture, mode or device named '" + name + "' in the running scene" + hint);
  }
  std::optional<plugin::ParamSet> set = values_of(registry, *in, error);
  if (!set) return false;
  const std::optional<uint32_t> known = set->index_of(param);
  if (known && (set->schema(*known).type == VFIX_PARAM_MODEL ||
                set->schema(*known).type == VFIX_PARAM_CURVE))
    return fail(in->who + ": " + set->descriptor().name + "." + param +
                " names one of the script's models: change it in the script");
  const ParamValue before_value = known ? read_param(*set, *known) : ParamValue{};
  // The person's words, checked as a script's and `--set`'s are (an
  // unknown name gets ParamSet's did-you-mean).
  std::string why;
  if (!set->assign(param, value_text, &why, plugin::BareNumber::kRefuse))
    return fail(in->who + ": " + why);
  const uint32_t index = *known;
  const vfix_param_desc& q = set->schema(index);
  ParamValue v = read_param(*set, index);
  const std::string unit = q.unit != nullptr ? q.unit : "";
  const bool same = v.number == before_value.number && v.vec == before_value.vec &&
                    v.text == before_value.text;
  if (changed != nullptr) *changed = !same;
  if (what != nullptr)
    *what = in->who + ": " + param + " = " + param_text(v, unit) +
            (same ? " (unchanged)" : " (was " + param_text(before_value, unit) + ")");
  std::vector<ParamValue>& params = in->plugin->params;
  auto it = std::find_if(params.begin(), params.end(),
                         [&](const ParamValue& p) { return p.name == param; });
  if (it != params.end()) *it = std::move(v);
  else params.push_back(std::move(v));
  spec = std::move(next);
  return true;
}

}  // namespace vfix
