// vfix study run STUDY [--out DIR] [--seed N] [--resume] [--subject ID] [--conditions A,B]
//                      [--simulate] [--plugins DIR]
// vfix study trial DIR K       (internal: one trial, in a child process)
//
// A study (docs/study.md): the script's `study` statement is its design,
// the scene it includes is the trial. `run` compiles it once, runs the
// exploration once when a condition takes the explored models, then each
// trial of the counterbalanced order in a child process of its own (`vfix
// study trial`), so that a trial that crashes or is killed ends that trial
// and not the study. The parent keeps DIR/study.json, rewritten by atomic
// rename after each trial; the child writes its trial's sidecar (`running`
// first, its result by atomic rename at the end) and its bag.
//
// The child recomputes the design from the script and the run's seed (a
// pure function, scene/study_design.hpp), edits the compiled scene (start
// mode, explored models, the subject's parameters and the trial's seeds on
// sim_master) and runs it in simulated time with the trial monitor
// (scene/trial_monitor.hpp) deciding its start and end on the haptic thread.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cinttypes>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/plugin_env.hpp"
#include "cli/run_session.hpp"
#include "cli/scene_check.hpp"
#include "cli/sha256.hpp"
#include "cli/study_text.hpp"
#include "core/json_writer.hpp"
#include "core/regular_file.hpp"
#include "core/version.hpp"
#include "dsl/compile.hpp"
#include "plugin/registry.hpp"
#include "scene/study_design.hpp"

namespace vfix::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr const char* kStudyFormat = "vfix.study/1";
constexpr const char* kTrialFormat = "vfix.trial/1";

std::atomic<bool> g_interrupted{false};
extern "C" void on_study_interrupt(int) { g_interrupted.store(true); }

std::string trial_stem(uint32_t index) {
  char b[16];
  std::snprintf(b, sizeof b, "%03u", index);
  return b;
}

bool read_text(const fs::path& p, std::string& out) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  out = s.str();
  return true;
}

// Written to a sibling temporary and renamed over `p`: a reader sees the old
// file or the new one, never half of one.
bool write_atomic(const fs::path& p, const std::string& text, std::string* why) {
  const fs::path tmp = p.string() + ".tmp";
  FileError fe;
  {
    const FileDescriptor out = open_output_file(tmp, &fe);
    if (!out || !write_all(out.get(), text.data(), text.size(), &fe)) {
      *why = tmp.string() + ": " + fe.message;
      return false;
    }
    ::fsync(out.get());
  }
  std::error_code ec;
  fs::rename(tmp, p, ec);
  if (ec) {
    *why = p.string() + ": " + ec.message();
    return false;
  }
  return true;
}

// What a run and its children share: the script compiled, its design.
struct Loaded {
  Registry registry;
  SceneSpec scene;
  StudySpec study;
  StudyDesign design;
  std::string sha256;
};

bool load_study(const fs::path& script, const std::vector<std::string>& plugin_dirs, bool simulate,
                std::optional<uint64_t> seed, Loaded& out, const char* who) {
  load_plugins(out.registry, plugin_dirs, dsl::needed_plugin_dirs(script));
  print_refusals(out.registry);
  dsl::CompileResult r = dsl::compile_file(script, out.registry);
  if (!r.diagnostics.empty()) std::fprintf(stderr, "%s", r.render().c_str());
  if (!r.ok()) return false;
  if (!r.study) {
    std::fprintf(stderr, "vfix %s: %s has no study: study NAME = study(...) (docs/dsl.md, Studies)\n",
                 who, script.c_str());
    return false;
  }
  out.scene = std::move(*r.spec);
  out.study = std::move(*r.study);
  if (simulate) use_simulated_devices(out.scene);
  out.design = make_design(out.study, seed.value_or(out.study.seed));
  // The script and every file it includes, in include order.
  std::string all;
  for (const fs::path& p : out.scene.sources) {
    std::string text;
    if (read_text(p, text)) all += text;
  }
  out.sha256 = sha256_hex(all);
  return true;
}

