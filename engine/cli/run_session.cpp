#include "cli/run_session.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include "cli/plugin_env.hpp"
#include "cli/run_report.hpp"
#include "cli/scene_check.hpp"
#include "cli/link_report.hpp"
#include "cli/live_warnings.hpp"
#include "cli/rt_report.hpp"
#include "cli/scene_report.hpp"
#include "cli/script_models.hpp"
#include "cli/source_watch.hpp"
#include "cli/spec_text.hpp"
#include "core/json_writer.hpp"
#include "core/register_method.hpp"
#include "core/regular_file.hpp"
#include "dsl/compile.hpp"
#include "loop/haptic_loop.hpp"
#include "loop/report.hpp"
#include "scene/device_recovery.hpp"
#include "scene/rules.hpp"
#include "scene/scene_build.hpp"
#include "scene/scene_switch.hpp"
#include "scene/spec_params.hpp"
#include "scene/telemetry.hpp"
#include "scene/trial_event.hpp"
#include "explore/contact_cloud.hpp"
#include "explore/exploration_log.hpp"
#include "geometry/curve_csv.hpp"
#include "geometry/mesh_io.hpp"
#include "guard/guard_client.hpp"
#include "plugin/search_path.hpp"
#include "register/model_updater.hpp"
#include "record/recorder.hpp"
#include "record/session_recorder.hpp"
#include "record/trial_recorder.hpp"
#include "view/live_view.hpp"

#include <Eigen/Geometry>

namespace vfix::cli {

namespace {

using Clock = std::chrono::steady_clock;

std::atomic<HapticLoop*> g_running_loop{nullptr};

extern "C" void on_interrupt(int) {
  // Async-signal-safe: a lock-free atomic load and a relaxed store inside.
  if (HapticLoop* loop = g_running_loop.load()) loop->request_stop();
}

void print_log(int level, std::string_view text) {
  std::fprintf(stderr, "vfix: [%s] %.*s\n",
               level >= VFIX_LOG_ERROR  ? "error"
               : level >= VFIX_LOG_WARN ? "warn"
                                        : "info",
               static_cast<int>(text.size()), text.data());
}

// The key under which a rule's firings add up across generations: its text
// and which occurrence of that text it is (an edit that moves a rule to
// another line keeps its count; two equal rules keep theirs apart).
std::vector<std::string> rule_keys(const std::vector<RuleSpec>& rules) {
  std::map<std::string, int> seen;
  std::vector<std::string> keys;
  for (const RuleSpec& r : rules) {
    const std::string text = rule_text(r);
    keys.push_back(text + "#" + std::to_string(seen[text]++));
  }
  return keys;
}

// One generation of the scene with the rules that run on it.
struct Generation {
  uint64_t id = 0;
  SceneSpec spec;
  std::unique_ptr<SceneGeneration> scene;
  std::vector<std::string> keys;       // per spec rule
  std::vector<uint32_t> rule_index;    // the runner's rule k is spec.rules[rule_index[k]]
  std::unique_ptr<RuleRunner> rules;   // null without rules
  std::unique_ptr<BehaviorSelection> selection;

  ~Generation() {
    // The thread reads the runner, which reads the modes: stopped first.
    if (selection) selection->stop();
    selection.reset();
    rules.reset();
  }
};

class Session {
 public:
  Session(plugin::Registry& registry, SessionOptions options)
      : registry_(registry), o_(std::move(options)) {
    totals_.master_p_min_z = std::numeric_limits<double>::infinity();
    report_.script = o_.script.string();
    report_.watching = o_.watch;
  }
  int run(SceneSpec spec);

 private:
  int fail(const BuildError& e) {
    // A script's place as check shows it (the source line, a caret).
    std::fprintf(stderr, "%s", render_build_error(e, "run", o_.compile_warnings).c_str());
    o_.compile_warnings = 0;
    return e.kind == BuildError::Kind::kInvalid && o_.script.empty() ? 2 : 1;
  }
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - started_).count(); }
  std::unique_ptr<Generation> make_generation(SceneSpec spec,
                                              std::unique_ptr<SceneGeneration> scene,
                                              double t_loop, BuildError* error);
  void retire(Generation& g);
  std::function<bool(const UpdateAction&, std::string*)> update_action(SceneGeneration& scene);
  void save_models();
  void drain();
  void note_mode();
  void reload();
  void refuse_reload(const std::string& why);
  bool swap_in(SceneSpec next, const std::string& view_text, std::string* why);
  void apply_change(const view::ParamChange& change);
  void send_params(const SceneSpec& spec);
  bool wait_for_swap(uint64_t id);
  void print_report(const LoopReport& loop_report);
  bool start_view();
  void hook_view(Generation& g);
  void status_line(bool last);
  void poll_warnings(bool ended);

  plugin::Registry& registry_;
  SessionOptions o_;
  Telemetry telemetry_;  // one for the session: each generation's scene writes it
  // The status line's copy (a sample is some kB: not on the stack each time).
  std::unique_ptr<TelemetrySample> status_sample_ = std::make_unique<TelemetrySample>();
  // Declared before the devices: it outlives them (their slots close first).
  guard::GuardClient guard_;
  std::unique_ptr<SceneDevices> devices_;
  std::unique_ptr<DeviceRecovery> recovery_;  // the devices' error path, on this thread
  std::unique_ptr<HapticLoop> loop_;
  SceneSwitch* switch_ = nullptr;
  std::unique_ptr<Generation> current_;
  uint64_t next_id_ = 2;
  std::atomic<bool> loop_done_{false};
  Clock::time_point started_ = Clock::now();
  SourceWatch watch_;

  // With an update(...) rule: the exploration data set and the modeler.
  std::unique_ptr<explore::ExplorationLog> explore_;
  std::unique_ptr<reg::ModelUpdater> updater_;
  std::unique_ptr<record::SessionRecorder> recorder_;  // --record: exploration + trial topics
  std::unique_ptr<record::TrialRecorder> trial_;  // --record-trial
  std::unique_ptr<view::LiveView> view_;          // --view
  view::LiveViewCounters view_counters_;          // its figures, once stopped
  std::unique_ptr<LiveWarnings> warnings_;        // --view: the page's warnings
  record::TrialLayout trial_layout_;              // its topics, fixed by the first scene
  // The page's changes since the script was last read (--view-allow-
  // changes): a script reload replaces them with the script's values.
  std::vector<std::string> page_changes_;


