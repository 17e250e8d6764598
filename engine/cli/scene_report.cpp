#include "cli/scene_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace vfix::cli {

namespace {

double mean_force(const SceneStats& s) {
  return s.ticks > 0 ? s.master_force_sum / static_cast<double>(s.ticks) : 0.0;
}

void write_vec(JsonWriter& w, const Vec3& v) {
  w.begin_array();
  for (int i = 0; i < 3; ++i) w.value(v[i]);
  w.end_array();
}

}  // namespace

std::string format_scene_text(const TeleopScene& scene, const std::vector<RunPlugin>& plugins,
                              const ModeSet* modes) {
  const FixtureActivity a = fixture_activity(scene);
  return format_scene_text(scene.stats(), scene.master_force_limit(), plugins, modes, &a);
}

void write_scene_json(JsonWriter& w, const TeleopScene& scene,
                      const std::vector<RunPlugin>& plugins, const ModeSet* modes) {
  const FixtureActivity a = fixture_activity(scene);
  write_scene_json(w, scene.stats(), scene.master_force_limit(), plugins, modes, &a);
}

std::string format_fixture_text(const FixtureActivity& a) {
  std::string out;
  char buf[512];
  if (!a.fixtures.empty())
    out += "  fixtures         engaged = returned an element; force over its engaged ticks\n";
  std::size_t width = 12;
  for (const auto& f : a.fixtures) width = std::max(width, f.name.size());
  for (const auto& f : a.fixtures) {
    const FixtureStats& s = f.stats;
    const double mean =
        s.active_ticks > 0 ? s.force_sum / static_cast<double>(s.active_ticks) : 0.0;
    std::snprintf(buf, sizeof buf,
                  "    %-*s engaged %llu of %llu ticks (%s), rendered %llu, force mean %.3f N, "
                  "max %.3f N",
                  static_cast<int>(width), f.name.c_str(),
                  static_cast<unsigned long long>(s.active_ticks),
                  static_cast<unsigned long long>(a.ticks),
                  percent_text(s.active_ticks, a.ticks).c_str(),
                  static_cast<unsigned long long>(s.chosen_ticks), mean, s.force_max);
    out += buf;
    if (s.inert_ticks > 0)
      out += ", inert " + std::to_string(s.inert_ticks) + " ticks";
    out += "\n";
  }
  for (const auto& p : a.priorities) {
    out += "  " + p.text + "\n                   chose ";
    uint64_t any = 0;
    for (std::size_t c = 0; c < p.children.size(); ++c) {
      if (c > 0) out += ", ";
      out += p.children[c] + " " + percent_text(p.chosen[c], p.evaluations);
      any += p.chosen[c];
    }
    out += ", none " + percent_text(p.evaluations - std::min(any, p.evaluations), p.evaluations) +
           " of " + std::to_string(p.evaluations) + " ticks\n";
  }
  for (const std::string& line : fixture_warnings(a)) out += "  warning: " + line + "\n";
  return out;
}

void write_fixture_json(JsonWriter& w, const FixtureActivity& a) {
  w.key("fixtures").begin_array();
  for (const auto& f : a.fixtures) {
    const FixtureStats& s = f.stats;
    w.begin_object().field("name", f.name);
    w.field("engaged_ticks", s.active_ticks).field("rendered_ticks", s.chosen_ticks);
    w.field("inert_ticks", s.inert_ticks);
    // Over the engaged ticks (the fixture returned an element).
    w.field("force_mean_N",
            s.active_ticks > 0 ? s.force_sum / static_cast<double>(s.active_ticks) : 0.0);
    w.field("force_max_N", s.force_max);
    w.end_object();
  }
  w.end_array();
  w.key("priorities").begin_array();
  for (const auto& p : a.priorities) {
    w.begin_object().field("text", p.text).field("evaluated_ticks", p.evaluations);
    w.key("children").begin_array();
    for (std::size_t c = 0; c < p.children.size(); ++c) {
      w.begin_object().field("name", p.children[c]).field("chosen_ticks", p.chosen[c]);
      w.field("chosen_inert_ticks", p.chosen_inert[c]);
      w.end_object();
    }
    w.end_array();
    w.end_object();
  }
  w.end_array();
  w.key("warnings").begin_array();
  for (const std::string& line : fixture_warnings(a)) w.value(line);
  w.end_array();
}

