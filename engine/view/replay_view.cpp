#include "view/replay_view.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "model/model.hpp"
#include "model/model_library.hpp"
#include "view/access.hpp"

namespace vfix::view {

using nlohmann::json;

namespace {

using V3 = record::TrialBag::V3;

json v3(const V3& v) { return json::array({v[0], v[1], v[2]}); }

// The bag's quaternion (x, y, z, w) as the protocol's R: 9 numbers,
// row-major, the columns the frame's axes in W.
json rotation(const record::TrialBag::Q& q) {
  Eigen::Quaterniond e(q[3], q[0], q[1], q[2]);
  if (!(e.norm() > 0)) e = Eigen::Quaterniond::Identity();
  const Eigen::Matrix3d r = e.normalized().toRotationMatrix();
  json j = json::array();
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col) j.push_back(r(row, col));
  return j;
}

double norm3(const V3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

std::string replay_dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

}  // namespace

std::unique_ptr<ReplayView> ReplayView::start(ReplayOptions options, record::TrialBag bag,
                                              ReplayScene scene, std::string* error) {
  if (bag.t.empty()) {
    *error = "the bag has no ticks to replay";
    return nullptr;
  }
  if (!is_loopback_host(options.server.host) && options.server.token.empty())
    options.server.token = random_token();
  if (!(options.rate_hz > 0)) options.rate_hz = 30;
  if (!(options.speed > 0)) options.speed = 1;
  std::unique_ptr<ViewServer> server = ViewServer::start(options.server, error);
  if (!server) return nullptr;
  return std::unique_ptr<ReplayView>(
      new ReplayView(std::move(options), std::move(bag), std::move(scene), std::move(server)));
}

ReplayView::ReplayView(ReplayOptions options, record::TrialBag bag, ReplayScene scene,
                       std::unique_ptr<ViewServer> server)
    : o_(std::move(options)), bag_(std::move(bag)), scene_(std::move(scene)),
      server_(std::move(server)), decimator_(std::make_unique<MeshDecimator>(o_.decimate)) {
  for (const auto& [t, name] : bag_.modes)
    if (std::find(mode_names_.begin(), mode_names_.end(), name) == mode_names_.end())
      mode_names_.push_back(name);
  HelloInfo hello;
  hello.source = "replay";
  hello.read_only = true;
  const std::size_t n = bag_.t.size();
  hello.rate_hz = n > 1 && bag_.t.back() > bag_.t.front()
                      ? static_cast<double>(n - 1) / (bag_.t.back() - bag_.t.front())
                      : 0;
  hello.script = o_.script;
  server_->set_hello(encode_hello(hello));
  std::vector<std::string> intro = {
      replay_dump(json{{"type", "timeline"}, {"t0", bag_.t.front()}, {"t1", bag_.t.back()}})};
  if (!scene_.note.empty()) intro.push_back(encode_event(bag_.t.front(), "warning", scene_.note));
  server_->set_intro(std::move(intro));
  for (std::size_t k = 0; k < bag_.fixture_labels.size(); ++k)
    fixtures_.push_back({bag_.fixture_labels[k],
                         k < scene_.fixture_plugins.size() ? scene_.fixture_plugins[k] : ""});
  if (const int shown = shown_scan_plan(scene_.scan_plans); shown >= 0 && scene_.library) {
    const ScanPlanRef& ref = scene_.scan_plans[static_cast<std::size_t>(shown)];
    const model::Model* m = scene_.library->find(ref.curve);
    if (m != nullptr && m->model_kind() == VFIX_MODEL_CURVE) {
      scan_plan_ = m;
      scan_modes_ = ref.modes;
    }
  }
  send_scene();
  server_->set_handler([this](const std::string& text) { return handle(text); });
  head_.t = bag_.t.front();
  head_.speed = o_.speed;
  head_.playing = true;
  thread_ = std::thread([this] { run(); });
}

ReplayView::~ReplayView() { stop("stopped"); }

void ReplayView::send_scene() {
  // As the live view's: a mesh over the budget is "pending" until the
  // decimation thread has made it, then the scene goes again (the replay
  // thread sees the decimator's ready count move). The bag's models never
  // change, so the generation stays 1.
  decimated_seen_ = decimator_->ready_count();
  std::vector<std::string> meshes;
  std::string scene_json = encode_models_scene(scene_.library, 1, fixtures_, mode_names_,
                                               !bag_.slave_p.empty(), &meshes, decimator_.get(),
                                               &pending_, &scene_.scan_plans);
  server_->set_scene(std::move(scene_json), std::move(meshes));
}

std::string ReplayView::url() const {
  std::string host = o_.server.host;
  if (host.find(':') != std::string::npos) host = "[" + host + "]";
  std::string u = "http://" + host + ":" + std::to_string(server_->port()) + "/";
  if (!o_.server.token.empty()) u += "?token=" + o_.server.token;
  return u;
}

std::string ReplayView::handle(const std::string& text) {
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("type") || !j["type"].is_string())
    return encode_event(0, "warning", "vfix view: a message that is not a JSON object with a type");
  const std::string type = j["type"].get<std::string>();
  std::lock_guard<std::mutex> lock(mutex_);
  if (type == "seek") {
    if (!j.contains("t") || !j["t"].is_number() || !std::isfinite(j["t"].get<double>()))
      return encode_event(head_.t, "warning", "vfix view: seek needs a number t (s)");
    head_.t = std::clamp(j["t"].get<double>(), t0(), t1());
    seeked_ = true;
    seeks_.fetch_add(1, std::memory_order_relaxed);
    return {};
  }
  if (type == "play") {
    if (head_.t >= t1()) {  // at the end: play from the start
      head_.t = t0();
      seeked_ = true;
    }
    head_.playing = true;
    return {};
  }
  if (type == "pause") {
    head_.playing = false;
    return {};
  }
  if (type == "speed") {
    const double x = j.contains("x") && j["x"].is_number() ? j["x"].get<double>() : 0;
    if (!(x > 0 && x <= 100))
      return encode_event(head_.t, "warning", "vfix view: speed needs x, a number above 0 and at most 100");
    head_.speed = x;
    return {};
  }
  if (type == "set") {
    json r = {{"type", "set_result"},
              {"ok", false},
              {"message", "a replay is read-only: there is no run to change"}};
    if (j.contains("id")) r["id"] = j["id"];
    return r.dump();
  }
  return encode_event(head_.t, "warning", "vfix view: unknown message type '" + type + "'");
}

