#include "scene/spec_params.hpp"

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
