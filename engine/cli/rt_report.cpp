#include "cli/rt_report.hpp"

#include <algorithm>
#include <cstdint>

namespace vfix::cli {
namespace {

uint64_t less(uint64_t total, uint64_t part) { return total > part ? total - part : 0; }

// "allocated 1000 times, freed 1000 times": the counts that are not zero.
std::string what_it_did(const rt::Counts& c) {
  std::string s;
  auto add = [&](uint64_t n, const char* verb) {
    if (n == 0) return;
    if (!s.empty()) s += ", ";
    s += verb;
    s += ' ';
    s += n == 1 ? std::string("once") : std::to_string(n) + " times";
  };
  add(c.allocations, "allocated");
  add(c.frees, "freed");
  add(c.locks, "locked");
  add(c.throws, "threw");
  return s;
}

}  // namespace

RtAttribution attribute_rt(const RtGuardReport& thread, std::vector<PluginRt> plugins) {
  RtAttribution a;
  a.available = thread.available;
  a.locks_counted = thread.locks_counted;
  a.throws_counted = thread.throws_counted;
  rt::Counts in_plugins;
  for (const PluginRt& p : plugins) in_plugins += p.counts;
  a.engine = {less(thread.allocations, in_plugins.allocations),
              less(thread.frees, in_plugins.frees), less(thread.locks, in_plugins.locks),
              less(thread.throws, in_plugins.throws)};
  a.plugins = std::move(plugins);
  return a;
}

std::string format_rt_text(const RtAttribution& a) {
  if (!a.available) return {};
  std::vector<std::vector<std::string>> rows;
  rows.push_back({"ROLE", "NAME", "PLUGIN", "ALLOCATIONS", "FREES", "LOCKS", "THROWS"});
  auto row = [&](const std::string& role, const std::string& name, const std::string& plugin,
                 const rt::Counts& c) {
    rows.push_back({role, name, plugin, std::to_string(c.allocations), std::to_string(c.frees),
                    a.locks_counted ? std::to_string(c.locks) : "-",
                    a.throws_counted ? std::to_string(c.throws) : "-"});
  };
  for (const PluginRt& p : a.plugins) row(p.role, p.instance, p.plugin, p.counts);
  row("engine", "-", "-", a.engine);
  std::vector<std::size_t> width(rows.front().size(), 0);
  for (const auto& r : rows)
    for (std::size_t k = 0; k < r.size(); ++k) width[k] = std::max(width[k], r[k].size());
  std::string out = "rt guard by plugin (haptic thread, after on_start)\n";
  for (const auto& r : rows) {
    std::string line = " ";
    for (std::size_t k = 0; k < r.size(); ++k) {
      line += ' ';
      line += r[k];
      if (k + 1 < r.size()) line.append(width[k] - r[k].size() + 1, ' ');
    }
    out += line + "\n";
  }
  return out;
}

void write_rt_json(JsonWriter& w, const RtAttribution& a) {
  auto counts = [&](const rt::Counts& c) {
    w.field("allocations", c.allocations).field("frees", c.frees);
    w.field("locks", c.locks).field("throws", c.throws);
  };
  w.begin_object();
  w.field("available", a.available);
  w.field("locks_counted", a.locks_counted);
  w.field("throws_counted", a.throws_counted);
  w.key("plugins").begin_array();
  for (const PluginRt& p : a.plugins) {
    w.begin_object();
    w.field("role", p.role).field("name", p.instance).field("plugin", p.plugin);
    counts(p.counts);
    w.end_object();
  }
  w.end_array();
  w.key("engine").begin_object();
  counts(a.engine);
  w.end_object();
  w.end_object();
}

std::vector<std::string> rt_violation_lines(const RtAttribution& a, bool allowed) {
  std::vector<std::string> lines;
  for (const PluginRt& p : a.plugins) {
    if (!rt::any(p.counts)) continue;
    std::string line = allowed ? "warning: plugin '" : "plugin '";
    line += p.plugin + "' (" + p.role;
    if (p.instance != p.role) line += " " + p.instance;
    line += ") " + what_it_did(p.counts) + " on the haptic thread; ";
    line += allowed ? "allowed by --allow-rt-violations" : "fix it or pass --allow-rt-violations";
    lines.push_back(std::move(line));
  }
  if (rt::any(a.engine))
    lines.push_back("warning: the engine itself (outside every plugin call) " + what_it_did(a.engine) +
                    " on the haptic thread: a vfix bug, please report it");
  return lines;
}

bool plugin_violated(const RtAttribution& a) {
  return std::any_of(a.plugins.begin(), a.plugins.end(),
                     [](const PluginRt& p) { return rt::any(p.counts); });
}

}  // namespace vfix::cli