  SceneStats totals_;                        // retired generations' statistics
  FixtureActivity activity_;                 // retired generations' fixture activity
  std::map<std::string, uint64_t> fired_;    // retired generations' firings, by rule key
  // Retired generations' fixtures and behaviours with their rt guard
  // counts, one entry per role, name and plugin, in first-built order.
  std::vector<PluginRt> rt_instances_;
  RtAttribution rt_;                         // the run's, by print_report
  SessionReport report_;
};

std::unique_ptr<Generation> Session::make_generation(SceneSpec spec,
                                                     std::unique_ptr<SceneGeneration> scene,
                                                     double t_loop, BuildError* error) {
  auto g = std::make_unique<Generation>();
  g->spec = std::move(spec);
  g->scene = std::move(scene);
  if (explore_) {
    g->scene->scene().set_exploration_tap(explore_.get());
    // Only what an update registers from is kept in memory (the bag, with
    // --record, gets every mode).
    bool any = false;
    if (const ModeSet* modes = g->scene->modes()) {
      for (const RuleSpec& r : g->spec.rules)
        for (const Action& a : r.actions)
          if (const auto* u = std::get_if<UpdateAction>(&a))
            if (const std::optional<uint32_t> m = modes->find(u->from_mode)) {
              explore_->keep_mode(*m);
              any = true;
            }
    }
    // A --record run without an update keeps none in memory: a mode index
    // no scene has.
    if (!any) explore_->keep_mode(ModeSet::kNone - 1);
  }
  if (!o_.record_trial.empty() || !o_.record.empty()) {
    // --record's bag carries the trial topics too (record/session_recorder.hpp).
    const char* flag = o_.record.empty() ? "--record-trial" : "--record";
    record::TrialLayout layout;
    layout.fixtures = g->scene->scene().trial_fixture_labels();
    if (const ModeSet* modes = g->scene->modes())
      for (uint32_t i = 0; i < modes->size(); ++i) layout.modes.push_back(modes->name(i));
    layout.event_text = [](uint16_t code, uint16_t arg) {
      return trial_event_text(TrialEvent{static_cast<TrialEventCode>(code), arg});
    };
    std::error_code ec;
    if (!o_.script.empty()) layout.script = std::filesystem::absolute(o_.script, ec).string();
    if (!trial_ && !recorder_) {
      if (const uint32_t over = g->scene->scene().trial_fixtures_unrecorded(); over > 0)
        std::fprintf(stderr,
                     "vfix run: %s: %u fixture(s) past the first %zu are not "
                     "recorded (a trial bag has at most %zu fixture topics)\n",
                     flag, over, record::kMaxTrialFixtures, record::kMaxTrialFixtures);
      std::string why;
      trial_layout_ = layout;
      // Simulated time outruns the writer: there the tick waits for it
      // rather than lose ticks (RecorderOptions::wait_when_full).
      record::RecorderOptions ro;
      ro.wait_when_full = o_.loop.sim_time;
      if (!o_.record.empty())
        recorder_ = record::SessionRecorder::start(o_.record, std::move(layout), ro, &why);
      else
        trial_ = record::TrialRecorder::start(o_.record_trial, std::move(layout), ro, &why);
      if (!trial_ && !recorder_) {
        // --record's layout is the scene's own (at most 8 fixtures, DSL
        // names): what fails there is the file.
        build_failed(error,
                     o_.record.empty() ? BuildError::Kind::kInvalid : BuildError::Kind::kResource,
                     flag + (": " + why));
        return nullptr;
      }
    } else if (layout.fixtures != trial_layout_.fixtures || layout.modes != trial_layout_.modes) {
      // The bag's topics were fixed when it started.
      build_failed(error, BuildError::Kind::kInvalid,
                   flag + std::string(": the scene's fixtures or modes differ from those the "
                                      "recording started with (its topics are fixed then)"));
      return nullptr;
    }
    g->scene->scene().set_trial_tap(recorder_ ? static_cast<record::TrialTap*>(recorder_.get())
                                              : trial_.get());
  }
  g->keys = rule_keys(g->spec.rules);
  std::vector<RuleSpec> rules;
  for (uint32_t i = 0; i < g->spec.rules.size(); ++i) {
    // A timer fires once a session: one a reloaded generation finds already
    // past has fired (or been passed) in the generation before.
    const auto* timer = std::get_if<TimerEvent>(&g->spec.rules[i].trigger);
    if (timer != nullptr && t_loop >= 0 && timer->t_s <= t_loop) continue;
    g->rule_index.push_back(i);
    rules.push_back(g->spec.rules[i]);
  }
  if (rules.empty()) return g;
  ModeSet* modes = g->scene->modes();
  if (modes == nullptr) {
    build_failed(error, BuildError::Kind::kInvalid,
                 at_origin(rules.front().origin, "a rule needs modes, and the scene has none"));
    return nullptr;
  }
  RuleRunner::Actions actions;
  HapticLoop* loop = loop_.get();
  actions.stop = [loop] { loop->request_stop(); };
  if (updater_) actions.update = update_action(*g->scene);
  try {
    g->rules = std::make_unique<RuleRunner>(std::move(rules), *modes, g->scene->models(),
                                            std::move(actions));
    g->selection = std::make_unique<BehaviorSelection>(*g->rules, telemetry_);
  } catch (const std::exception& e) {  // invalid_argument: a name that does not resolve
    build_failed(error, BuildError::Kind::kInvalid, e.what());
    return nullptr;
  }
  if (view_) hook_view(*g);
  return g;
}