void set_param(PluginSpec& p, const std::string& name, uint32_t type, double number) {
  for (ParamValue& v : p.params)
    if (v.name == name) {
      v.type = type;
      v.number = number;
      return;
    }
  ParamValue v;
  v.name = name;
  v.type = type;
  v.number = number;
  p.params.push_back(std::move(v));
}

bool has_param(const Registry& reg, const std::string& plugin, const char* name) {
  const plugin::PluginEntry* e = reg.find(VFIX_KIND_DEVICE, plugin);
  if (e == nullptr) return false;
  for (uint32_t i = 0; i < e->desc->param_count; ++i)
    if (std::strcmp(e->desc->params[i].name, name) == 0) return true;
  return false;
}

// The file the condition's fixture curve comes from ("" without one).
std::string fixture_curve_file(const Loaded& L, const ConditionSpec& c, const fs::path& explored) {
  const std::string curve = mode_fixture_curve(L.scene, c.mode, &L.registry);
  if (curve.empty()) return {};
  if (c.explored && !explored.empty()) {
    const fs::path p = explored / (curve + ".csv");
    std::error_code ec;
    if (fs::exists(p, ec)) return fs::absolute(p, ec).string();
  }
  for (const CurveSpec& cs : L.scene.curves)
    if (cs.name == curve) return cs.source.path.string();
  return curve;
}

// --------------------------------------------------------------- manifest

struct TrialState {
  std::string status = "pending";
};

std::string manifest_json(const Loaded& L, const fs::path& script, bool simulate,
                          const fs::path& explored, const std::vector<TrialState>& states) {
  const StudySpec& st = L.study;
  JsonWriter w;
  w.begin_object();
  w.field("format", kStudyFormat).field("study", st.name).field("script", script.string());
  w.field("script_sha256", L.sha256).field("vfix_version", version());
  w.field("seed", L.design.run_seed);
  w.field("operator", st.person() ? std::string("person") : st.population->name);
  w.field("population_frozen", st.person() ? std::string() : st.population->frozen);
  w.field("truth", st.truth_file.string());
  if (!st.truth_exact_file.empty()) w.field("truth_exact", st.truth_exact_file.string());
  // What a trial is, for the analysis's recount of the laps.
  w.field("laps", st.laps).field("end_zone", st.end_zone_m).field("time_limit", st.time_limit_s);
  // For the trial children (docs/study.md, "Running a study").
  w.field("simulate", simulate).field("explored_models", explored.string());
  w.key("conditions").begin_array();
  for (const ConditionSpec& c : st.conditions)
    w.begin_object()
        .field("name", c.name)
        .field("mode", c.mode)
        .field("fixture_curve", fixture_curve_file(L, c, explored))
        .end_object();
  w.end_array();
  w.key("subjects").begin_array();
  for (const DesignSubject& s : L.design.subjects) {
    w.begin_object().field("id", s.id);
    w.key("order").begin_array();
    for (const uint32_t c : s.order) w.value(st.conditions[c].name);
    w.end_array();
    w.key("params").begin_object();
    for (const auto& [name, v] : s.params) w.field(name, v);
    w.end_object().end_object();
  }
  w.end_array();
  w.key("trials").begin_array();
  for (const DesignTrial& t : L.design.trials)
    w.begin_object()
        .field("index", t.index)
        .field("subject", L.design.subjects[t.subject].id)
        .field("condition", st.conditions[t.condition].name)
        .field("trial", t.trial)
        .field("order_position", t.order_position)
        .field("seed", t.seed)
        .field("status", states[t.index].status)
        .field("sidecar", "trials/" + trial_stem(t.index) + ".json")
        .end_object();
  w.end_array();
  w.end_object();
  return w.str() + "\n";
}

// --------------------------------------------------------------- the trial (child)

struct SidecarResult {
  std::string status;
  TrialEnd end = TrialEnd::kNone;
  double t_start = 0, t_end = 0;
  uint32_t laps = 0;
};

