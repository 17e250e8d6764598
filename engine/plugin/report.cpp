#include "plugin/report.hpp"

#include "core/units.hpp"
#include "plugin/names.hpp"
#include "plugin/text.hpp"

#include <algorithm>
#include <vector>

namespace vfix::plugin {
namespace {

using units::format_number;

// Display width in terminal columns: UTF-8 code points ("µm" is 2, not 3).
std::size_t width(std::string_view s) {
  std::size_t n = 0;
  for (unsigned char c : s) n += (c & 0xC0) != 0x80 ? 1 : 0;
  return n;
}

// Left-aligned columns separated by two spaces; the last column unpadded.
class Table {
 public:
  void row(std::vector<std::string> cells) { rows_.push_back(std::move(cells)); }

  void render(std::string& out, std::string_view indent) const {
    std::vector<std::size_t> widths;
    for (const auto& r : rows_) {
      widths.resize(std::max(widths.size(), r.size()), 0);
      for (std::size_t c = 0; c < r.size(); ++c) widths[c] = std::max(widths[c], width(r[c]));
    }
    for (const auto& r : rows_) {
      std::string line(indent);
      for (std::size_t c = 0; c < r.size(); ++c) {
        line += r[c];
        if (c + 1 < r.size()) line.append(widths[c] - width(r[c]) + 2, ' ');
      }
      out += line;
      out += '\n';
    }
  }

 private:
  std::vector<std::vector<std::string>> rows_;
};

std::string default_text(const vfix_param_desc& q) {
  switch (q.type) {
    case VFIX_PARAM_BOOL: return q.default_value != 0.0 ? "true" : "false";
    case VFIX_PARAM_STRING:
    case VFIX_PARAM_MODEL:
    case VFIX_PARAM_CURVE: return cat("\"", q.default_string, "\"");
    case VFIX_PARAM_VEC3:
      return cat("(", format_number(q.default_vec[0]), ", ", format_number(q.default_vec[1]), ", ",
                 format_number(q.default_vec[2]), ")");
    default: return format_number(q.default_value);
  }
}


void write_number(JsonWriter& json, uint32_t type, double x) {
  if (type == VFIX_PARAM_INT) {
    json.value(static_cast<int64_t>(x));
  } else {
    json.value(x);
  }
}

void write_param(JsonWriter& json, const vfix_param_desc& q) {
  json.begin_object();
  json.field("name", q.name);
  json.field("type", param_type_name(q.type));
  json.field("unit", q.unit);
  json.key("default");
  switch (q.type) {
    case VFIX_PARAM_BOOL: json.value(q.default_value != 0.0); break;
    case VFIX_PARAM_STRING:
    case VFIX_PARAM_MODEL:
    case VFIX_PARAM_CURVE: json.value(q.default_string); break;
    case VFIX_PARAM_VEC3:
      json.begin_array();
      for (double x : q.default_vec) json.value(x);
      json.end_array();
      break;
    default: write_number(json, q.type, q.default_value); break;
  }
  for (auto [key, bound] : {std::pair{"min", q.min}, {"max", q.max}}) {
    json.key(key);
    if (has_range(q.type)) {
      write_number(json, q.type, bound);
    } else {
      json.null();
    }
  }
  json.field("runtime", (q.flags & VFIX_PARAM_FLAG_RUNTIME) != 0);
  json.field("doc", q.doc);
  json.end_object();
}

// One plugin's block: "KIND NAME VERSION: description" and its parameters.
void append_block(std::string& out, const PluginEntry& e) {
  const vfix_plugin_descriptor& d = *e.desc;
  out += cat(kind_name(e.kind), " ", d.name, " ", d.version, ": ", d.description, "\n");
  // An adapted library works, but says what it lacks (a device's error path).
  if (e.abi.major < 2)
    out += "  (built against ABI 1, loaded through the adapter; rebuild it against this vfix's "
           "SDK for ABI 2)\n";
  if (d.param_count == 0) {
    out += "  (no parameters)\n";
    return;
  }
  Table params;
  params.row({"PARAMETER", "TYPE", "UNIT", "DEFAULT", "RANGE", "DOC"});
  for (uint32_t i = 0; i < d.param_count; ++i) {
    const vfix_param_desc& q = d.params[i];
    std::string doc = q.doc;
    if ((q.flags & VFIX_PARAM_FLAG_RUNTIME) != 0) doc += " [runtime]";
    params.row({q.name, std::string(param_type_name(q.type)), *q.unit != '\0' ? q.unit : "-",
                default_text(q), has_range(q.type) ? range_text(q) : "-", std::move(doc)});
  }
  params.render(out, "  ");
}

}  // namespace

std::string format_plugins_text(const Registry& registry) {
  std::string out;
  const std::vector<const PluginEntry*> entries = registry.entries();
  if (entries.empty()) {
    out += "no plugins loaded\n";
  } else {
    Table summary;
    summary.row({"KIND", "NAME", "VERSION", "FILE"});
    for (const PluginEntry* e : entries)
      summary.row({std::string(kind_name(e->kind)), e->desc->name, e->desc->version, e->file.string()});
    summary.render(out, "");
  }
  for (const PluginEntry* e : entries) {
    out += "\n";
    append_block(out, *e);
  }
  const std::vector<Refusal>& refused = registry.refusals();
  if (!refused.empty()) {
    out += cat("\nrefused (", std::to_string(refused.size()), "):\n");
    for (const Refusal& r : refused) out += cat("  ", r.line(), "\n");
  }
  return out;
}

std::string format_plugins_text(const std::vector<const PluginEntry*>& only) {
  std::string out;
  for (std::size_t i = 0; i < only.size(); ++i) {
    if (i > 0) out += "\n";
    append_block(out, *only[i]);
  }
  return out;
}

void write_plugins_json(JsonWriter& json, const Registry& registry) {
  write_plugins_json(json, registry, registry.entries());
}

void write_plugins_json(JsonWriter& json, const Registry& registry,
                        const std::vector<const PluginEntry*>& only) {
  json.begin_object();
  json.field("abi_version", static_cast<unsigned>(VFIX_ABI_VERSION));
  json.key("plugins").begin_array();
  for (const PluginEntry* e : only) {
    const vfix_plugin_descriptor& d = *e->desc;
    json.begin_object();
    json.field("kind", kind_name(e->kind));
    json.field("name", d.name);
    json.field("version", d.version);
    json.field("description", d.description);
    json.field("file", e->file.string());
    json.key("parameters").begin_array();
    for (uint32_t i = 0; i < d.param_count; ++i) write_param(json, d.params[i]);
    json.end_array();
    json.end_object();
  }
  json.end_array();
  json.key("refusals").begin_array();
  for (const Refusal& r : registry.refusals()) {
    json.begin_object();
    json.field("file", r.file);
    json.field("reason", r.reason);
    json.end_object();
  }
  json.end_array();
  json.end_object();
}

}  // namespace vfix::plugin
