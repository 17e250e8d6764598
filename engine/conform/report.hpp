// The report of a `vfix conform` run: a table (plugin, check, result,
// detail) or JSON.
#pragma once

#include <string>

#include "conform/suite.hpp"
#include "core/json_writer.hpp"

namespace vfix::conform {

std::string format_text(const Report& r);
void write_json(JsonWriter& w, const Report& r);

// The check list with descriptions and levels (`vfix conform --list`).
std::string format_check_list();

}  // namespace vfix::conform