std::string sidecar_json(const Loaded& L, const DesignTrial& t, const fs::path& explored,
                         const SidecarResult& r) {
  const StudySpec& st = L.study;
  const ConditionSpec& c = st.conditions[t.condition];
  const DesignSubject& s = L.design.subjects[t.subject];
  JsonWriter w;
  w.begin_object();
  w.field("format", kTrialFormat).field("study", st.name).field("subject", s.id);
  w.field("condition", c.name).field("trial", t.trial).field("order_position", t.order_position);
  w.field("seed", t.seed).field("status", r.status).field("ended_by", trial_end_name(r.end));
  w.field("t_start", r.t_start).field("t_end", r.t_end).field("laps", r.laps);
  w.field("fixture_curve", fixture_curve_file(L, c, explored));
  w.field("bag", trial_stem(t.index) + ".bag");
  w.key("operator_params").begin_object();
  for (const auto& [name, v] : s.params) w.field(name, v);
  w.end_object();
  w.end_object();
  return w.str() + "\n";
}

// Enter on the experimenter's terminal, counted for the monitor; polled so
// that the thread ends with the trial.
void read_keys(std::atomic<uint32_t>& keys, const std::atomic<bool>& stop) {
  char buf[256];
  while (!stop.load()) {
    pollfd p{STDIN_FILENO, POLLIN, 0};
    const int n = ::poll(&p, 1, 100);
    if (n <= 0) continue;
    const ssize_t got = ::read(STDIN_FILENO, buf, sizeof buf);
    if (got <= 0) return;  // no terminal (EOF): Enter cannot be pressed
    for (ssize_t i = 0; i < got; ++i)
      if (buf[i] == '\n') keys.fetch_add(1);
  }
}

