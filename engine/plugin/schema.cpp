#include "plugin/schema.hpp"

#include "core/units.hpp"
#include "plugin/names.hpp"
#include "plugin/text.hpp"

#include <cmath>
#include <cstdio>
#include <string_view>

namespace vfix::plugin {
namespace {

using units::format_number;

std::string quoted(const char* s) { return cat("'", s, "'"); }

using Problems = std::vector<std::string>;

void check_identity(const vfix_plugin_descriptor& d, Problems& p) {
  if (d.name == nullptr) {
    p.push_back("name is null");
  } else if (*d.name == '\0') {
    p.push_back("name is empty");
  } else if (!is_snake_case(d.name)) {
    p.push_back(cat("name ", quoted(d.name),
              " is not snake_case (lowercase words joined by '_', starting with a letter)"));
  }
  if (d.version == nullptr) {
    p.push_back("version is null");
  } else if (!is_semver(d.version)) {
    p.push_back(cat("version ", quoted(d.version), " is not a semantic version (MAJOR.MINOR.PATCH)"));
  }
  if (d.description == nullptr) {
    p.push_back("description is null");
  } else if (*d.description == '\0') {
    p.push_back("description is empty");
  }
}

bool has_runtime_param(const vfix_plugin_descriptor& d) {
  if (d.params == nullptr) return false;
  for (uint32_t i = 0; i < d.param_count; ++i)
    if ((d.params[i].flags & VFIX_PARAM_FLAG_RUNTIME) != 0) return true;
  return false;
}

void check_interface(const vfix_plugin_descriptor& d, const void* table, uint32_t abi_major,
                     Problems& p) {
  const std::string_view id = interface_id(d.kind, abi_major);
  if (id.empty()) {
    p.push_back(cat("kind ", std::to_string(d.kind), " is unknown (expected 1 fixture, 2 behavior or 3 device)"));
    return;
  }
  if (table == nullptr) {
    p.push_back(cat("get_interface(\"", id, "\") returned NULL: a ", kind_name(d.kind),
              " must provide it"));
    return;
  }
  // Every table begins with its struct_size, like the descriptor.
  const uint32_t size = *static_cast<const uint32_t*>(table);
  if (size < interface_size(d.kind, abi_major)) {
    p.push_back(cat("interface \"", id, "\" struct_size ", std::to_string(size),
              " is smaller than its first version's ", std::to_string(interface_size(d.kind, abi_major))));
    return;
  }
  auto need = [&](bool present, const char* field) {
    if (!present) p.push_back(cat("interface \"", id, "\": ", field, " is null"));
  };
  if (d.kind == VFIX_KIND_FIXTURE) {
    const auto* api = static_cast<const vfix_fixture_api*>(table);
    need(api->evaluate != nullptr, "evaluate");
    need(api->set_param != nullptr, "set_param");
    need(api->get_info != nullptr, "get_info");
  } else if (d.kind == VFIX_KIND_BEHAVIOR) {
    const auto* api = static_cast<const vfix_behavior_api*>(table);
    need(api->enter != nullptr, "enter");
    need(api->evaluate != nullptr, "evaluate");
    need(api->set_param != nullptr, "set_param");
    need(api->get_info != nullptr, "get_info");
  } else {
    const auto* api = static_cast<const vfix_device_api*>(table);
    need(api->configure != nullptr, "configure");
    need(api->activate != nullptr, "activate");
    need(api->deactivate != nullptr, "deactivate");
    need(api->read != nullptr, "read");
    need(api->write != nullptr, "write");
    need(api->get_info != nullptr, "get_info");
    // ABI: a device's set_param may be NULL only when nothing is runtime.
    if (api->set_param == nullptr && has_runtime_param(d))
      p.push_back(cat("interface \"", id,
                "\": set_param is null but a parameter is flagged VFIX_PARAM_FLAG_RUNTIME"));
    // ABI 2's error path: a device must be able to leave a fault.
    if (abi_major >= 2 && size >= sizeof(vfix_device_api)) {
      need(api->cleanup != nullptr, "cleanup");
      need(api->on_error != nullptr, "on_error");
    }
  }
}

void check_unit(const vfix_param_desc& q, const std::string& who, Problems& p) {
  if (q.unit == nullptr) {
    p.push_back(cat(who, ": unit is null (use \"\" for none)"));
    return;
  }
  if (!has_range(q.type)) {
    if (*q.unit != '\0')
      p.push_back(cat(who, ": a ", param_type_name(q.type), " has no unit, got ", quoted(q.unit)));
    return;
  }
  units::ParseError e;
  const std::optional<units::Unit> u = units::parse(q.unit, e);
  const std::string name = q.name != nullptr ? q.name : "?";
  if (!u && e.unknown_symbol) {
    std::string s = cat("unit ", quoted(q.unit), " of parameter '", name, "' is unknown");
    if (e.symbol != q.unit) s += cat(": ", e.message);
    p.push_back(std::move(s));
  } else if (!u) {
    p.push_back(cat("unit ", quoted(q.unit), " of parameter '", name, "' is malformed: ", e.message));
  } else if (!units::is_coherent_si(*u)) {
    p.push_back(cat("unit ", quoted(q.unit), " of parameter '", name,
              "' is not coherent SI: declare '", units::si_name(u->dim),
              "' and let the host convert"));
  }
}

bool is_integer(double x) { return std::isfinite(x) && std::floor(x) == x; }

void check_values(const vfix_param_desc& q, const std::string& who, Problems& p) {
  if (has_range(q.type)) {
    const bool finite = std::isfinite(q.min) && std::isfinite(q.max);
    if (!std::isfinite(q.min)) p.push_back(cat(who, ": min is not finite"));
    if (!std::isfinite(q.max)) p.push_back(cat(who, ": max is not finite"));
    if (finite && q.min > q.max)
      p.push_back(cat(who, ": min ", format_number(q.min), " is greater than max ",
                format_number(q.max)));
    if (q.type == VFIX_PARAM_INT) {
      for (auto [field, x] : {std::pair{"min", q.min}, {"max", q.max}, {"default", q.default_value}})
        if (std::isfinite(x) && !is_integer(x))
          p.push_back(cat(who, ": ", field, " ", format_number(x), " is not an integer"));
    }
    const bool range_ok = finite && q.min <= q.max;
    auto check_default = [&](double x, const std::string& field) {
      if (!std::isfinite(x)) {
        p.push_back(cat(who, ": ", field, " is not finite"));
      } else if (range_ok && (x < q.min || x > q.max)) {
        p.push_back(cat(who, ": ", field, " ", with_unit(format_number(x), q), " is outside ",
                        with_unit(range_text(q), q)));
      }
    };
    if (q.type == VFIX_PARAM_VEC3) {
      for (int c = 0; c < 3; ++c) check_default(q.default_vec[c], cat("default[", std::to_string(c), "]"));
    } else {
      check_default(q.default_value, "default");
    }
  } else if (q.type == VFIX_PARAM_BOOL) {
    if (q.default_value != 0.0 && q.default_value != 1.0)
      p.push_back(cat(who, ": default ", format_number(q.default_value),
                " of a bool is neither 0 nor 1"));
  } else if (q.type == VFIX_PARAM_STRING) {
    if (q.default_string == nullptr) p.push_back(cat(who, ": default_string is null"));
  }
}

void check_param(const vfix_plugin_descriptor& d, uint32_t i, Problems& p) {
  const vfix_param_desc& q = d.params[i];
  std::string who = cat("parameter #", std::to_string(i));
  if (q.name == nullptr) {
    p.push_back(cat(who, ": name is null"));
  } else if (*q.name == '\0') {
    p.push_back(cat(who, ": name is empty"));
  } else {
    who = cat("parameter ", quoted(q.name));
    if (!is_snake_case(q.name)) p.push_back(cat(who, ": name is not snake_case"));
    for (uint32_t j = 0; j < i; ++j) {
      if (d.params[j].name != nullptr && std::string_view(d.params[j].name) == q.name) {
        p.push_back(cat(who, " is declared twice (#", std::to_string(j), " and #", std::to_string(i),
                  ")"));
        break;
      }
    }
  }
  if (q.type == VFIX_PARAM_MODEL || q.type == VFIX_PARAM_CURVE) {
    // The scene binds these once, before create: never runtime.
    if (q.flags != 0)
      p.push_back(cat(who, ": a ", param_type_name(q.type), " parameter takes no flags"));
    // "" is a default too: the plugin binds no model unless the scene names one.
    if (q.default_string == nullptr)
      p.push_back(cat(who, ": a ", param_type_name(q.type),
                      " parameter needs default_string (a model name, or \"\" for none)"));
    if (q.doc == nullptr || q.doc[0] == '\0') p.push_back(cat(who, ": has no doc sentence"));
    return;
  }
  if (q.type < VFIX_PARAM_REAL || q.type > VFIX_PARAM_VEC3) {
    p.push_back(cat(who, ": type ", std::to_string(q.type),
              " is unknown (expected real, int, bool, string, vec3, model or curve)"));
    return;
  }
  if ((q.flags & ~VFIX_PARAM_FLAG_RUNTIME) != 0) {
    char hex[16];
    std::snprintf(hex, sizeof hex, "0x%x", static_cast<unsigned>(q.flags));
    p.push_back(cat(who, ": flags ", hex, " has unknown bits"));
  }
  check_unit(q, who, p);
  check_values(q, who, p);
  if (q.doc == nullptr) {
    p.push_back(cat(who, ": doc is null"));
  } else if (*q.doc == '\0') {
    p.push_back(cat(who, ": doc is empty"));
  }
}

}  // namespace

std::vector<std::string> validate_descriptor(const vfix_plugin_descriptor& d, const void* api,
                                             uint32_t abi_major) {
  if (d.struct_size < sizeof(vfix_plugin_descriptor))
    return {cat("descriptor struct_size ", std::to_string(d.struct_size), " is smaller than ABI ",
                std::to_string(VFIX_ABI_VERSION_MAJOR), "'s ",
                std::to_string(sizeof(vfix_plugin_descriptor)))};
  Problems p;
  check_identity(d, p);
  check_interface(d, api, abi_major, p);
  if (d.param_count > 0 && d.params == nullptr) {
    p.push_back(cat("params is null but param_count is ", std::to_string(d.param_count)));
  } else {
    for (uint32_t i = 0; i < d.param_count; ++i) check_param(d, i, p);
  }
  return p;
}

}  // namespace vfix::plugin
