// The vocabulary of the plugin ABI as text: kind and type names, interface
// ids.
#pragma once

#include <vfix/abi.h>

// The naming rules themselves (is_snake_case, is_semver) are core's: models
// are named by them too, and the model room sits below this one.
#include "core/names.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace vfix::plugin {

// "fixture", "behavior", "device"; "unknown" for anything else.
std::string_view kind_name(uint32_t kind);

// "real", "int", "bool", "string", "vec3", "model", "curve"; "unknown" otherwise.
std::string_view param_type_name(uint32_t type);

// The interface a plugin of `kind` built against ABI `abi_major` must
// provide ("vfix.fixture/1", "vfix.device/2"; an ABI 1 device
// "vfix.device/1"), or an empty view when this vfix hosts no such kind.
std::string_view interface_id(uint32_t kind, uint32_t abi_major = VFIX_ABI_VERSION_MAJOR);

// The smallest table behind interface_id(kind, abi_major) this vfix reads
// (the first version of it); 0 when there is none.
std::size_t interface_size(uint32_t kind, uint32_t abi_major = VFIX_ABI_VERSION_MAJOR);

// REAL, INT and VEC3 parameters carry a [min, max] range and may carry a unit.
bool has_range(uint32_t type);

// "[0, 5000]", without the unit.
std::string range_text(const vfix_param_desc& q);
// "9000 N/m", "[0, 5000] N/m": `text` followed by q's unit, if it has one.
std::string with_unit(std::string_view text, const vfix_param_desc& q);

}  // namespace vfix::plugin