int study_trial(int argc, char** argv) {
  const std::vector<OptionSpec> specs = {
      {"plugins", true, true, "also scan DIR for plugins"},
      {"help", false, false, "show this help"},
  };
  std::string error;
  auto args = Args::parse(argc, argv, 3, specs, &error);
  if (!args || args->positional().size() != 2) {
    std::fprintf(stderr, "vfix study trial: %s\n",
                 !args ? error.c_str() : "usage: vfix study trial DIR K (internal, used by run)");
    return 2;
  }
  const fs::path dir = args->positional()[0];
  const std::string k_text = args->positional()[1];
  char* end = nullptr;
  const unsigned long k = std::strtoul(k_text.c_str(), &end, 10);
  if (k_text.empty() || *end != '\0') {
    std::fprintf(stderr, "vfix study trial: K '%s' is not a trial index\n", k_text.c_str());
    return 2;
  }
  std::string text;
  if (!read_text(dir / "study.json", text)) {
    std::fprintf(stderr, "vfix study trial: cannot read %s\n", (dir / "study.json").c_str());
    return 1;
  }
  nlohmann::json m = nlohmann::json::parse(text, nullptr, false);
  if (m.is_discarded() || m.value("format", "") != kStudyFormat) {
    std::fprintf(stderr, "vfix study trial: %s is not a %s manifest\n",
                 (dir / "study.json").c_str(), kStudyFormat);
    return 1;
  }
  const fs::path script = m.value("script", "");
  const bool simulate = m.value("simulate", false);
  const fs::path explored = m.value("explored_models", "");
  Loaded L;
  if (!load_study(script, args->values("plugins"), simulate, m.value("seed", uint64_t{0}), L,
                  "study trial"))
    return 1;
  if (L.sha256 != m.value("script_sha256", "")) {
    std::fprintf(stderr, "vfix study trial: %s changed since the study began (sha256 differs)\n",
                 script.c_str());
    return 1;
  }
  if (k >= L.design.trials.size()) {
    std::fprintf(stderr, "vfix study trial: no trial %lu (the design has %zu)\n", k,
                 L.design.trials.size());
    return 2;
  }
  const DesignTrial& t = L.design.trials[k];
  const StudySpec& st = L.study;
  const ConditionSpec& c = st.conditions[t.condition];
  const DesignSubject& subject = L.design.subjects[t.subject];

  // The trial's scene.
  SceneSpec scene = L.scene;
  scene.start_mode = c.mode;
  if (c.explored) {
    if (explored.empty() || use_explored(scene, explored).empty()) {
      std::fprintf(stderr, "vfix study trial: condition %s takes the explored models, and %s holds "
                           "none\n", c.name.c_str(), explored.c_str());
      return 1;
    }
  }
  if (!st.person()) {
    if (!scene.master || scene.master->plugin.plugin != "sim_master") {
      std::fprintf(stderr, "vfix study trial: a simulated subject needs sim_master as the master "
                           "(the scene's is %s)\n",
                   scene.master ? scene.master->plugin.plugin.c_str() : "missing");
      return 1;
    }
    PluginSpec& master = scene.master->plugin;
    for (std::size_t i = 0; i < subject.params.size(); ++i)
      set_param(master, subject.params[i].first, st.population->params[i].type,
                subject.params[i].second);
    // The seed parameters take 32 bits.
    const double seed = static_cast<double>(t.seed & 0xffffffffu);
    set_param(master, "seed", VFIX_PARAM_INT, seed);
    if (!st.start.pedal && has_param(L.registry, master.plugin, "start_at"))
      set_param(master, "start_at", VFIX_PARAM_REAL, st.start.at_s);
    // The operator model (trajectory "follow") does the study's laps. Its
    // own end_zone is not the study's: the operator turns where it *sees*
    // itself near an end, the monitor judges the true position, and a view
    // offset of a few mm lies between the two (docs/study.md).
    if (has_param(L.registry, master.plugin, "laps"))
      set_param(master, "laps", VFIX_PARAM_INT, st.laps);
    if (scene.slave && has_param(L.registry, scene.slave->plugin.plugin, "seed"))
      set_param(scene.slave->plugin, "seed", VFIX_PARAM_INT,
                static_cast<double>((t.seed >> 32) & 0xffffffffu));
  }

  const fs::path trials = dir / "trials";
  const fs::path sidecar = trials / (trial_stem(t.index) + ".json");
  const fs::path bag = trials / (trial_stem(t.index) + ".bag");
  std::error_code ec;
  fs::remove(bag, ec);  // a re-run (--resume) starts its bag afresh
  SidecarResult r;
  r.status = "running";
  if (!write_atomic(sidecar, sidecar_json(L, t, explored, r), &error)) {
    std::fprintf(stderr, "vfix study trial: %s\n", error.c_str());
    return 1;
  }

  SessionOptions o;
  o.script = script;
  o.simulate = simulate;
  o.loop.rate_hz = scene.rate_hz;
  if (st.person()) {
    o.loop.rt.fifo = true;  // asked for, refused politely without CAP_SYS_NICE
    o.loop.rt.lock_memory = true;
  } else {
    o.loop.sim_time = true;
    // A backstop only: the monitor ends every trial by its time limit.
    o.loop.seconds = st.start.at_s + st.time_limit_s + 10;  // covers the 0.25 s tail
  }
  o.record_trial = bag;
  TrialOutcome outcome;
  std::atomic<uint32_t> keys{0};
  SessionTrial trial;
  trial.truth = st.truth;
  trial.rule.laps = st.laps;
  trial.rule.end_zone_m = st.end_zone_m;
  trial.rule.time_limit_s = st.time_limit_s;
  trial.rule.start_on_button = st.start.pedal;
  trial.rule.start_at_s = st.start.at_s;
  trial.rule.start_bit = st.start.bit;
  trial.rule.stop_on_second_press = st.person();
  // The recording runs a quarter second past the end (trial_monitor.hpp).
  trial.rule.stop_after_s = 0.25;
  trial.out = &outcome;
  trial.keys = &keys;
  o.trial = trial;
  std::atomic<bool> stop_keys{false};
  std::thread key_thread;
  if (st.person()) key_thread = std::thread(read_keys, std::ref(keys), std::cref(stop_keys));
  const int rc = run_session(L.registry, std::move(scene), std::move(o));
  stop_keys.store(true);
  if (key_thread.joinable()) key_thread.join();

  r.end = outcome.end;
  r.t_start = outcome.t_start;
  r.t_end = outcome.t_end;
  r.laps = outcome.laps;
  r.status = rc == 0 && outcome.ran && outcome.end != TrialEnd::kNone ? "done" : "failed";
  if (!write_atomic(sidecar, sidecar_json(L, t, explored, r), &error)) {
    std::fprintf(stderr, "vfix study trial: %s\n", error.c_str());
    return 1;
  }
  std::fprintf(stderr, "vfix study trial %03lu: %s, ended by %s at %.3f s (%u laps)\n", k,
               r.status.c_str(), trial_end_name(r.end), r.t_end, r.laps);
  return r.status == "done" ? 0 : 1;
}