Playhead ReplayView::playhead() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return head_;
}

// The frame of tick i; its stats cover the ticks (from, i].
std::string ReplayView::frame(std::size_t i, std::size_t from, const Playhead& p) {
  const auto& b = bag_;
  FrameStats stats;
  stats.f_min = stats.f_max = norm3(b.master_f[i]);
  stats.samples = 1;
  for (std::size_t k = from + 1; k < i; ++k) {
    const double f = norm3(b.master_f[k]);
    stats.f_min = std::min(stats.f_min, f);
    stats.f_max = std::max(stats.f_max, f);
    ++stats.samples;
  }
  V3 v{0, 0, 0};
  if (i > 0 && b.t[i] > b.t[i - 1])
    for (int a = 0; a < 3; ++a) v[a] = (b.master_p[i][a] - b.master_p[i - 1][a]) / (b.t[i] - b.t[i - 1]);
  json master = {{"p", v3(b.master_p[i])}, {"R", rotation(b.master_q[i])}, {"v", v3(v)},
                 {"f", v3(b.master_f[i])}, {"silent", false}};
  json slave = nullptr;
  if (!b.slave_p.empty())
    slave = {{"p", v3(b.slave_p[i])}, {"R", rotation(b.slave_q[i])}, {"f", v3(b.slave_f[i])},
             {"silent", false}};
  // The bag has each fixture's force, not its elements: a fixture with a
  // force is shown active (and chosen).
  json fixtures = json::array();
  for (std::size_t k = 0; k < b.fixture_f.size(); ++k) {
    const bool active = norm3(b.fixture_f[k][i]) > 0;
    fixtures.push_back({{"index", k},
                        {"active", active},
                        {"chosen", active},
                        {"f", v3(b.fixture_f[k][i])},
                        {"elements", json::array()}});
  }
  // Distances as `vfix plot` draws them (its caches are this thread's).
  json surface = nullptr, path = nullptr;
  const double* q = b.master_p[i].data();
  if (scene_.surface != nullptr) {
    vfix_surface_point sp{};
    sp.struct_size = sizeof sp;
    if (scene_.surface->closest_surface(q, &surface_cache_, &sp) == 0) surface = sp.signed_distance;
  }
  if (scene_.curve != nullptr) {
    vfix_curve_point cp{};
    cp.struct_size = sizeof cp;
    if (scene_.curve->closest_curve(q, &curve_cache_, &cp) == 0) path = cp.distance;
  }
  const std::string_view mode = b.mode_at(b.t[i]);
  if (scan_plan_ != nullptr && !b.slave_p.empty() &&
      std::find(scan_modes_.begin(), scan_modes_.end(), mode) != scan_modes_.end())
    scan_progress(*scan_plan_, Vec3(b.slave_p[i][0], b.slave_p[i][1], b.slave_p[i][2]),
                  &scan_cache_, &stats);
  json j = {{"type", "frame"},
            {"t", b.t[i]},
            {"tick", i},
            {"mode", mode.empty() ? json(nullptr) : json(std::string(mode))},
            {"ramping", false},
            {"master", std::move(master)},
            {"slave", std::move(slave)},
            {"fixtures", std::move(fixtures)},
            {"other_elements", json::array()},
            {"elements_total", 0},
            {"distance", {{"surface", surface}, {"path", path}}},
            {"stats", {{"f_max", stats.f_max}, {"f_min", stats.f_min}, {"samples", stats.samples}}},
            {"replay", {{"t", p.t}, {"playing", p.playing}, {"speed", p.speed}}}};
  put_scan(j, stats);
  return replay_dump(j);
}

