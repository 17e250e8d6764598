#include "cli/live_warnings.hpp"

namespace vfix::cli {

bool LiveWarnings::starts(const std::string& key, uint64_t value, double now) {
  Episode& e = episodes_[key];
  if (value <= e.last) return false;
  e.last = value;
  const bool fresh = !e.seen || now - e.last_rise > o_.quiet_s;
  e.seen = true;
  e.last_rise = now;
  return fresh;
}

std::vector<std::string> LiveWarnings::poll(double now, const LiveReadings& r, bool ended) {
  std::vector<std::string> out;
  // The loop's lateness: the report's "deadline misses: N".
  if (!o_.free_run && starts("misses", r.misses, now))
    out.push_back("deadline misses: " + std::to_string(r.misses) +
                  " so far (the haptic loop was late; the report at the end has its timings)");
  // A plugin that allocates, locks or throws on the haptic thread: the
  // line the run ends with, for that plugin alone.
  for (const PluginRt& p : r.rt) {
    const rt::Counts& c = p.counts;
    const std::string key = "rt|" + p.role + "|" + p.instance + "|" + p.plugin;
    if (!starts(key, c.allocations + c.frees + c.locks + c.throws, now)) continue;
    RtAttribution one;
    one.plugins.push_back(p);
    for (const std::string& line : rt_violation_lines(one, o_.allow_rt_violations))
      out.push_back(line);
  }
  // A device's link: its watchdog tripping (the engine fell silent to it),
  // datagrams rejected; the report's links lines' words.
  for (const DeviceLink& l : r.links) {
    const std::string who = "link " + l.role + " (" + l.plugin + "): ";
    if (starts("trips|" + l.role, l.stats.silent_trips, now))
      out.push_back(who + std::to_string(l.stats.silent_trips) +
                    " silent trips (the device's watchdog found the link silent), " +
                    std::to_string(l.stats.fallbacks) + " fallbacks");
    if (starts("rejects|" + l.role, link_rejects(l.stats), now))
      out.push_back(who + link_rejects_text(l.stats));
  }
  // A priority child starving the ones after it: the report's lines, once
  // the priority has been evaluated for priority_after_s of ticks (the
  // first ticks of a run prove nothing), or at the end.
  const double min_ticks = o_.priority_after_s * o_.rate_hz;
  for (const FixtureActivity::Priority& p : r.priorities.priorities) {
    if (!ended && static_cast<double>(p.evaluations) < min_ticks) continue;
    FixtureActivity one;
    one.priorities.push_back(p);
    std::vector<std::string> keys;
    const std::vector<std::string> lines = fixture_warnings(one, &keys);
    for (std::size_t i = 0; i < lines.size() && i < keys.size(); ++i)
      if (said_.insert(keys[i]).second) out.push_back(lines[i]);
  }
  return out;
}

}  // namespace vfix::cli