void Session::retire(Generation& g) {
  if (g.selection) g.selection->stop();
  // A running update writes into this generation's models.
  if (updater_) updater_->wait_idle();
  accumulate(totals_, g.scene->scene().stats());
  accumulate(activity_, fixture_activity(g.scene->scene()));
  for (const SceneGeneration::InstanceRt& r : g.scene->rt_counts()) {
    auto same = [&](const PluginRt& p) {
      return p.role == r.plugin->role && p.instance == r.plugin->instance &&
             p.plugin == r.plugin->plugin;
    };
    auto it = std::find_if(rt_instances_.begin(), rt_instances_.end(), same);
    if (it == rt_instances_.end())
      it = rt_instances_.insert(rt_instances_.end(),
                                PluginRt{r.plugin->role, r.plugin->instance, r.plugin->plugin, {}});
    it->counts += r.counts;
  }
  if (g.rules) {
    const auto& counts = g.rules->fire_counts();
    for (std::size_t k = 0; k < counts.size(); ++k) fired_[g.keys[g.rule_index[k]]] += counts[k];
  }
  g.scene->host().drain(print_log);
}

void Session::drain() {
  devices_->host().drain(print_log);
  if (current_ && &current_->scene->host() != &devices_->host())
    current_->scene->host().drain(print_log);
}

void Session::note_mode() {
  const ModeSet* m = current_->scene->modes();
  if (m == nullptr) return;
  const uint32_t a = m->active();
  if (a == ModeSet::kNone || a >= m->size()) return;
  // By name: a reload that keeps the mode is not an entry of another mode.
  const std::string& name = m->name(a);
  if (report_.modes_entered.empty() || report_.modes_entered.back().mode != name)
    report_.modes_entered.push_back({name, elapsed()});
}

void Session::refuse_reload(const std::string& why) {
  std::fprintf(stderr, "vfix: %s changed; not reloaded, the running scene continues: %s\n",
               o_.script.string().c_str(), why.c_str());
  report_.reloads.push_back({elapsed(), false, 0, why, {}, {}});
}