void accumulate(SceneStats& total, const SceneStats& next) {
  total.ticks += next.ticks;
  total.active_element_ticks += next.active_element_ticks;
  total.saturated_ticks += next.saturated_ticks;
  total.watchdog_trips += next.watchdog_trips;
  total.watchdog_ticks += next.watchdog_ticks;
  total.master_read_errors += next.master_read_errors;
  total.master_write_errors += next.master_write_errors;
  total.slave_read_errors += next.slave_read_errors;
  total.slave_write_errors += next.slave_write_errors;
  total.master_faults += next.master_faults;
  total.slave_faults += next.slave_faults;
  total.fault_ticks += next.fault_ticks;
  total.recoveries += next.recoveries;
  total.recovery_ramp_ticks += next.recovery_ramp_ticks;
  total.fault_force_max = std::max(total.fault_force_max, next.fault_force_max);
  total.master_force_max = std::max(total.master_force_max, next.master_force_max);
  total.master_force_sum += next.master_force_sum;
  total.slave_force_max = std::max(total.slave_force_max, next.slave_force_max);
  if (next.ticks > 0) {
    total.master_p_final = next.master_p_final;
    total.slave_p_final = next.slave_p_final;
  }
  total.master_p_min_z = std::min(total.master_p_min_z, next.master_p_min_z);
  total.mode_entries += next.mode_entries;
  total.ramp_ticks += next.ramp_ticks;
  total.behavior_rejected += next.behavior_rejected;
  total.master_force_step_max = std::max(total.master_force_step_max, next.master_force_step_max);
}

std::string format_scene_text(const SceneStats& s, double force_limit_N,
                              const std::vector<RunPlugin>& plugins, const ModeSet* modes,
                              const FixtureActivity* activity) {
  std::string out = "scene\n";
  char buf[256];
  for (const auto& p : plugins) {
    std::snprintf(buf, sizeof buf, "  %-8s %s %s", p.role.c_str(), p.name.c_str(),
                  p.version.c_str());
    out += buf;
    out += p.instance.empty() ? "\n" : " (" + p.instance + ")\n";
  }
  std::snprintf(buf, sizeof buf,
                "  master force     max %.3f N, mean %.3f N, limit %.3f N, saturated %llu ticks\n",
                s.master_force_max, mean_force(s), force_limit_N,
                static_cast<unsigned long long>(s.saturated_ticks));
  out += buf;
  std::snprintf(buf, sizeof buf, "  fixture active   %llu of %llu ticks\n",
                static_cast<unsigned long long>(s.active_element_ticks),
                static_cast<unsigned long long>(s.ticks));
  out += buf;
  std::snprintf(buf, sizeof buf, "  slave force      max %.3f N (measured)\n", s.slave_force_max);
  out += buf;
  std::snprintf(buf, sizeof buf,
                "  watchdog         %llu trips, %llu silent ticks (zero force sent)\n",
                static_cast<unsigned long long>(s.watchdog_trips),
                static_cast<unsigned long long>(s.watchdog_ticks));
  out += buf;
  std::snprintf(buf, sizeof buf,
                "  device errors    master read %llu write %llu, slave read %llu write %llu\n",
                static_cast<unsigned long long>(s.master_read_errors),
                static_cast<unsigned long long>(s.master_write_errors),
                static_cast<unsigned long long>(s.slave_read_errors),
                static_cast<unsigned long long>(s.slave_write_errors));
  out += buf;
  if (s.master_faults + s.slave_faults > 0) {
    std::snprintf(buf, sizeof buf,
                  "  device faults    master %llu, slave %llu; %llu ticks faulted (max force "
                  "%.3f N), %llu recovered (force ramped in over %llu ticks)\n",
                  static_cast<unsigned long long>(s.master_faults),
                  static_cast<unsigned long long>(s.slave_faults),
                  static_cast<unsigned long long>(s.fault_ticks), s.fault_force_max,
                  static_cast<unsigned long long>(s.recoveries),
                  static_cast<unsigned long long>(s.recovery_ramp_ticks));
    out += buf;
  }
  std::snprintf(buf, sizeof buf,
                "  master tool      final (%.2f, %.2f, %.2f) mm, lowest z %.3f mm\n",
                1e3 * s.master_p_final.x(), 1e3 * s.master_p_final.y(),
                1e3 * s.master_p_final.z(),
                std::isfinite(s.master_p_min_z) ? 1e3 * s.master_p_min_z : 0.0);
  out += buf;
  if (modes != nullptr && modes->size() > 0) {
    const uint32_t a = modes->active();
    std::snprintf(buf, sizeof buf,
                  "  modes            %llu entered, final '%s', ramp %.3f s (%llu ticks), "
                  "largest master force step %.4f N, %llu outputs refused\n",
                  static_cast<unsigned long long>(s.mode_entries),
                  a < modes->size() ? modes->name(a).c_str() : "none", modes->ramp_time(),
                  static_cast<unsigned long long>(s.ramp_ticks), s.master_force_step_max,
                  static_cast<unsigned long long>(s.behavior_rejected));
    out += buf;
    for (uint32_t i = 0; i < modes->size(); ++i) {
      if (!modes->done(i)) continue;
      out += "  mode done        " + modes->name(i) + "\n";
    }
  }
  if (activity != nullptr) out += format_fixture_text(*activity);
  return out;
}