void ReplayView::run() {
  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(1.0 / o_.rate_hz));
  const std::vector<double>& t = bag_.t;
  std::size_t last = 0;    // the previous frame's tick
  bool fresh = true;       // no previous frame to continue from
  auto wall = Clock::now();
  auto next = wall + period;
  while (!stop_.load(std::memory_order_acquire)) {
    std::this_thread::sleep_until(next);
    next += period;
    if (pending_ && decimator_->ready_count() != decimated_seen_) send_scene();
    const auto now = Clock::now();
    if (now > next) next = now + period;  // fell behind: no burst to catch up
    const double dt = std::chrono::duration<double>(now - wall).count();
    wall = now;
    Playhead p;
    bool seeked = false, reached_end = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!head_.started && server_->stats().clients > 0) head_.started = true;
      if (head_.started && head_.playing && !seeked_) {
        head_.t += dt * head_.speed;
        if (head_.t >= t1()) {
          head_.t = t1();
          head_.playing = false;
          reached_end = true;
        }
      }
      seeked = seeked_;
      seeked_ = false;
      p = head_;
    }
    // The last tick at or before the playhead.
    const auto it = std::upper_bound(t.begin(), t.end(), p.t);
    const std::size_t i = it == t.begin() ? 0 : static_cast<std::size_t>(it - t.begin()) - 1;
    const bool forward = !fresh && !seeked && i >= last;
    if (forward)
      for (std::size_t k = 0; k < bag_.modes.size(); ++k) {
        const double tm = bag_.modes[k].first;
        if (tm > t[last] && tm <= t[i])
          server_->broadcast(encode_event(
              tm, "mode",
              k == 0 ? bag_.modes[k].second : bag_.modes[k - 1].second + " -> " + bag_.modes[k].second));
      }
    const std::string f = frame(i, forward ? last : i, p);
    // The last frame of a play-through is kept, never dropped for a full
    // queue: a page ends on the bag's final tick.
    if (reached_end) server_->broadcast(f);
    else server_->broadcast_frame(f);
    frames_.fetch_add(1, std::memory_order_relaxed);
    last = i;
    fresh = false;
    if (reached_end && o_.once) {
      finished_.store(true, std::memory_order_release);
      break;
    }
  }
}

void ReplayView::stop(const std::string& reason) {
  if (thread_.joinable()) {
    stop_.store(true, std::memory_order_release);
    thread_.join();
  }
  server_->stop(json{{"type", "end"}, {"reason", reason}}.dump(), o_.stop_grace_ms);  // once
}

ReplayCounters ReplayView::counters() const {
  ReplayCounters c;
  c.server = server_->stats();
  c.frames = frames_.load(std::memory_order_relaxed);
  c.seeks = seeks_.load(std::memory_order_relaxed);
  return c;
}

}  // namespace vfix::view