bool Session::wait_for_swap(uint64_t id) {
  // The haptic thread takes the offer at its next tick; a loop that ends
  // first never does, and the offer is taken back (exactly one of the two
  // exchanges gets it).
  while (switch_->running() != id) {
    if (loop_done_.load(std::memory_order_acquire) && switch_->withdraw()) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return true;
}

void Session::reload() {
  const std::size_t refusals = registry_.refusals().size();
  scan_new_dirs(registry_, o_.scanned_dirs, dsl::needed_plugin_dirs(o_.script));
  print_refusals(registry_, refusals);
  const auto read_at = std::filesystem::file_time_type::clock::now();
  dsl::CompileResult compiled = dsl::compile_file(o_.script, registry_);
  if (!compiled.diagnostics.empty()) std::fprintf(stderr, "%s", compiled.render().c_str());
  if (!compiled.ok()) {
    // Watch the files the errors are in too: an include being written.
    std::vector<std::filesystem::path> files = watch_.files();
    for (const dsl::Diagnostic& d : compiled.diagnostics) {
      std::error_code ec;
      const std::filesystem::path p = std::filesystem::absolute(d.file, ec);
      if (!ec && std::find(files.begin(), files.end(), p) == files.end() &&
          std::filesystem::exists(p, ec))
        files.push_back(p);
    }
    watch_.reset(std::move(files), read_at);
    std::string first = "the script has errors";
    for (const dsl::Diagnostic& d : compiled.diagnostics) {
      if (d.severity != dsl::Severity::kError) continue;
      first = d.file + ":" + std::to_string(d.line) + ":" + std::to_string(d.column) +
              ": error: " + d.summary;
      break;
    }
    refuse_reload(first);
    return;
  }
  SceneSpec next = std::move(*compiled.spec);
  if (o_.simulate) use_simulated_devices(next);
  watch_.reset(next.sources, read_at);
  // The script is the source of truth: its values replace the page's changes.
  std::string replaced;
  for (const std::string& c : page_changes_) replaced += (replaced.empty() ? "" : ", ") + c;
  std::string text = "the script was reloaded: a new scene";
  if (!replaced.empty()) text += "; its values replace the page's changes (" + replaced + ")";
  std::string why;
  if (!swap_in(std::move(next), text, &why)) {
    refuse_reload(why);
    return;
  }
  std::fprintf(stderr, "vfix: %s changed; reloaded (generation %llu)%s\n",
               o_.script.string().c_str(), static_cast<unsigned long long>(current_->id),
               replaced.empty() ? "" : ("; the page's changes (" + replaced + ") are replaced by "
                                        "the script's values").c_str());
  page_changes_.clear();
  report_.reloads.push_back({elapsed(), true, current_->id, {}, {}, {}});
}

bool Session::swap_in(SceneSpec next, const std::string& view_text, std::string* why) {
  if (auto r = restart_reason(current_->spec, next)) {
    *why = *r + "; restart vfix to apply it";
    return false;
  }
  if (has_update(next) && !updater_) {
    *why = "the new script updates a model and the running one gathers no exploration "
           "data; restart vfix to apply it";
    return false;
  }

  // Built here, off the haptic thread, while the old generation runs.
  BuildError error;
  std::shared_ptr<SceneModels> models = load_models(next, &error);
  std::unique_ptr<SceneGeneration> scene;
  if (models)
    scene = SceneGeneration::build(next, registry_, *devices_, std::move(models), &telemetry_,
                                   &error);
  if (!scene) {
    *why = error.message;
    return false;
  }
  scene->host().drain(print_log);

  // The rules stop for the swap: the old runner reads the old modes, and
  // the new one must not act before its scene runs. With the thread
  // stopped this thread may read the telemetry (one reader at a time).
  if (current_->selection) current_->selection->stop();
  TelemetrySample last;
  const double t_loop = telemetry_.latest(last) ? last.t : 0.0;
  // The mode the operator is in carries over when the new script has it
  // (a parameter tuned during a scan goes on scanning); else its start mode.
  if (const ModeSet* old_modes = current_->scene->modes(); old_modes && scene->modes()) {
    const uint32_t a = old_modes->active();
    if (a < old_modes->size()) scene->modes()->request(old_modes->name(a));
  }
  std::unique_ptr<Generation> gen = make_generation(std::move(next), std::move(scene), t_loop,
                                                    &error);
  if (!gen) {
    if (current_->selection) current_->selection->start();
    *why = error.message;
    return false;
  }
  gen->id = next_id_++;
  if (!switch_->offer(gen->scene->scene(), gen->id) || !wait_for_swap(gen->id)) {
    *why = "the run ended before the new scene could take over";
    return false;
  }
  // Acknowledged: the haptic thread runs the new generation and never
  // touches the old one again. Its statistics and firings go to the
  // totals; then it is destroyed, here on the main thread.
  // The view measures its distances to the new models before the old go.
  if (view_) {
    send_params(gen->spec);
    view_->swapped(*gen->scene, view_text);
  }
  retire(*current_);
  current_ = std::move(gen);
  if (current_->selection) current_->selection->start();
  return true;
}

void Session::apply_change(const view::ParamChange& change) {
  // A page's change: the running spec with one parameter changed, checked
  // as a script's value is, then built and swapped in as a reload is.
  SceneSpec next = current_->spec;
  std::string error, what;
  bool changed = false;
  if (!change_spec_param(next, registry_, change.param, change.value, &error, &what, &changed)) {
    std::fprintf(stderr, "vfix: the page's change %s = %s refused: %s\n", change.param.c_str(),
                 change.value.c_str(), error.c_str());
    report_.reloads.push_back({elapsed(), false, 0, error, "page", change.param + " = " + change.value});
    view_->answer_change(change, false, error);
    return;
  }
  if (!changed) {
    view_->answer_change(change, true, what + ": nothing to apply");
    return;
  }
  std::string why;
  if (!swap_in(std::move(next), what + " from the page: a new scene", &why)) {
    std::fprintf(stderr, "vfix: the page's change %s refused, the running scene continues: %s\n",
                 what.c_str(), why.c_str());
    report_.reloads.push_back({elapsed(), false, 0, why, "page", what});
    view_->answer_change(change, false, why);
    return;
  }
  std::fprintf(stderr, "vfix: the page changed %s; applied (generation %llu)\n", what.c_str(),
               static_cast<unsigned long long>(current_->id));
  page_changes_.push_back(change.param);
  report_.reloads.push_back({elapsed(), true, current_->id, {}, "page", what});
  view_->answer_change(change, true,
                       what + "; applied (generation " + std::to_string(current_->id) +
                           ", ramped from the old forces)");
}

void Session::send_params(const SceneSpec& spec) { view_->set_params(instance_params(spec, registry_)); }

int Session::run(SceneSpec spec) {
  if (has_update(spec) || !o_.record.empty()) {
    explore_ = std::make_unique<explore::ExplorationLog>();
    if (has_update(spec)) updater_ = std::make_unique<reg::ModelUpdater>();
  }
  if (!o_.record.empty() && !o_.record_trial.empty()) {
    std::fprintf(stderr, "vfix run: --record records the trial topics too; --record-trial is for "
                         "a bag of the trial topics alone: give one of them\n");
    return 2;
  }
  if (!o_.record.empty()) {
    // On the log's thread, its only producer. The recorder starts with the
    // first scene (make_generation: its trial topics are the scene's
    // fixtures and modes), before the log's thread does.
    explore_->set_sink([this](const explore::ExplorationSample& s) {
      record::SessionRecorder* rec = recorder_.get();
      if (rec == nullptr) return;
      record::ExplorationSample r;
      r.t = s.t;
      r.tool_position_W = record::to_array(s.tool_W);
      Eigen::Matrix3d R;
      for (int i = 0; i < 9; ++i) R(i / 3, i % 3) = s.R_WT[i];
      r.tool_orientation_W = record::to_array(Eigen::Quaterniond(R).normalized());
      r.force_W = record::to_array(s.force_W);
      r.in_contact = s.in_contact;
      if (s.in_contact) {
        r.contact_W = record::to_array(s.contact_W);
        r.normal_W = record::to_array(s.normal_W);
      }
      rec->push(r);
    });
  }
  BuildError error;
  if (o_.guardian.empty()) {
    const std::filesystem::path dir = plugin::executable_dir();
    guard_.offer_spawn((dir.empty() ? std::filesystem::path("vfix-guardian") : dir / "vfix-guardian")
                           .string());
  } else if (o_.guardian != "off") {
    guard_.offer_service(o_.guardian);
  }
  std::optional<BuiltScene> built = build_scene(spec, registry_, &telemetry_, &error, &guard_);
  if (!built) return fail(error);
  devices_ = std::move(built->devices);

  LoopConfig config = o_.loop;
  config.rate_hz = spec.rate_hz;
  // A device took a slot: the guardian runs, and the loop beats for it.
  config.heartbeat_ns = guard_.heartbeat();
  if (guard_.running())
    std::fprintf(stderr, "vfix: the guardian%s covers the devices if vfix dies or stalls\n",
                 guard_.pid() > 0 ? (" (pid " + std::to_string(guard_.pid()) + ")").c_str() : "");
  try {
    loop_ = std::make_unique<HapticLoop>(config);
  } catch (const std::exception& e) {
    return fail(BuildError{BuildError::Kind::kInvalid, e.what()});
  }
  const std::vector<std::filesystem::path> sources = spec.sources;
  current_ = make_generation(std::move(spec), std::move(built->generation), -1, &error);
  if (!current_) return fail(error);
  current_->id = 1;
  if (o_.compile_warnings > 0) {
    std::fprintf(stderr, "%s", dsl::summary_line(0, o_.compile_warnings).c_str());
    o_.compile_warnings = 0;
  }
  g_running_loop.store(loop_.get());
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  // Every return from here on leaves no handler pointing at this loop (a
  // study runs many sessions in one process).
  struct InterruptScope {
    ~InterruptScope() {
      g_running_loop.store(nullptr);
      std::signal(SIGINT, SIG_DFL);
      std::signal(SIGTERM, SIG_DFL);
    }
  } interrupt_scope;
  // The page connects before the devices are activated: an active
  // networked device expects commands at once, and waiting here for a
  // browser would trip its watchdog.
  if (o_.view && !start_view()) return 1;
  if (view_ && o_.view_wait) {
    std::fprintf(stderr, "vfix: waiting for a page to connect (--view-wait)\n");
    view_->wait_for_client([this] { return loop_->stop_requested(); });
  }
  if (!devices_->activate(&error)) return fail(error);
  // A device fault mid-run is recovered here, on the main thread, while the
  // haptic thread holds the force at zero (see scene/device_recovery.hpp).
  recovery_ = std::make_unique<DeviceRecovery>(
      std::vector<std::pair<std::string, plugin::DeviceInstance*>>{
          {"master", &devices_->master()}, {"slave", devices_->slave()}},
      RecoveryPolicy{}, [this](const std::string& line) {
        std::fprintf(stderr, "vfix: %s\n", line.c_str());
        // A device's fault and recovery, to the page in the same words.
        if (view_) view_->event(view_->counters().last_t, "warning", line);
      });
  if (o_.watch) {
    watch_.reset(sources, o_.compiled_at);
    std::fprintf(stderr, "vfix: watching %zu file%s of %s for changes\n", sources.size(),
                 sources.size() == 1 ? "" : "s", o_.script.string().c_str());
  }

  SceneSwitch sw(current_->scene->scene(), current_->id);
  switch_ = &sw;
  // A study's trial: the monitor judges start, laps and end on the haptic
  // thread (a rule would be late under --sim-time) and stops the loop.
  std::unique_ptr<TrialMonitor> monitor;
  if (o_.trial) {
    const model::Model* truth = current_->scene->models().find(o_.trial->truth);
    if (truth == nullptr || truth->curve_now() == nullptr)
      return fail(BuildError{BuildError::Kind::kInvalid,
                             "the study's truth '" + o_.trial->truth + "' is not a curve of the scene"});
    monitor = std::make_unique<TrialMonitor>(sw, *truth, o_.trial->rule);
    monitor->set_stop([](void* loop) noexcept { static_cast<HapticLoop*>(loop)->request_stop(); },
                      loop_.get());
    if (o_.trial->keys != nullptr) monitor->set_keys(o_.trial->keys);
    // The tick's event goes with the tick's recorded sample (a trial bag).
    monitor->set_event_sink(
        [](void*, TeleopScene& scene, TrialEvent e) noexcept { scene.set_trial_event(e); }, nullptr);
  }
  TickHandler& handler = monitor ? static_cast<TickHandler&>(*monitor) : sw;
  LoopReport loop_report;
  std::string loop_error;
  started_ = Clock::now();
  // The loop runs the haptic thread; this one drains the plugins' logs so
  // that a plugin's message never makes the haptic thread wait.
  std::thread runner([&] {
    try {
      loop_report = loop_->run(handler);
    } catch (const std::exception& e) {
      loop_error = e.what();
    }
    loop_done_.store(true, std::memory_order_release);
  });
  if (explore_) explore_->start();
  if (current_->selection) current_->selection->start();
  auto next_poll = Clock::now();
  auto next_status = Clock::now();
  auto next_warn = Clock::now();
  while (!loop_done_.load(std::memory_order_acquire)) {
    drain();
    note_mode();
    if (view_) view_->poll_scene(*current_->scene);
    if (o_.status_line && Clock::now() >= next_status) {
      next_status = Clock::now() + std::chrono::milliseconds(250);
      status_line(false);
    }
    if (warnings_ && Clock::now() >= next_warn) {
      next_warn = Clock::now() + std::chrono::milliseconds(250);
      poll_warnings(false);
    }
    recovery_->poll(elapsed());
    // Replaced snapshots are freed here, once no query reads them; a model
    // that the modeler thread is replacing now is skipped, never waited for
    // (model/model.hpp serialises its writers).
    current_->scene->models().reclaim();
    if (o_.watch && Clock::now() >= next_poll) {
      next_poll = Clock::now() + std::chrono::milliseconds(250);
      if (watch_.poll()) reload();
    }
    // A page's parameter change, from the view server's thread through the
    // view's queue of one: applied here, as a reload is.
    if (view_ && o_.view_allow_changes)
      if (std::optional<view::ParamChange> c = view_->take_change()) apply_change(*c);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  runner.join();
  if (o_.status_line) status_line(true);
  if (view_) {
    // What the run's last ticks showed, before the page's end (a short run
    // ends between two looks).
    if (warnings_) poll_warnings(true);
    view_->stop(loop_report.stop_reason == StopReason::duration ? "timer" : "stopped");
    view_counters_ = view_->counters();
  }
  if (monitor && o_.trial->out != nullptr) {
    TrialOutcome& out = *o_.trial->out;
    out.ran = true;
    out.started = monitor->started();
    out.end = monitor->end();
    out.t_start = monitor->t_start();
    out.t_end = monitor->t_end();
    out.laps = monitor->laps();
    out.misses = monitor->misses();
  }
  // The loop's last tick sent every device its zero or hold (on_stop):
  // deactivate now, before the slower teardown below (the recorder's
  // flush), so that no device's watchdog sees the engine fall silent.
  if (auto why = devices_->deactivate())
    std::fprintf(stderr, "vfix run: deactivating: %s\n", why->c_str());
  // Nothing left to guard: the devices are inactive and at zero.
  // The guardian stepped in while this process lived (a stall, a SIGSTOP):
  // the devices were zeroed, then took the engine's commands again under
  // their own rules (the dVRK's after its silence watchdog), as after one
  // of their own watchdogs. Said, not hidden.
  if (const guard::Block* b = guard_.block(); b != nullptr && b->trips.load() > 0)
    std::fprintf(stderr,
                 "vfix run: the haptic thread fell silent past a device's guard timeout %llu "
                 "time(s): the guardian sent the devices zero (the last time %.1f ms after the "
                 "heartbeat)\n",
                 static_cast<unsigned long long>(b->trips.load()),
                 static_cast<double>(b->trip_ns.load() - b->trip_beat_ns.load()) * 1e-6);
  guard_.close();
  if (explore_) explore_->stop();
  if (recorder_) {
    std::string why;
    if (!recorder_->stop(&why)) std::fprintf(stderr, "vfix run: --record: %s\n", why.c_str());
    std::fprintf(stderr,
                 "vfix: recorded %llu ticks and %llu exploration samples to %s (%llu and %llu "
                 "dropped%s)\n",
                 static_cast<unsigned long long>(recorder_->ticks_written()),
                 static_cast<unsigned long long>(recorder_->exploration_written()),
                 o_.record.c_str(), static_cast<unsigned long long>(recorder_->ticks_dropped()),
                 static_cast<unsigned long long>(recorder_->exploration_dropped() +
                                                 (explore_ ? explore_->drops() : 0)),
                 recorder_->waits() > 0
                     ? ("; the simulation waited for the writer " +
                        std::to_string(recorder_->waits()) + " times")
                           .c_str()
                     : "");
  }
  if (trial_) {
    std::string why;
    if (!trial_->stop(&why)) std::fprintf(stderr, "vfix run: --record-trial: %s\n", why.c_str());
    const record::RecorderStatus st = trial_->status();
    std::fprintf(stderr, "vfix: recorded %llu trial ticks to %s (%llu dropped%s)\n",
                 static_cast<unsigned long long>(st.written), o_.record_trial.c_str(),
                 static_cast<unsigned long long>(st.dropped),
                 trial_->waits() > 0
                     ? ("; the simulation waited for the writer " +
                        std::to_string(trial_->waits()) + " times")
                           .c_str()
                     : "");
  }
  if (current_->selection) current_->selection->stop();
  note_mode();
  drain();
  if (!loop_error.empty()) {
    std::fprintf(stderr, "vfix run: the loop failed: %s\n", loop_error.c_str());
    return 1;
  }
  if (updater_) {
    updater_->wait_idle();
    report_.updates = updater_->reports();
    if (explore_) report_.exploration_drops = explore_->drops();
    if (!o_.save_models.empty()) save_models();
  }
  print_report(loop_report);
  if (loop_report.stop_reason == StopReason::invariant) {
    // The engine broke one of its own rules on the haptic thread; the
    // devices got zero force and the loop stopped (core/check.hpp).
    std::fprintf(stderr, "vfix run: %s\n", loop_report.invariant_failure.c_str());
    return 1;
  }
  // A plugin broke the real-time rules: said by name, and the run fails
  // unless the user said to allow it (docs/plugin-guide.md, section 8).
  for (const std::string& line : rt_violation_lines(rt_, o_.allow_rt_violations))
    std::fprintf(stderr, "vfix run: %s\n", line.c_str());
  // A plugin's calls into the models count as its own; the reference
  // backend allocates on every query, so say who is to blame then.
  if (plugin_violated(rt_))
    for (const model::Model* m : current_->scene->models().models())
      if (const model::SurfaceSnapshot* s = m->surface_now();
          s != nullptr && s->backend == model::SurfaceBackend::kCgal)
        std::fprintf(stderr,
                     "vfix run: note: surface '%s' uses backend=cgal, which allocates on every "
                     "closest-point query, counted for the plugin that queries it (use "
                     "backend=vfix or embree on the haptic thread)\n",
                     m->name().c_str());
  if (plugin_violated(rt_) && !o_.allow_rt_violations) return kExitRtViolation;
  return 0;
}

void Session::print_report(const LoopReport& loop_report) {
  // The running generation's last figures join the retired ones'.
  retire(*current_);
  for (uint32_t i = 0; i < current_->spec.rules.size(); ++i) {
    const RuleSpec& r = current_->spec.rules[i];
    report_.rules.push_back({r.origin.text(), rule_text(r), fired_[current_->keys[i]]});
  }
  std::vector<RunPlugin> plugins;
  for (const BuiltPlugin& p : current_->scene->plugins()) {
    const bool own_name = p.instance != p.role && p.instance != p.plugin;
    plugins.push_back(RunPlugin{p.role, p.plugin, p.version, own_name ? p.instance : ""});
  }
  const TeleopScene& scene = current_->scene->scene();
  const ModeSet* modes = current_->scene->modes();
  std::vector<DeviceLink> links;
  auto link_of = [&](const char* role, const plugin::DeviceInstance* d) {
    DeviceLink l{role, d != nullptr ? std::string(d->name()) : std::string(), {}};
    if (d != nullptr && d->link_stats(l.stats)) links.push_back(std::move(l));
  };
  link_of("master", &devices_->master());
  link_of("slave", devices_->slave());
  std::vector<PluginRt> rt_plugins;
  for (const BuiltPlugin& p : devices_->plugins()) {
    const plugin::DeviceInstance* d = p.role == "master" ? &devices_->master() : devices_->slave();
    if (d != nullptr) rt_plugins.push_back({p.role, p.instance, p.plugin, d->rt_counts()});
  }
  rt_plugins.insert(rt_plugins.end(), rt_instances_.begin(), rt_instances_.end());
  rt_ = attribute_rt(loop_report.rt_guard, std::move(rt_plugins));
  if (o_.json) {
    JsonWriter w;
    w.begin_object();
    w.key("loop");
    write_report_json(w, loop_report);
    w.key("scene");
    write_scene_json(w, totals_, scene.master_force_limit(), plugins, modes, &activity_);
    w.key("links");
    write_links_json(w, links);
    if (view_) {
      const view::ViewServerStats& v = view_counters_.server;
      w.key("view").begin_object();
      w.field("clients", v.clients).field("frames", view_counters_.frames);
      w.field("frames_sent", v.frames_sent).field("frames_dropped", v.frames_dropped);
      w.field("max_client_dropped", v.max_client_dropped).field("refused", v.refused);
      w.field("disconnected", v.disconnected);
      if (view_counters_.frames > 0) {
        w.key("last_frame").begin_object();
        w.field("tick", view_counters_.last_tick).field("t", view_counters_.last_t);
        w.field("master_f_N", view_counters_.last_master_f);
        w.end_object();
      }
      w.end_object();
    }
    w.key("rt_guard_by_plugin");
    write_rt_json(w, rt_);
    write_session_json(w, report_);
    w.end_object();
    std::printf("%s\n", w.str().c_str());
  } else {
    std::printf("%s", format_report_text(loop_report).c_str());
    std::printf("%s",
                format_scene_text(totals_, scene.master_force_limit(), plugins, modes, &activity_)
                    .c_str());
    std::printf("%s", format_links_text(links).c_str());
    if (view_) {
      const view::ViewServerStats& v = view_counters_.server;
      std::printf("view: %llu client%s, %llu frames made, %llu sent, %llu dropped (at most %llu "
                  "for one client), %llu request%s refused\n",
                  static_cast<unsigned long long>(v.clients), v.clients == 1 ? "" : "s",
                  static_cast<unsigned long long>(view_counters_.frames),
                  static_cast<unsigned long long>(v.frames_sent),
                  static_cast<unsigned long long>(v.frames_dropped),
                  static_cast<unsigned long long>(v.max_client_dropped),
                  static_cast<unsigned long long>(v.refused), v.refused == 1 ? "" : "s");
    }
    std::printf("%s", format_rt_text(rt_).c_str());
    // A flags run without modes or rules has no session to speak of.
    if (!report_.script.empty() || !report_.modes_entered.empty() || !report_.rules.empty())
      std::printf("%s", format_session_text(report_).c_str());
  }
}

bool Session::start_view() {
  view::LiveViewOptions vo;
  std::string error;
  if (!view::parse_view_address(*o_.view, &vo.server.host, &vo.server.port, &error)) {
    std::fprintf(stderr, "vfix run: %s\n", error.c_str());
    return false;
  }
  vo.server.web_dir = view::default_web_dir();
  vo.rate_hz = o_.view_rate_hz;
  vo.allow_changes = o_.view_allow_changes;
  vo.hello.rate_hz = current_->spec.rate_hz;
  vo.hello.script = o_.script.string();
  // The frames' distances: to the models `vfix plot` measures them to.
  default_distance_targets(current_->spec, &vo.distance_surface, &vo.distance_curve);
  vo.scan_plans = view::scan_plans_of(current_->spec);
  view_ = view::LiveView::start(std::move(vo), telemetry_, &error);
  if (!view_) {
    std::fprintf(stderr, "vfix run: --view: %s\n", error.c_str());
    return false;
  }
  send_params(current_->spec);
  view_->set_scene(*current_->scene);
  hook_view(*current_);
  LiveWarningOptions wo;
  wo.rate_hz = current_->spec.rate_hz;
  wo.allow_rt_violations = o_.allow_rt_violations;
  wo.free_run = o_.loop.sim_time;
  warnings_ = std::make_unique<LiveWarnings>(wo);
  // Contacts as the exploration log estimates them (with an update(...) or
  // --record: otherwise nothing estimates them).
  if (explore_) {
    view::LiveView* v = view_.get();
    explore_->set_view_sink([v](const explore::ExplorationSample& s) {
      if (s.in_contact) v->contact(s.t, s.contact_W, s.normal_W, s.force_W.norm());
    });
  }
  std::fprintf(stderr, "vfix: live view at %s\n", view_->url().c_str());
  if (o_.view_allow_changes)
    std::fprintf(stderr, "vfix: --view-allow-changes: the page may change fixtures' and "
                         "behaviours' parameters (checked and ramped as a --watch reload)\n");
  return true;
}

void Session::hook_view(Generation& g) {
  // The rules' firings become the page's events, from the selection thread
  // (the view posts them to its server's thread).
  if (!g.selection) return;
  std::vector<std::string> texts;
  for (uint32_t i : g.rule_index)
    texts.push_back(g.spec.rules[i].origin.text() + ": " + rule_text(g.spec.rules[i]));
  view::LiveView* v = view_.get();
  g.selection->set_on_fired([v, texts = std::move(texts)](const std::vector<RuleFiring>& fired) {
    for (const RuleFiring& f : fired)
      if (f.rule < texts.size()) v->event(f.t, "rule", texts[f.rule]);
  });
}

void Session::poll_warnings(bool ended) {
  // The counters as the report reads them at the end, read now: the
  // retired generations' rt counts with the running one's (as retire()
  // sums them), the devices', their links, the running scene's priorities.
  LiveReadings r;
  r.misses = loop_->misses_now();
  for (const BuiltPlugin& p : devices_->plugins()) {
    const plugin::DeviceInstance* d = p.role == "master" ? &devices_->master() : devices_->slave();
    if (d != nullptr) r.rt.push_back({p.role, p.instance, p.plugin, d->rt_counts_now()});
  }
  std::vector<PluginRt> scene_rt = rt_instances_;
  for (const SceneGeneration::InstanceRt& i : current_->scene->rt_counts_now()) {
    auto it = std::find_if(scene_rt.begin(), scene_rt.end(), [&](const PluginRt& p) {
      return p.role == i.plugin->role && p.instance == i.plugin->instance &&
             p.plugin == i.plugin->plugin;
    });
    if (it == scene_rt.end())
      it = scene_rt.insert(scene_rt.end(),
                           PluginRt{i.plugin->role, i.plugin->instance, i.plugin->plugin, {}});
    it->counts += i.counts;
  }
  r.rt.insert(r.rt.end(), scene_rt.begin(), scene_rt.end());
  auto link_of = [&](const char* role, const plugin::DeviceInstance* d) {
    DeviceLink l{role, d != nullptr ? std::string(d->name()) : std::string(), {}};
    if (d != nullptr && d->link_stats(l.stats)) r.links.push_back(std::move(l));
  };
  link_of("master", &devices_->master());
  link_of("slave", devices_->slave());
  r.priorities = priority_activity_now(current_->scene->scene());
  const double t = view_->counters().last_t;
  for (const std::string& text : warnings_->poll(elapsed(), r, ended))
    view_->event(t, "warning", text);
}

void Session::status_line(bool last) {
  // One line, rewritten in place; the last call clears it, so the report
  // starts on a clean line.
  if (last) {
    std::fprintf(stderr, "\r\033[K");
    return;
  }
  TelemetrySample& s = *status_sample_;
  if (!telemetry_.latest(s, Telemetry::kStatus)) return;
  std::string mode = "-";
  if (const ModeSet* m = current_->scene->modes(); m != nullptr && s.mode < m->size())
    mode = m->name(s.mode);
  std::string link;
  auto add = [&](const char* role, const plugin::DeviceInstance* d) {
    if (d == nullptr) return;
    vfix_device_link_stats st{};
    st.struct_size = sizeof st;
    if (d->faulted()) link += std::string("  ") + role + " FAULT";
    else if (d->link_stats(st))
      link += std::string("  ") + role + " rx " + std::to_string(st.received) + " tx " +
              std::to_string(st.sent) + (st.silent_trips > 0 ? " trips " + std::to_string(st.silent_trips) : "");
  };
  add("master", &devices_->master());
  add("slave", devices_->slave());
  std::fprintf(stderr, "\r\033[Kt %.1f s  mode %s  |F| %.3f N  misses %llu%s", s.t, mode.c_str(),
               s.master_f_W.norm(), static_cast<unsigned long long>(loop_->misses_now()),
               link.c_str());
}

std::function<bool(const UpdateAction&, std::string*)> Session::update_action(
    SceneGeneration& scene) {
  explore::ExplorationLog* log = explore_.get();
  reg::ModelUpdater* updater = updater_.get();
  SceneGeneration* sg = &scene;
  return [log, updater, sg](const UpdateAction& u, std::string* error) -> bool {
    const ModeSet* modes = sg->modes();
    const std::optional<uint32_t> mode = modes != nullptr ? modes->find(u.from_mode) : std::nullopt;
    model::Model* surface = sg->models().find(u.surface);
    if (!mode || surface == nullptr) {
      if (error != nullptr) *error = "update(" + u.surface + "): no mode '" + u.from_mode + "' or model";
      return false;
    }
    std::vector<model::Model*> curves;
    for (const std::string& c : u.curves) {
      model::Model* m = sg->models().find(c);
      if (m == nullptr) {
        if (error != nullptr) *error = "update(" + u.surface + "): no curve '" + c + "'";
        return false;
      }
      curves.push_back(m);
    }
    // The DSL checked the name against core's table; an empty one is the
    // live default.
    RegisterMethod method = kDefaultLiveMethod;
    if (!u.method.empty()) {
      const std::optional<RegisterMethod> m = parse_register_method(u.method);
      if (!m || !info(*m).live) {
        if (error != nullptr) *error = "update(" + u.surface + "): no live method '" + u.method + "'";
        return false;
      }
      method = *m;
    }
    const double radius = u.probe_radius;
    const Vec3 bias(u.sensor_bias[0], u.sensor_bias[1], u.sensor_bias[2]);
    const uint32_t from = *mode;
    return updater->request(
        [log, surface, curves, from, radius, bias, method](const std::atomic<bool>& cancel) {
          // Everything the haptic thread pushed before the rule fired.
          log->flush();
          explore::ContactEstimatorConfig config = log->config();
          config.probe_radius = radius;
          config.sensor_bias = bias;
          const std::vector<explore::ExplorationSample> samples =
              explore::reestimate(log->samples(from), config);
          reg::ModelUpdateOptions options = reg::default_update_options();
          options.method = method;
          options.cancel = &cancel;
          reg::ModelUpdateReport r = reg::update_model(*surface, curves, samples, options);
          std::fprintf(stderr, "vfix: %s\n", format_update_line(r).c_str());
          return r;
        },
        error);
  };
}

void Session::save_models() {
  std::error_code ec;
  std::filesystem::create_directories(o_.save_models, ec);
  for (const reg::ModelUpdateReport& r : report_.updates) {
    // A refused update left the a-priori model live: nothing of it to save.
    if (r.ok && !r.swapped)
      std::fprintf(stderr, "vfix run: --save-models: update(%s) was refused (untrustworthy); not saved\n",
                   r.surface.c_str());
    if (!r.ok || !r.swapped) continue;
    const model::ModelLibrary& lib = current_->scene->models();
    if (const model::Model* m = lib.find(r.surface); m && m->surface_now()) {
      const geometry::ClosestMesh& cm = *m->surface_now()->mesh;
      geometry::TriangleMesh mesh;
      mesh.vertices = cm.vertices();
      mesh.triangles = cm.triangles();
      std::string why;
      if (!geometry::write_mesh(o_.save_models / (r.surface + ".ply"), mesh, 1e-3, &why))
        std::fprintf(stderr, "vfix run: --save-models: %s\n", why.c_str());
    }
    for (const std::string& c : r.curves) {
      const model::Model* m = lib.find(c);
      if (m == nullptr || m->curve_now() == nullptr) continue;
      const std::filesystem::path p = o_.save_models / (c + ".csv");
      const std::string text =
          "# " + c + " after update(" + r.surface + "), mm\n" +
          geometry::format_curve_csv(m->curve_now()->curve.vertices(), geometry::kMillimetres);
      // An existing FIFO or device in DIR is refused, not opened (it could
      // block).
      FileError fe;
      const FileDescriptor out = open_output_file(p, &fe);
      if (!out || !write_all(out.get(), text.data(), text.size(), &fe))
        std::fprintf(stderr, "vfix run: --save-models: %s: %s\n", p.c_str(), fe.message.c_str());
    }
  }
}

}  // namespace

bool has_update(const SceneSpec& spec) {
  for (const RuleSpec& r : spec.rules)
    for (const Action& a : r.actions)
      if (std::holds_alternative<UpdateAction>(a)) return true;
  return false;
}

int run_session(plugin::Registry& registry, SceneSpec spec, SessionOptions options) {
  Session session(registry, std::move(options));
  return session.run(std::move(spec));
}

}  // namespace vfix::cli
