#include "view/live_view.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <optional>

#include <nlohmann/json.hpp>

#include "model/model.hpp"
#include "model/model_library.hpp"
#include "plugin/search_path.hpp"
#include "scene/mode_set.hpp"
#include "scene/scene_build.hpp"
#include "scene/telemetry.hpp"
#include "view/access.hpp"

namespace vfix::view {

bool parse_view_address(const std::string& text, std::string* host, uint16_t* port,
                        std::string* error) {
  *host = "127.0.0.1";
  *port = 8765;
  if (text.empty()) return true;
  std::string h = text, p;
  if (text.front() == '[') {  // [::1]:8765
    const std::size_t close = text.find(']');
    if (close == std::string::npos) {
      *error = "--view '" + text + "': expected HOST:PORT ([::1]:8765 for IPv6)";
      return false;
    }
    h = text.substr(1, close - 1);
    if (close + 1 < text.size()) {
      if (text[close + 1] != ':') {
        *error = "--view '" + text + "': expected ':' after ']'";
        return false;
      }
      p = text.substr(close + 2);
    }
  } else if (const std::size_t colon = text.rfind(':'); colon != std::string::npos) {
    h = text.substr(0, colon);
    p = text.substr(colon + 1);
  } else if (text.find_first_not_of("0123456789") == std::string::npos) {
    h.clear();
    p = text;
  }
  if (!h.empty()) *host = h;
  if (!p.empty()) {
    char* end = nullptr;
    const long v = std::strtol(p.c_str(), &end, 10);
    if (end == p.c_str() || *end != '\0' || v < 0 || v > 65535) {
      *error = "--view '" + text + "': the port must be a number 0 to 65535 (0: any free one)";
      return false;
    }
    *port = static_cast<uint16_t>(v);
  }
  return true;
}

std::filesystem::path default_web_dir() {
  if (const char* env = std::getenv("VFIX_WEB_DIR"); env != nullptr && *env != '\0') return env;
  const std::filesystem::path bin = plugin::executable_dir();
  if (bin.empty()) return {};
  return bin.parent_path() / "share" / "vfix" / "web";
}

std::unique_ptr<LiveView> LiveView::start(LiveViewOptions options, Telemetry& telemetry,
                                          std::string* error) {
  if (!is_loopback_host(options.server.host) && options.server.token.empty())
    options.server.token = random_token();
  options.hello.read_only = !options.allow_changes;
  if (!(options.rate_hz > 0)) options.rate_hz = 30;
  std::unique_ptr<ViewServer> server = ViewServer::start(options.server, error);
  if (!server) return nullptr;
  server->set_hello(encode_hello(options.hello));
  return std::unique_ptr<LiveView>(new LiveView(std::move(options), telemetry, std::move(server)));
}

namespace {

std::string set_result(const nlohmann::json& id, const std::string& param, bool ok,
                       const std::string& message, bool busy = false) {
  nlohmann::json r = {{"type", "set_result"}, {"ok", ok}, {"message", message}};
  if (!id.is_null()) r["id"] = id;
  if (!param.empty()) r["param"] = param;
  if (busy) r["busy"] = true;
  return r.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace

std::string LiveView::on_message(uint64_t client, const std::string& text) {
  // Page -> server. A parameter change goes to the session's main loop
  // (one at a time) when --view-allow-changes allows it; replay controls
  // mean nothing to a live run; anything else is answered with what was
  // wrong.
  nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("type") || !j["type"].is_string())
    return encode_event(0, "warning", "vfix view: a message that is not a JSON object with a type");
  const std::string type = j["type"].get<std::string>();
  if (type == "set") {
    const nlohmann::json id = j.contains("id") ? j["id"] : nlohmann::json();
    const std::string param =
        j.contains("param") && j["param"].is_string() ? j["param"].get<std::string>() : "";
    if (!o_.allow_changes)
      return set_result(id, param, false,
                        "this view is read-only: start vfix run with --view-allow-changes to "
                        "change parameters from the page");
    if (param.empty() || !j.contains("value") || !j["value"].is_string())
      return set_result(id, param, false,
                        "a set needs \"param\" (INSTANCE.PARAMETER, e.g. on_surface.stiffness) "
                        "and \"value\" (text with its unit, e.g. \"800 N/m\")");
    std::lock_guard<std::mutex> lock(change_mutex_);
    if (change_pending_)
      return set_result(id, param, false,
                        "busy: the change of " + pending_param_ +
                            " is being applied; send this one once it is answered",
                        true);
    change_pending_ = true;
    pending_param_ = param;
    queued_ = ParamChange{client, id.is_null() ? std::string() : id.dump(), param,
                          j["value"].get<std::string>()};
    return {};  // answered by answer_change, after the swap
  }
  if (type == "seek" || type == "play" || type == "pause" || type == "speed") return {};
  return encode_event(0, "warning", "vfix view: unknown message type '" + type + "'");
}

std::optional<ParamChange> LiveView::take_change() {
  std::lock_guard<std::mutex> lock(change_mutex_);
  std::optional<ParamChange> c = std::move(queued_);
  queued_.reset();
  return c;
}

void LiveView::answer_change(const ParamChange& change, bool ok, const std::string& message) {
  const nlohmann::json id =
      change.id_json.empty() ? nlohmann::json() : nlohmann::json::parse(change.id_json, nullptr, false);
  {
    // Free before the answer goes: a page that sends its next change on
    // reading the answer finds the queue empty.
    std::lock_guard<std::mutex> lock(change_mutex_);
    change_pending_ = false;
    pending_param_.clear();
  }
  server_->send_to(change.client, set_result(id.is_discarded() ? nlohmann::json() : id,
                                             change.param, ok, message));
}

void LiveView::set_params(std::vector<InstanceParams> instances) { instances_ = std::move(instances); }

void LiveView::swapped(const SceneGeneration& g, const std::string& text) {
  set_scene(g);
  event(last_t_.load(std::memory_order_relaxed), "update", text);
}

LiveView::LiveView(LiveViewOptions options, Telemetry& telemetry,
                   std::unique_ptr<ViewServer> server)
    : o_(std::move(options)), telemetry_(telemetry), server_(std::move(server)),
      decimator_(std::make_unique<MeshDecimator>(o_.decimate)) {
  // `this` outlives the handler: stop() stops the server's thread first.
  server_->set_client_handler(
      [this](uint64_t client, const std::string& text) { return on_message(client, text); });
  thread_ = std::thread([this] { run(); });
}

LiveView::~LiveView() { stop("stopped"); }

std::string LiveView::url() const {
  // A wildcard bind (0.0.0.0) is printed as given: the user knows which of
  // the machine's addresses the browser reaches it by.
  std::string host = o_.server.host;
  if (host.find(':') != std::string::npos) host = "[" + host + "]";
  std::string u = "http://" + host + ":" + std::to_string(server_->port()) + "/";
  if (!o_.server.token.empty()) u += "?token=" + o_.server.token;
  return u;
}

uint64_t LiveView::model_stamp(const SceneGeneration& g) const {
  uint64_t stamp = 0;
  for (const model::Model* m : g.models().models()) stamp += m->generation();
  return stamp;
}

void LiveView::send_scene(const SceneGeneration& g) {
  // The ready count before the encoding: a mesh made while it runs moves
  // it past this, and the next poll encodes again.
  decimated_seen_ = decimator_->ready_count();
  std::vector<std::string> meshes;
  std::string scene = encode_scene(g, scene_generation_, &meshes, nullptr, decimator_.get(),
                                   &pending_, &instances_, o_.allow_changes);
  server_->set_scene(std::move(scene), std::move(meshes));
}

void LiveView::set_scene(const SceneGeneration& g) {
  scene_ = &g;
  stamp_ = model_stamp(g);
  ++scene_generation_;
  decimated_seen_ = decimator_->ready_count();
  std::vector<std::string> meshes;
  SceneNames names;
  std::string scene = encode_scene(g, scene_generation_, &meshes, &names, decimator_.get(),
                                   &pending_, &instances_, o_.allow_changes, &o_.scan_plans);
  auto find = [&](const std::string& name, int kind) -> const model::Model* {
    const model::Model* m = name.empty() ? nullptr : g.models().find(name);
    return m != nullptr && m->model_kind() == kind ? m : nullptr;
  };
  const model::Model* surface = find(o_.distance_surface, VFIX_MODEL_SURFACE);
  const model::Model* curve = find(o_.distance_curve, VFIX_MODEL_CURVE);
  const model::Model* plan = nullptr;
  std::vector<uint32_t> plan_modes;
  if (const int shown = shown_scan_plan(o_.scan_plans); shown >= 0) {
    const ScanPlanRef& ref = o_.scan_plans[static_cast<std::size_t>(shown)];
    plan = find(ref.curve, VFIX_MODEL_CURVE);
    if (const ModeSet* modes = g.modes())
      for (const std::string& name : ref.modes)
        if (const std::optional<uint32_t> m = modes->find(name)) plan_modes.push_back(*m);
  }
  {
    std::lock_guard<std::mutex> lock(names_mutex_);
    names_ = std::move(names);
    distance_surface_ = surface;
    distance_curve_ = curve;
    surface_cache_ = {};
    curve_cache_ = {};
    scan_plan_ = plan;
    scan_modes_ = std::move(plan_modes);
    scan_cache_ = {};
    ++names_version_;
  }
  server_->set_scene(std::move(scene), std::move(meshes));
}

void LiveView::poll_scene(const SceneGeneration& g) {
  if (&g != scene_) {
    set_scene(g);
    event(last_t_.load(std::memory_order_relaxed), "update", "the script was reloaded: a new scene");
  } else if (model_stamp(g) != stamp_) {
    set_scene(g);
    event(last_t_.load(std::memory_order_relaxed), "update",
          "a model was updated: the scene is sent again (generation " +
              std::to_string(scene_generation_) + ")");
  } else if (pending_ && decimator_->ready_count() != decimated_seen_) {
    // A decimated mesh is ready: the same scene generation again, now
    // with its binary message (the page replaces, not ghosts, a mesh of
    // the same generation).
    send_scene(g);
  }
}

void LiveView::contact(double t, const Vec3& p_W, const Vec3& n_W, double f_N) {
  std::lock_guard<std::mutex> lock(names_mutex_);
  if (t < last_contact_t_ + 0.005 && t >= last_contact_t_) return;
  if (contacts_.size() >= 64) return;
  last_contact_t_ = t;
  contacts_.push_back({p_W, n_W, f_N});
}

void LiveView::event(double t, const std::string& kind, const std::string& text) {
  server_->broadcast(encode_event(t, kind, text));
}

void LiveView::run() {
  using Clock = std::chrono::steady_clock;
  // Sampled at several times the frame rate (at most the loop's), so that a
  // frame's min and max see more than its last tick.
  const double sample_hz = std::min(std::max(o_.rate_hz * 8, o_.rate_hz), 1000.0);
  const auto sample_period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(1.0 / sample_hz));
  const auto frame_period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(1.0 / o_.rate_hz));
  auto sample = std::make_unique<TelemetrySample>();
  SceneNames names;
  uint64_t names_version = 0;
  FrameStats stats;
  uint64_t last_tick = ~0ull;
  uint32_t last_mode = ~0u;
  bool have = false;
  uint64_t sent_tick = ~0ull;
  // `keep`: the final frame goes as a kept message, never dropped for a
  // full queue (it carries no "dropped" count then).
  auto send_frame = [&](bool keep) {
    // The distances at the frame's tick: two closest-point queries per
    // frame on this thread (never the haptic thread's), under the lock
    // that set_scene takes to change the models.
    const double p[3] = {sample->master_p_W.x(), sample->master_p_W.y(), sample->master_p_W.z()};
    {
      std::lock_guard<std::mutex> lock(names_mutex_);
      if (distance_surface_ != nullptr) {
        vfix_surface_point sp{};
        sp.struct_size = sizeof sp;
        if (distance_surface_->closest_surface(p, &surface_cache_, &sp) == 0)
          stats.surface = sp.signed_distance;
      }
      if (distance_curve_ != nullptr) {
        vfix_curve_point cp{};
        cp.struct_size = sizeof cp;
        if (distance_curve_->closest_curve(p, &curve_cache_, &cp) == 0) stats.path = cp.distance;
      }
      if (scan_plan_ != nullptr && sample->has_slave &&
          std::find(scan_modes_.begin(), scan_modes_.end(), sample->mode) != scan_modes_.end())
        scan_progress(*scan_plan_, sample->slave_p_W, &scan_cache_, &stats);
    }
    if (keep)
      server_->broadcast(encode_frame(*sample, stats, names));
    else
      server_->broadcast_frame(encode_frame(*sample, stats, names));
    frames_.fetch_add(1, std::memory_order_relaxed);
    sent_tick = sample->tick;
    last_tick_.store(sample->tick, std::memory_order_relaxed);
    last_t_.store(sample->t, std::memory_order_relaxed);
    last_master_f_.store(sample->master_f_W.norm(), std::memory_order_relaxed);
    stats = FrameStats{};
  };
  auto next_frame = Clock::now() + frame_period;
  auto next_sample = Clock::now();
  // Frames dropped for a page: a warning once per episode (a rise after
  // 5 s without one), in the report's words, looked at 4 times a second.
  auto next_drop_look = Clock::now();
  uint64_t dropped_before = 0;
  Clock::time_point last_drop{};
  bool dropping = false;
  auto look_at_drops = [&] {
    const ViewServerStats st = server_->stats();
    if (st.frames_dropped <= dropped_before) return;
    dropped_before = st.frames_dropped;
    const auto now = Clock::now();
    const bool fresh = !dropping || now - last_drop > std::chrono::seconds(5);
    dropping = true;
    last_drop = now;
    if (fresh)
      server_->broadcast(encode_event(
          sample->t, "warning",
          "view: " + std::to_string(st.frames_dropped) + " frames dropped (at most " +
              std::to_string(st.max_client_dropped) +
              " for one client): a page is slower than the frame rate (a hidden tab, a "
              "loaded machine; --view-rate sets it)"));
  };
  while (!stop_.load(std::memory_order_acquire)) {
    if (telemetry_.latest(*sample, Telemetry::kView) && sample->tick != last_tick) {
      last_tick = sample->tick;
      const double f = sample->master_f_W.norm();
      if (stats.samples == 0) stats.f_min = stats.f_max = f;
      stats.f_min = std::min(stats.f_min, f);
      stats.f_max = std::max(stats.f_max, f);
      ++stats.samples;
      have = true;
    }
    if (Clock::now() >= next_frame) {
      next_frame += frame_period;
      if (Clock::now() > next_frame) next_frame = Clock::now() + frame_period;  // fell behind
      std::vector<Contact> contacts;
      {
        std::lock_guard<std::mutex> lock(names_mutex_);
        if (names_version_ != names_version) {
          names = names_;
          names_version = names_version_;
        }
        contacts.swap(contacts_);
      }
      if (!contacts.empty()) {
        nlohmann::json pts = nlohmann::json::array();
        for (const Contact& c : contacts)
          pts.push_back({{"p", {c.p.x(), c.p.y(), c.p.z()}},
                         {"n", {c.n.x(), c.n.y(), c.n.z()}},
                         {"f", c.f}});
        server_->broadcast(nlohmann::json{{"type", "contacts"}, {"points", std::move(pts)}}.dump(
            -1, ' ', false, nlohmann::json::error_handler_t::replace));
      }
      if (have) {
        if (sample->mode != last_mode) {
          if (last_mode != ~0u || sample->mode < names.modes.size()) {
            auto name = [&](uint32_t m) {
              return m < names.modes.size() ? names.modes[m] : std::string("none");
            };
            server_->broadcast(encode_event(sample->t, "mode",
                                            last_mode == ~0u ? name(sample->mode)
                                                             : name(last_mode) + " -> " +
                                                                   name(sample->mode)));
          }
          last_mode = sample->mode;
        }
        send_frame(false);
      }
      if (Clock::now() >= next_drop_look) {
        next_drop_look = Clock::now() + std::chrono::milliseconds(250);
        look_at_drops();
      }
    }
    next_sample += sample_period;
    const auto now = Clock::now();
    if (next_sample < now) next_sample = now;
    std::this_thread::sleep_until(std::min(next_sample, next_frame));
  }
  // The final tick (stop() comes after the loop ended), so that the page
  // ends on the run's final state, the report's view.last_frame.
  if (telemetry_.latest(*sample, Telemetry::kView) && sample->tick != sent_tick) {
    if (sample->tick != last_tick) {
      const double f = sample->master_f_W.norm();
      if (stats.samples == 0) stats.f_min = stats.f_max = f;
      stats.f_min = std::min(stats.f_min, f);
      stats.f_max = std::max(stats.f_max, f);
      ++stats.samples;
    }
    send_frame(true);
  }
}

bool LiveView::wait_for_client(const std::function<bool()>& give_up) {
  while (server_->stats().clients == 0) {
    if (give_up()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

void LiveView::stop(const std::string& reason) {
  if (thread_.joinable()) {
    stop_.store(true, std::memory_order_release);
    thread_.join();
    // A change still queued never reached the main loop: the run is over.
    if (std::optional<ParamChange> c = take_change())
      answer_change(*c, false, "the run ended before the change could be applied");
    nlohmann::json end = {{"type", "end"}, {"reason", reason}};
    server_->stop(end.dump(), o_.stop_grace_ms);
  }
}

LiveViewCounters LiveView::counters() const {
  LiveViewCounters c;
  c.server = server_->stats();
  c.frames = frames_.load(std::memory_order_relaxed);
  c.last_tick = last_tick_.load(std::memory_order_relaxed);
  c.last_t = last_t_.load(std::memory_order_relaxed);
  c.last_master_f = last_master_f_.load(std::memory_order_relaxed);
  return c;
}

}  // namespace vfix::view