// --------------------------------------------------------------- the run (parent)

fs::path self_exe() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path("vfix") : p;
}

// Runs `args` (argv[0] is the executable) with stderr to `log` and stdout
// to `out` (or `log` too; stdin inherited: a person's Enter). The exit
// status as waitpid gives it.
int run_child(const std::vector<std::string>& args, const fs::path& log, const fs::path& out = {}) {
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    const int fo = out.empty() ? fd : ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fo >= 0) ::dup2(fo, STDOUT_FILENO);
    if (fd >= 0) ::dup2(fd, STDERR_FILENO);
    std::vector<char*> av;
    for (const std::string& a : args) av.push_back(const_cast<char*>(a.c_str()));
    av.push_back(nullptr);
    ::execv(av[0], av.data());
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

std::string exit_text(int status) {
  if (WIFEXITED(status)) return "exit " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    const char* name = sigabbrev_np(WTERMSIG(status));
    return "signal " + std::to_string(WTERMSIG(status)) + (name ? std::string(" (SIG") + name + ")" : "");
  }
  return "status " + std::to_string(status);
}

std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (const char ch : s) {
    if (ch == ',') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  out.push_back(cur);
  return out;
}

int study_run(int argc, char** argv) {
  const std::vector<OptionSpec> specs = {
      {"out", true, false, "the study's directory (default: ./<study>-<seed>)"},
      {"seed", true, false, "the run's seed (default: the study's seed:)"},
      {"resume", false, false, "continue in DIR: trials whose sidecar says done are skipped"},
      {"subject", true, false, "run only this subject's trials (S1, S2, ...: [A-Za-z0-9_-]{1,16})"},
      {"conditions", true, false, "run only these conditions (names, comma-separated)"},
      {"simulate", false, false, "run the scene's `simulate` stand-ins in place of its devices"},
      {"plugins", true, true, "also scan DIR for plugins"},
      {"help", false, false, "show this help"},
  };
  std::string error;
  auto args = Args::parse(argc, argv, 3, specs, &error);
  auto fail_usage = [&](const std::string& why) {
    std::fprintf(stderr, "vfix study run: %s\n", why.c_str());
    return 2;
  };
  if (!args) return fail_usage(error);
  if (args->flag("help")) {
    std::printf("%s", usage("study run", "STUDY.vfx [options]", specs).c_str());
    return 0;
  }
  if (args->positional().size() != 1) return fail_usage("which study? (vfix study run STUDY.vfx)");
  const fs::path script = args->positional().front();
  std::optional<uint64_t> seed;
  if (auto s = args->number("seed", 0, 4294967295.0, &error)) seed = static_cast<uint64_t>(*s);
  if (!error.empty()) return fail_usage(error);
  const std::optional<std::string> subject = args->value("subject");
  if (subject && !valid_subject_id(*subject))
    return fail_usage("--subject '" + *subject +
                      "': a subject id is 1 to 16 letters, digits, '_' or '-' (an id, not a name)");
  const bool simulate = args->flag("simulate");
  const bool resume = args->flag("resume");

  Loaded L;
  if (!load_study(script, args->values("plugins"), simulate, seed, L, "study run")) return 1;
  const StudySpec& st = L.study;

  // Which trials this run does.
  std::vector<bool> chosen_condition(st.conditions.size(), true);
  if (auto list = args->value("conditions")) {
    chosen_condition.assign(st.conditions.size(), false);
    for (const std::string& name : split_commas(*list)) {
      bool found = false;
      for (std::size_t i = 0; i < st.conditions.size(); ++i)
        if (st.conditions[i].name == name) chosen_condition[i] = found = true;
      if (!found) return fail_usage("--conditions: the study has no condition '" + name + "'");
    }
  }
  bool subject_found = !subject;
  for (const DesignSubject& s : L.design.subjects) subject_found = subject_found || s.id == *subject;
  if (!subject_found)
    return fail_usage("--subject " + *subject + ": the design's subjects are S1 to S" +
                      std::to_string(L.design.subjects.size()));

  // Calibrate before you look: a simulated operator runs a condition with a
  // curve fixture only on a frozen population.
  if (!st.person() && st.population->frozen.empty()) {
    std::vector<std::string> refused;
    for (std::size_t i = 0; i < st.conditions.size(); ++i)
      if (chosen_condition[i] && !mode_fixture_curve(L.scene, st.conditions[i].mode, &L.registry).empty())
        refused.push_back(st.conditions[i].name);
    if (!refused.empty()) {
      std::string names;
      for (const std::string& n : refused) names += (names.empty() ? "" : ", ") + n;
      std::fprintf(stderr,
                   "vfix study run: refused: condition%s %s %s a curve fixture, and the population "
                   "'%s' is not frozen (frozen: \"\"). The simulated operator must be calibrated "
                   "on the no-fixture condition and frozen before any fixture condition runs "
                   "(docs/operator.md), so that the fixture's effect is a prediction. Run the "
                   "others with --conditions.\n",
                   refused.size() == 1 ? "" : "s", names.c_str(),
                   refused.size() == 1 ? "has" : "have", st.population->name.c_str());
      return 1;
    }
  }

  const fs::path dir = args->value("out").value_or(st.name + "-" + std::to_string(L.design.run_seed));
  std::error_code ec;
  const fs::path manifest = dir / "study.json";
  std::vector<TrialState> states(L.design.trials.size());
  if (fs::exists(manifest, ec)) {
    if (!resume) {
      std::fprintf(stderr, "vfix study run: %s exists: --resume continues it, or choose another --out\n",
                   manifest.c_str());
      return 1;
    }
    std::string text;
    read_text(manifest, text);
    const nlohmann::json m = nlohmann::json::parse(text, nullptr, false);
    if (m.is_discarded() || m.value("script_sha256", "") != L.sha256 ||
        m.value("seed", uint64_t{0}) != L.design.run_seed) {
      std::fprintf(stderr, "vfix study run: --resume: %s is of another script or seed (the script's "
                           "sha256 or the seed differs); choose another --out\n",
                   manifest.c_str());
      return 1;
    }
    // The sidecars say what is done (the manifest may predate a crash).
    for (std::size_t i = 0; i < states.size(); ++i) {
      std::string side;
      if (!read_text(dir / "trials" / (trial_stem(static_cast<uint32_t>(i)) + ".json"), side)) continue;
      const nlohmann::json j = nlohmann::json::parse(side, nullptr, false);
      if (j.is_discarded()) continue;
      const std::string s = j.value("status", "");
      states[i].status = s == "running" ? "failed" : s;  // a running sidecar nobody runs: killed
    }
  }
  fs::create_directories(dir / "trials", ec);
  if (ec) {
    std::fprintf(stderr, "vfix study run: %s: %s\n", (dir / "trials").c_str(), ec.message().c_str());
    return 1;
  }

  // The exploration, once, when a condition takes its models.
  bool needs_explored = false;
  for (std::size_t i = 0; i < st.conditions.size(); ++i)
    needs_explored = needs_explored || (chosen_condition[i] && st.conditions[i].explored);
  fs::path explored;
  if (needs_explored && !st.models_from.empty()) explored = st.models_from;
  if (needs_explored && !st.explore.empty()) {
    explored = fs::absolute(dir / "explore", ec);
    fs::create_directories(explored, ec);
    const bool have = fs::exists(explored / "report.json", ec) && !use_explored(L.scene, explored).empty();
    if (!(resume && have)) {
      std::fprintf(stderr, "vfix study run: exploring with %s\n", st.explore.c_str());
      std::vector<std::string> cmd = {self_exe().string(), "run", st.explore.string(), "--sim-time",
                                      "--json", "--save-models", explored.string(), "--record",
                                      (explored / "explore.bag").string()};
      if (simulate) cmd.push_back("--simulate");
      // stdout is the JSON report, stderr the log.
      const int status = run_child(cmd, explored / "explore.log", explored / "report.json");
      if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || use_explored(L.scene, explored).empty()) {
        std::fprintf(stderr, "vfix study run: the exploration failed (%s) or saved no model; see %s\n",
                     exit_text(status).c_str(), (explored / "explore.log").c_str());
        return 1;
      }
    }
  }

  auto save_manifest = [&] {
    std::string why;
    if (!write_atomic(manifest, manifest_json(L, script, simulate, explored, states), &why))
      std::fprintf(stderr, "vfix study run: %s\n", why.c_str());
  };
  save_manifest();
  std::fprintf(stderr, "%s", format_study_text(st, L.design, L.scene, &L.registry).c_str());

  std::signal(SIGINT, on_study_interrupt);
  std::signal(SIGTERM, on_study_interrupt);
  const auto started = Clock::now();
  uint32_t done = 0, failed = 0, skipped = 0;
  const uint32_t per_subject = st.trials * static_cast<uint32_t>(st.conditions.size());
  for (const DesignTrial& t : L.design.trials) {
    if (g_interrupted.load()) break;
    if (!chosen_condition[t.condition]) continue;
    if (subject && L.design.subjects[t.subject].id != *subject) continue;
    if (states[t.index].status == "done") {
      ++skipped;
      continue;
    }
    if (st.person()) {
      std::printf("\nsubject %s \u00b7 trial %u/%u \u00b7 condition %s\n"
                  "Put the tool at the start, then press the %s pedal (or Enter).\n",
                  L.design.subjects[t.subject].id.c_str(), t.order_position + 1, per_subject,
                  condition_letter(t.condition).c_str(), st.start.name.c_str());
      std::fflush(stdout);
    }
    states[t.index].status = "running";
    save_manifest();
    std::vector<std::string> cmd = {self_exe().string(), "study", "trial", dir.string(),
                                    std::to_string(t.index)};
    for (const std::string& p : args->values("plugins")) {
      cmd.push_back("--plugins");
      cmd.push_back(p);
    }
    const int status = run_child(cmd, dir / "trials" / (trial_stem(t.index) + ".log"));
    std::string side;
    std::string outcome = "failed";
    if (read_text(dir / "trials" / (trial_stem(t.index) + ".json"), side)) {
      const nlohmann::json j = nlohmann::json::parse(side, nullptr, false);
      if (!j.is_discarded() && j.value("status", "") == "done" && WIFEXITED(status) &&
          WEXITSTATUS(status) == 0)
        outcome = "done";
    }
    states[t.index].status = outcome;
    save_manifest();
    if (outcome == "done") {
      ++done;
    } else {
      ++failed;
      std::fprintf(stderr, "vfix study run: trial %03u failed (%s); see %s; the study goes on\n",
                   t.index, exit_text(status).c_str(),
                   (dir / "trials" / (trial_stem(t.index) + ".log")).c_str());
    }
    std::fprintf(stderr, "vfix study run: trial %03u %s %s #%u: %s\n", t.index,
                 L.design.subjects[t.subject].id.c_str(), st.conditions[t.condition].name.c_str(),
                 t.trial, outcome.c_str());
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  const double wall = std::chrono::duration<double>(Clock::now() - started).count();
  std::printf("study %s: %u done, %u failed, %u skipped (done before) in %.1f s wall; %s\n",
              st.name.c_str(), done, failed, skipped, wall, manifest.c_str());
  if (g_interrupted.load()) {
    std::fprintf(stderr, "vfix study run: interrupted; --resume continues\n");
    return 130;
  }
  return failed == 0 ? 0 : 1;
}

}  // namespace

int cmd_study(int argc, char** argv) {
  const std::string sub = argc > 2 ? argv[2] : "";
  if (sub == "run") return study_run(argc, argv);
  if (sub == "trial") return study_trial(argc, argv);
  if (sub == "analyse") return cmd_study_analyse(argc, argv);
  std::fprintf(sub == "help" || sub == "--help" ? stdout : stderr,
               "usage: vfix study run STUDY.vfx [--out DIR] [--seed N] [--resume] [--subject ID] "
               "[--conditions A,B] [--simulate]\n"
               "       vfix study analyse DIR [--json] [--out DIR] [--compare DIR2 ...]\n"
               "       vfix study trial DIR K   (internal: one trial, as run starts it)\n");
  return sub == "help" || sub == "--help" ? 0 : 2;
}

}  // namespace vfix::cli