void write_scene_json(JsonWriter& w, const SceneStats& s, double force_limit_N,
                      const std::vector<RunPlugin>& plugins, const ModeSet* modes,
                      const FixtureActivity* activity) {
  w.begin_object();
  w.key("plugins").begin_array();
  for (const auto& p : plugins) {
    w.begin_object().field("role", p.role).field("name", p.name).field("version", p.version);
    if (!p.instance.empty()) w.field("instance", p.instance);
    w.end_object();
  }
  w.end_array();
  w.field("ticks", s.ticks);
  w.field("fixture_active_ticks", s.active_element_ticks);
  w.field("saturated_ticks", s.saturated_ticks);
  w.field("master_force_max_N", s.master_force_max);
  w.field("master_force_mean_N", mean_force(s));
  w.field("master_force_limit_N", force_limit_N);
  w.field("slave_force_max_N", s.slave_force_max);
  w.field("watchdog_trips", s.watchdog_trips);
  w.field("watchdog_silent_ticks", s.watchdog_ticks);
  w.key("device_errors").begin_object();
  w.field("master_read", s.master_read_errors).field("master_write", s.master_write_errors);
  w.field("slave_read", s.slave_read_errors).field("slave_write", s.slave_write_errors);
  w.end_object();
  w.key("device_faults").begin_object();
  w.field("master", s.master_faults).field("slave", s.slave_faults);
  w.field("fault_ticks", s.fault_ticks).field("fault_force_max_N", s.fault_force_max);
  w.field("recoveries", s.recoveries).field("recovery_ramp_ticks", s.recovery_ramp_ticks);
  w.end_object();
  w.key("master_p_final_m");
  write_vec(w, s.master_p_final);
  w.key("slave_p_final_m");
  write_vec(w, s.slave_p_final);
  w.field("master_p_min_z_m", std::isfinite(s.master_p_min_z) ? s.master_p_min_z : 0.0);
  w.field("master_force_step_max_N", s.master_force_step_max);
  if (modes != nullptr && modes->size() > 0) {
    const uint32_t a = modes->active();
    w.key("modes").begin_object();
    w.field("entered", s.mode_entries);
    w.field("final", a < modes->size() ? modes->name(a) : std::string("none"));
    w.field("ramp_s", modes->ramp_time());
    w.field("ramp_ticks", s.ramp_ticks);
    w.field("outputs_refused", s.behavior_rejected);
    w.key("done").begin_array();
    for (uint32_t i = 0; i < modes->size(); ++i)
      if (modes->done(i)) w.value(modes->name(i));
    w.end_array();
    w.end_object();
  }
  if (activity != nullptr) write_fixture_json(w, *activity);
  w.end_object();
}

}  // namespace vfix::cli
