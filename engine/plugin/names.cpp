#include "plugin/names.hpp"

#include "core/units.hpp"
#include "plugin/text.hpp"

namespace vfix::plugin {

std::string_view kind_name(uint32_t kind) {
  switch (kind) {
    case VFIX_KIND_FIXTURE: return "fixture";
    case VFIX_KIND_BEHAVIOR: return "behavior";
    case VFIX_KIND_DEVICE: return "device";
    default: return "unknown";
  }
}

std::string_view param_type_name(uint32_t type) {
  switch (type) {
    case VFIX_PARAM_REAL: return "real";
    case VFIX_PARAM_INT: return "int";
    case VFIX_PARAM_BOOL: return "bool";
    case VFIX_PARAM_STRING: return "string";
    case VFIX_PARAM_VEC3: return "vec3";
    case VFIX_PARAM_MODEL: return "model";
    case VFIX_PARAM_CURVE: return "curve";
    default: return "unknown";
  }
}

std::string_view interface_id(uint32_t kind, uint32_t abi_major) {
  switch (kind) {
    case VFIX_KIND_FIXTURE: return VFIX_FIXTURE_INTERFACE;
    case VFIX_KIND_BEHAVIOR: return VFIX_BEHAVIOR_INTERFACE;
    case VFIX_KIND_DEVICE: return abi_major < 2 ? "vfix.device/1" : VFIX_DEVICE_INTERFACE;
    default: return {};
  }
}

std::size_t interface_size(uint32_t kind, uint32_t abi_major) {
  switch (kind) {
    case VFIX_KIND_FIXTURE: return sizeof(vfix_fixture_api);
    case VFIX_KIND_BEHAVIOR: return sizeof(vfix_behavior_api);
    // ABI 1.0's device table ended at set_param (1.4 added get_link_stats,
    // 2.0 cleanup and on_error).
    case VFIX_KIND_DEVICE:
      return abi_major < 2 ? offsetof(vfix_device_api, get_link_stats) : sizeof(vfix_device_api);
    default: return 0;
  }
}

bool has_range(uint32_t type) {
  return type == VFIX_PARAM_REAL || type == VFIX_PARAM_INT || type == VFIX_PARAM_VEC3;
}

std::string range_text(const vfix_param_desc& q) {
  return cat("[", units::format_number(q.min), ", ", units::format_number(q.max), "]");
}

std::string with_unit(std::string_view text, const vfix_param_desc& q) {
  // The loader reports a null unit (schema.cpp) rather than reading it.
  if (q.unit == nullptr || *q.unit == '\0') return std::string(text);
  return cat(text, " ", q.unit);
}

}  // namespace vfix::plugin
