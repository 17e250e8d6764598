// The live view's server against a Beast client, on an ephemeral loopback
// port, with the real loop ticking the test scene (the phantom, surface
// following, the simulated devices) at 1 kHz: hello, the scene, the binary
// mesh with the model's triangle count, frames whose master force is the
// telemetry's; a client that never reads loses frames (counted) and slows
// nobody; the access checks (Host, Origin, token).
#include <gtest/gtest.h>

#include <ifaddrs.h>
#include <sys/wait.h>
#include <unistd.h>
#include <netinet/in.h>
#include <arpa/inet.h>

#include <array>
#include <atomic>
#include <cmath>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <thread>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

#include "loop/haptic_loop.hpp"
#include "model/model.hpp"
#include "record/trial_bag.hpp"
#include "record/trial_recorder.hpp"
#include "scene/scene_build.hpp"
#include "scene/scene_models.hpp"
#include "scene/scene_switch.hpp"
#include "explore/scan_plan.hpp"
#include "geometry/curve_csv.hpp"
#include "model/model_library.hpp"
#include "scene/fixture_activity.hpp"
#include "scene/telemetry.hpp"
#include "specs.hpp"
#include "view/access.hpp"
#include "view/live_view.hpp"
#include "view/replay_view.hpp"

namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using nlohmann::json;
using namespace vfix;

struct Client {
  asio::io_context ioc;
  websocket::stream<tcp::socket> ws{ioc};
  beast::flat_buffer buf;

  void connect(uint16_t port, const std::string& host_header, const std::string& target = "/ws") {
    tcp::resolver resolver(ioc);
    asio::connect(ws.next_layer(), resolver.resolve("127.0.0.1", std::to_string(port)));
    ws.handshake(host_header, target);
  }
  // The next message: text as JSON (binary: `binary` filled, JSON null).
  json next(std::string* binary = nullptr) {
    buf.consume(buf.size());
    ws.read(buf);
    std::string data = beast::buffers_to_string(buf.data());
    if (!ws.got_text()) {
      if (binary != nullptr) *binary = std::move(data);
      return nullptr;
    }
    return json::parse(data);
  }
};

// One HTTP request; the status.
int http_status(uint16_t port, const std::string& target, const std::string& host,
                const std::string& origin = "", bool upgrade = false) {
  asio::io_context ioc;
  tcp::socket s(ioc);
  tcp::resolver resolver(ioc);
  asio::connect(s, resolver.resolve("127.0.0.1", std::to_string(port)));
  http::request<http::empty_body> req{http::verb::get, target, 11};
  req.set(http::field::host, host);
  if (!origin.empty()) req.set(http::field::origin, origin);
  if (upgrade) {
    req.set(http::field::connection, "Upgrade");
    req.set(http::field::upgrade, "websocket");
    req.set(http::field::sec_websocket_version, "13");
    req.set(http::field::sec_websocket_key, "dGhlIHNhbXBsZSBub25jZQ==");
  }
  http::write(s, req);
  beast::flat_buffer b;
  http::response<http::string_body> res;
  http::read(s, b, res);
  return static_cast<int>(res.result_int());
}

uint32_t u32(const std::string& b, std::size_t at) {
  uint32_t v = 0;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}

struct Running {
  plugin::Registry registry;
  Telemetry telemetry;
  std::optional<BuiltScene> built;
  std::unique_ptr<SceneSwitch> sw;
  std::unique_ptr<HapticLoop> loop;
  LoopReport report;
  std::thread runner;

  explicit Running(double seconds, const SceneSpec& spec = scenetest::base_spec(0.7)) {
    registry.scan_directory(VFIX_BUILD_PLUGIN_DIR);
    BuildError error;
    built = build_scene(spec, registry, &telemetry, &error);
    if (!built) throw std::runtime_error(error.message);
    if (!built->devices->activate(&error)) throw std::runtime_error(error.message);
    sw = std::make_unique<SceneSwitch>(built->generation->scene(), 1);
    LoopConfig c;
    c.rate_hz = 1000;
    c.seconds = seconds;
    c.rt.fifo = false;
    c.rt.lock_memory = false;
    loop = std::make_unique<HapticLoop>(c);
  }
  void start() {
    runner = std::thread([this] { report = loop->run(*sw); });
  }
  void join() {
    if (runner.joinable()) runner.join();
  }
  ~Running() {
    if (loop) loop->request_stop();
    join();
  }
};

view::LiveViewOptions options(double rate_hz = 60) {
  view::LiveViewOptions o;
  o.server.host = "127.0.0.1";
  o.server.port = 0;
  o.rate_hz = rate_hz;
  o.stop_grace_ms = 50;
  return o;
}

TEST(LiveView, HelloSceneMeshAndFramesOfTheTelemetry) {
  Running run(0.25);
  std::string error;
  view::LiveViewOptions o = options();
  o.distance_surface = "surface";
  o.distance_curve = "no_such_curve";  // none: the frames' path distance is null
  auto view = view::LiveView::start(o, run.telemetry, &error);
  ASSERT_TRUE(view) << error;
  view->set_scene(*run.built->generation);
  run.start();

  Client c;
  const std::string host = "127.0.0.1:" + std::to_string(view->port());
  c.connect(view->port(), host);
  const json hello = c.next();
  EXPECT_EQ(hello["type"], "hello");
  EXPECT_EQ(hello["protocol"], 1);
  EXPECT_EQ(hello["read_only"], true);
  const json scene = c.next();
  ASSERT_EQ(scene["type"], "scene");
  ASSERT_TRUE(scene["models"].is_array());
  const model::ModelLibrary& lib = run.built->generation->models();
  std::size_t meshes = 0;
  for (const json& m : scene["models"])
    if (m["kind"] == "mesh") ++meshes;
  ASSERT_EQ(meshes, 2u) << scene.dump();  // surface, tissue
  for (std::size_t k = 0; k < meshes; ++k) {
    std::string bin;
    ASSERT_TRUE(c.next(&bin).is_null()) << "a binary mesh after the scene";
    ASSERT_GE(bin.size(), 20u);
    EXPECT_EQ(bin.substr(0, 4), "VFXM");
    const uint32_t id = u32(bin, 4), v = u32(bin, 12), t = u32(bin, 16);
    const json& m = scene["models"][id];
    const model::Model* model = lib.find(m["name"].get<std::string>());
    ASSERT_NE(model, nullptr);
    EXPECT_EQ(t, model->surface_now()->mesh->triangles().size()) << m["name"];
    EXPECT_EQ(v, model->surface_now()->mesh->vertices().size());
    EXPECT_EQ(bin.size(), 20u + 12u * v + 12u * t);
    EXPECT_EQ(m["triangles"], t);
  }
  // Frames while the loop runs, then after it ended the last tick's again:
  // its master force is the telemetry's, to the bit (JSON round-trips).
  uint64_t frames = 0, last_tick = 0;
  json frame;
  auto check = [&](const json& msg) {
    ++frames;
    EXPECT_GE(msg["tick"].get<uint64_t>(), last_tick);
    last_tick = msg["tick"];
    EXPECT_TRUE(msg.contains("dropped"));
    EXPECT_EQ(msg["fixtures"].size(), 1u);
    EXPECT_EQ(scene["fixtures"][0]["name"], "on_surface");
    EXPECT_EQ(scene["fixtures"][0]["plugin"], "surface_following");
  };
  while (frames < 5) {
    const json msg = c.next();
    if (!msg.is_null() && msg["type"] == "frame") check(msg);
  }
  run.join();
  // The loop has ended: a frame soon carries its last tick.
  TelemetrySample final_tick;
  ASSERT_TRUE(run.telemetry.latest(final_tick, Telemetry::kSpare));
  for (int i = 0; i < 400; ++i) {
    frame = c.next();
    if (frame.is_null() || frame["type"] != "frame") continue;
    check(frame);
    if (frame["tick"].get<uint64_t>() == final_tick.tick) break;
  }
  TelemetrySample last;
  ASSERT_TRUE(run.telemetry.latest(last, Telemetry::kSpare));
  EXPECT_EQ(frame["tick"], last.tick);
  for (int a = 0; a < 3; ++a) EXPECT_EQ(frame["master"]["f"][a].get<double>(), last.master_f_W[a]);
  EXPECT_GT(last.master_f_W.norm(), 0.1) << "surface following pushes: a real force";
  // The one fixture's part is the scene's attribution: all of the force.
  ASSERT_EQ(last.fixture_count, 1u);
  EXPECT_TRUE(frame["fixtures"][0]["chosen"].get<bool>());
  for (int a = 0; a < 3; ++a)
    EXPECT_EQ(frame["fixtures"][0]["f"][a].get<double>(), last.fixtures[0].f_W[a]);
  EXPECT_EQ(frame["fixtures"][0]["elements"].size(), last.element_count);
  EXPECT_GT(frames, 5u);
  EXPECT_GE(frame["stats"]["f_max"].get<double>(), frame["stats"]["f_min"].get<double>());
  // The distance to the surface at the final tick, as the model answers it.
  {
    vfix_query_cache cache{};
    vfix_surface_point sp{};
    sp.struct_size = sizeof sp;
    ASSERT_EQ(lib.find("surface")->closest_surface(last.master_p_W.data(), &cache, &sp), 0);
    ASSERT_TRUE(frame["distance"]["surface"].is_number()) << frame["distance"].dump();
    EXPECT_NEAR(frame["distance"]["surface"].get<double>(), sp.signed_distance, 1e-12);
    EXPECT_TRUE(frame["distance"]["path"].is_null());
  }
  // Without allow_changes (--view-allow-changes) a change is refused at
  // once, read-only, with the id; none reaches the session.
  c.ws.write(asio::buffer(std::string(R"({"type":"set","param":"a.b","value":"1 N/m","id":7})")));
  json r;
  for (int i = 0; i < 50 && (r.is_null() || r["type"] != "set_result"); ++i) r = c.next();
  ASSERT_EQ(r["type"], "set_result") << r.dump();
  EXPECT_EQ(r["id"], 7);
  EXPECT_EQ(r["ok"], false);
  EXPECT_EQ(r["message"], "this view is read-only: start vfix run with --view-allow-changes to "
                          "change parameters from the page");
  EXPECT_FALSE(view->take_change());
  view->stop("stopped");
  const view::LiveViewCounters n = view->counters();
  EXPECT_EQ(n.server.clients, 1u);
  EXPECT_GT(n.server.frames_sent, 5u);
}

TEST(LiveView, AStalledClientLosesFramesAndSlowsNobody) {
  Running run(0.3);
  std::string error;
  view::LiveViewOptions o = options(240);
  o.server.send_buffer = 4096;  // so that a stall shows at once, not after MBs of kernel buffer
  auto view = view::LiveView::start(o, run.telemetry, &error);
  ASSERT_TRUE(view) << error;
  view->set_scene(*run.built->generation);
  // The stalled one: a handshake, then never a read, on a tiny buffer.
  asio::io_context ioc;
  websocket::stream<tcp::socket> stalled(ioc);
  stalled.next_layer().open(tcp::v4());
  stalled.next_layer().set_option(asio::socket_base::receive_buffer_size(2048));
  stalled.next_layer().connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), view->port()));
  stalled.handshake("127.0.0.1:" + std::to_string(view->port()), "/ws");
  Client good;
  good.connect(view->port(), "127.0.0.1:" + std::to_string(view->port()));
  const auto t0 = std::chrono::steady_clock::now();
  run.start();
  uint64_t frames = 0, dropped_seen = 0;
  std::vector<std::string> warned;  // the page's warnings, meanwhile and after
  while (std::chrono::steady_clock::now() - t0 < std::chrono::milliseconds(250)) {
    const json m = good.next();
    if (!m.is_null() && m["type"] == "event" && m["kind"] == "warning") warned.push_back(m["text"]);
    if (m.is_null() || m["type"] != "frame") continue;
    ++frames;
    dropped_seen = std::max<uint64_t>(dropped_seen, m["dropped"].get<uint64_t>());
  }
  run.join();
  // The page is warned of the drops, once for the episode (the stalled
  // client drops on, a frame per frame period, after the loop ended).
  auto until = std::chrono::steady_clock::now() +
               (warned.empty() ? std::chrono::milliseconds(2000) : std::chrono::milliseconds(150));
  while (std::chrono::steady_clock::now() < until) {
    const json m = good.next();
    if (m.is_null() || m["type"] != "event" || m["kind"] != "warning") continue;
    warned.push_back(m["text"]);
    until = std::min(until, std::chrono::steady_clock::now() + std::chrono::milliseconds(150));
  }
  ASSERT_EQ(warned.size(), 1u);
  EXPECT_EQ(warned[0].rfind("view: ", 0), 0u) << warned[0];
  EXPECT_NE(warned[0].find(" frames dropped (at most "), std::string::npos) << warned[0];
  view->stop("stopped");
  const view::LiveViewCounters n = view->counters();
  EXPECT_EQ(n.server.clients, 2u);
  EXPECT_GT(n.server.frames_dropped, 10u) << "the stalled client's frames are dropped";
  // Most of them the stalled client's: the reading one drops few if any
  // (it may, on a loaded machine, after the last frame it read).
  EXPECT_GT(n.server.max_client_dropped, 10u);
  EXPECT_GE(n.server.frames_dropped, n.server.max_client_dropped);
  EXPECT_LT(dropped_seen, n.server.max_client_dropped);
  EXPECT_GT(frames, 15u) << "the reading client got its frames meanwhile";
  // The loop ran its ticks: the stalled client held nothing up (the writer
  // never waits; every tick was published).
  EXPECT_EQ(run.telemetry.published(), run.report.ticks);
  // Half of the 300 ticks at least, though a loaded machine re-phases
  // (docs/benchmarks.md compares the loop with and without a viewer).
  EXPECT_GE(run.report.ticks, 150u);
}

TEST(LiveView, ContactsGoOutWithTheFrames) {
  Telemetry telemetry;
  TelemetrySample s;
  s.tick = 1;
  telemetry.publish(s);
  std::string error;
  auto view = view::LiveView::start(options(), telemetry, &error);
  ASSERT_TRUE(view) << error;
  Client c;
  c.connect(view->port(), "127.0.0.1:" + std::to_string(view->port()));
  EXPECT_EQ(c.next()["type"], "hello");
  view->contact(1.000, Vec3(0.01, 0.02, 0.03), Vec3(0, 0, 1), 0.5);
  view->contact(1.001, Vec3(9, 9, 9), Vec3(0, 0, 1), 9);  // 1 ms later: skipped
  view->contact(1.010, Vec3(0.04, 0.05, 0.06), Vec3(0, 1, 0), 0.7);
  json contacts;
  for (int i = 0; i < 100 && contacts.is_null(); ++i) {
    const json m = c.next();
    if (!m.is_null() && m["type"] == "contacts") contacts = m;
  }
  ASSERT_FALSE(contacts.is_null());
  ASSERT_EQ(contacts["points"].size(), 2u) << contacts.dump();
  EXPECT_EQ(contacts["points"][0]["p"][1].get<double>(), 0.02);
  EXPECT_EQ(contacts["points"][1]["n"][1].get<double>(), 1.0);
  EXPECT_EQ(contacts["points"][1]["f"].get<double>(), 0.7);
}


// The demo's scene starting in its scan mode, which follows a raster
// planned from scripts/explore-region.csv (scripts/explore.vfx's plan).
SceneSpec scan_spec() {
  SceneSpec s = scenetest::demo_spec("scan");
  CurveSpec raster;
  raster.name = "raster";
  raster.source.path = std::string(VFIX_SOURCE_DIR) + "/scripts/explore-region.csv";
  raster.source.metres_per_unit = 0.001;
  raster.plan.spacing = 0.003;
  raster.origin = scenetest::at(3);
  s.curves.push_back(raster);
  for (ModeSpec& m : s.modes)
    if (m.name == "scan")
      m.plugin.params.push_back(scenetest::text("pattern", "raster", VFIX_PARAM_CURVE));
  return s;
}

TEST(LiveView, TheSceneCarriesTheScanPlanAndTheFramesTheScansProgress) {
  const SceneSpec spec = scan_spec();
  Running run(0.15, spec);
  std::string error;
  view::LiveViewOptions o = options(120);
  o.scan_plans = view::scan_plans_of(spec);
  ASSERT_EQ(o.scan_plans.size(), 1u);
  EXPECT_EQ(o.scan_plans[0].modes, std::vector<std::string>{"scan"});
  auto view = view::LiveView::start(o, run.telemetry, &error);
  ASSERT_TRUE(view) << error;
  view->set_scene(*run.built->generation);
  Client c;
  c.connect(view->port(), "127.0.0.1:" + std::to_string(view->port()));
  ASSERT_EQ(c.next()["type"], "hello");
  const json scene = c.next();
  ASSERT_EQ(scene["type"], "scene");
  const json& plan = scene["scan_plan"];
  ASSERT_TRUE(plan.is_object()) << scene["scan_plan"].dump();
  EXPECT_EQ(plan["name"], "raster");
  EXPECT_EQ(plan["modes"], json::array({"scan"}));
  // The plan as explore plans it from the region, to the bit: its count and
  // its first point (m, W; z = 0).
  geometry::CurveCsvOptions co;
  co.metres_per_unit = 0.001;
  const auto region = geometry::read_curve_csv(spec.curves.back().source.path.string(), co);
  const explore::ScanPlan expected = explore::plan_raster(region.points, 0.003, 0.0);
  ASSERT_EQ(plan["points"].size(), expected.points.size());
  ASSERT_GT(expected.points.size(), 10u);
  for (int a = 0; a < 3; ++a)
    EXPECT_EQ(plan["points"][0][a].get<double>(), expected.points[0][a]) << a;
  EXPECT_NEAR(plan["length"].get<double>(), expected.length, 1e-9);
  // Its model is in the models list, marked, with the same points.
  const json& model = scene["models"][plan["model"].get<std::size_t>()];
  EXPECT_EQ(model["name"], "raster");
  EXPECT_EQ(model["scan_plan"], true);
  EXPECT_EQ(model["points"], plan["points"]);
  EXPECT_FALSE(scene["models"][0].contains("scan_plan")) << "the surface is no plan";

  // The frames in the scan mode: the slave's closest point on the plan.
  run.start();
  const model::Model* raster = run.built->generation->models().find("raster");
  ASSERT_NE(raster, nullptr);
  int scans = 0;
  // The readers of the warnings meanwhile, as the session's main thread
  // reads them while the loop runs (TSan's concern: engine/cli/live_warnings).
  for (int i = 0; i < 400 && scans < 5; ++i) {
    (void)priority_activity_now(run.built->generation->scene());
    (void)run.built->generation->rt_counts_now();
    const json m = c.next();
    if (m.is_null() || m["type"] != "frame" || !m.contains("scan")) continue;
    ++scans;
    EXPECT_EQ(m["mode"], "scan");
    const json& sc = m["scan"];
    EXPECT_NEAR(sc["length"].get<double>(), expected.length, 1e-9);
    const double s = sc["s"].get<double>();
    EXPECT_GE(s, 0);
    EXPECT_LE(s, expected.length);
    EXPECT_NEAR(sc["progress"].get<double>(), s / expected.length, 1e-12);
    EXPECT_LT(sc["segment"].get<std::size_t>(), expected.points.size() - 1);
    vfix_query_cache cache{};
    vfix_curve_point cp{};
    cp.struct_size = sizeof cp;
    const double q[3] = {m["slave"]["p"][0], m["slave"]["p"][1], m["slave"]["p"][2]};
    ASSERT_EQ(raster->closest_curve(q, &cache, &cp), 0);
    EXPECT_NEAR(s, cp.s, 1e-9);
  }
  EXPECT_EQ(scans, 5);
  run.join();
  view->stop("stopped");
}

// `vfix run ARGS --view 127.0.0.1:0 --view-wait` as a page sees it: the
// port from the URL it prints, every text message until `end`, and what
// it printed.
struct ViewedRun {
  FILE* pipe = nullptr;
  std::string out;
  uint16_t port = 0;
  int code = -1;
  explicit ViewedRun(const std::string& args) {
    pipe = popen((std::string(VFIX_BINARY) + " " + args +
                  " --no-rt --guardian off --view 127.0.0.1:0 --view-wait 2>&1")
                     .c_str(),
                 "r");
    char buf[4096];
    const std::string url = "live view at http://127.0.0.1:";
    while (pipe != nullptr && std::fgets(buf, sizeof buf, pipe) != nullptr) {
      out += buf;
      if (const std::size_t at = out.find(url); at != std::string::npos) {
        port = static_cast<uint16_t>(std::stoi(out.substr(at + url.size())));
        break;
      }
    }
  }
  // The page's warnings, in order.
  std::vector<std::string> warnings() {
    Client c;
    c.connect(port, "127.0.0.1:" + std::to_string(port));
    std::vector<std::string> w;
    for (;;) {
      const json m = c.next();
      if (m.is_null()) continue;
      if (m["type"] == "end") break;
      if (m["type"] == "event" && m["kind"] == "warning") w.push_back(m["text"]);
    }
    return w;
  }
  void finish() {
    char buf[4096];
    while (std::fgets(buf, sizeof buf, pipe) != nullptr) out += buf;
    const int status = pclose(pipe);
    pipe = nullptr;
    code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  ~ViewedRun() {
    if (pipe != nullptr) pclose(pipe);
  }
};

std::size_t count_with(const std::vector<std::string>& texts, const std::string& part) {
  std::size_t n = 0;
  for (const std::string& t : texts) n += t.find(part) != std::string::npos;
  return n;
}

// Issue 21's starved priority (tests/integration/starve): the page is told,
// once each, in the words of the report's warnings.
TEST(LiveViewWarnings, AStarvedPriorityIsWarnedOnceInTheReportsWords) {
  ViewedRun run("run " + std::string(VFIX_SOURCE_DIR) +
                "/tests/integration/starve/starve.vfx --sim-time --plugins " +
                VFIX_TEST_PLUGIN_DIR + "/starve/inert");
  ASSERT_NE(run.port, 0) << run.out;
  const std::vector<std::string> w = run.warnings();
  run.finish();
  ASSERT_EQ(run.code, 0) << run.out;
  EXPECT_EQ(count_with(w, "'new_fixture' was chosen on 100 % of ticks, so 'on_surface' never "
                          "rendered. Is 'new_fixture' returning an element outside its region?"),
            1u)
      << run.out;
  EXPECT_EQ(count_with(w, "'new_fixture' was chosen with inert elements"), 1u) << run.out;
  for (const std::string& t : w)
    EXPECT_NE(run.out.find("warning: " + t + "\n"), std::string::npos)
        << "the report's line: " << t << "\n" << run.out;
}

// A plugin that allocates on the haptic thread (tests/conform/faulty): the
// page is told once, in the line the run ends with.
TEST(LiveViewWarnings, AnRtViolatingPluginIsWarnedOnceInTheRunsLastLine) {
  ViewedRun run(std::string("run --plugins ") + VFIX_TEST_PLUGIN_DIR +
                "/faulty --fixture faulty_realtime_alloc --sim-time --seconds 0.2");
  ASSERT_NE(run.port, 0) << run.out;
  const std::vector<std::string> w = run.warnings();
  run.finish();
  if (run.out.find("plugin 'faulty_realtime_alloc' (fixture") == std::string::npos)
    GTEST_SKIP() << "the rt guard is not in this vfix: " << run.out;
  EXPECT_EQ(run.code, 4) << run.out;
  ASSERT_EQ(count_with(w, "plugin 'faulty_realtime_alloc' (fixture faulty_realtime_alloc) "
                          "allocated "),
            1u)
      << run.out;
  for (const std::string& t : w) {
    if (t.rfind("plugin ", 0) != 0) continue;
    EXPECT_NE(run.out.find("vfix run: " + t + "\n"), std::string::npos)
        << "the run's line: " << t << "\n" << run.out;
  }
}

// A small session bag: 0.5 s at 1 kHz from t = 2 s, two fixtures, a slave,
// the mode "follow" then "scan" from 2.2 s; forces that differ every tick.
std::filesystem::path write_test_bag(const std::string& name) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     ("vfix-view-test-" + std::to_string(::getpid()) + "-" + name);
  record::TrialBagWriter w;
  record::TrialLayout layout;
  layout.fixtures = {"on_path", "on_surface"};
  layout.modes = {"follow", "scan"};
  std::string error;
  if (!w.open(path, layout, &error)) throw std::runtime_error(error);
  for (int i = 0; i < 500; ++i) {
    record::TrialSample s;
    s.t = 2.0 + 0.001 * i;
    s.master_p = {0.02 + 0.00004 * i, 0.03, 0.013};
    s.master_q = {0, 0, std::sin(0.001 * i), std::cos(0.001 * i)};
    s.master_f = {0.001 * i, -0.5, 0.25 + 0.0001 * i};
    s.has_slave = true;
    s.slave_p = {0.03, 0.03, 0.016 - 0.00001 * i};
    s.slave_f = {0, 0, 0.002 * i};
    s.setpoint_p = s.slave_p;
    s.mode = s.t < 2.2 ? 0 : 1;
    s.fixture_count = 2;
    s.fixture_f[0] = {0.001 * i, 0, 0};
    s.fixture_f[1] = {0, -0.5, 0.25 + 0.0001 * i};
    if (!w.add(s, &error)) throw std::runtime_error(error);
  }
  if (!w.close(&error)) throw std::runtime_error(error);
  return path;
}

view::ReplayOptions replay_options() {
  view::ReplayOptions o;
  o.server.host = "127.0.0.1";
  o.server.port = 0;
  o.rate_hz = 100;
  o.stop_grace_ms = 50;
  return o;
}

// The next text message of `type` within `max` messages (null if none).
json next_of(Client& c, const std::string& type, int max = 200) {
  for (int i = 0; i < max; ++i) {
    const json m = c.next();
    if (!m.is_null() && m["type"] == type) return m;
  }
  return nullptr;
}

TEST(ReplayView, TheBagsTicksWithSeekPauseAndPlay) {
  const std::filesystem::path path = write_test_bag("replay.bag");
  record::BagReadError read_error;
  std::optional<record::TrialBag> bag = record::read_trial_bag(path, &read_error);
  std::filesystem::remove(path);
  ASSERT_TRUE(bag) << read_error.text();
  ASSERT_EQ(bag->ticks(), 500u);
  const record::TrialBag copy = *bag;
  BuildError berror;
  std::shared_ptr<SceneModels> models = load_models(scenetest::demo_spec(), &berror);
  ASSERT_TRUE(models) << berror.message;
  view::ReplayScene scene;
  scene.library = &models->library;
  scene.surface = models->library.find("surface");
  scene.curve = models->library.find("path");
  scene.fixture_plugins = {"curve_following", ""};
  std::string error;
  auto replay = view::ReplayView::start(replay_options(), std::move(*bag), scene, &error);
  ASSERT_TRUE(replay) << error;
  // Nobody connected: the playhead waits at t0.
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  EXPECT_FALSE(replay->playhead().started);
  EXPECT_EQ(replay->playhead().t, 2.0);

  Client c;
  c.connect(replay->port(), "127.0.0.1:" + std::to_string(replay->port()));
  const json hello = c.next();
  EXPECT_EQ(hello["type"], "hello");
  EXPECT_EQ(hello["source"], "replay");
  EXPECT_EQ(hello["read_only"], true);
  EXPECT_NEAR(hello["rate_hz"].get<double>(), 1000, 1);
  const json timeline = c.next();
  ASSERT_EQ(timeline["type"], "timeline");
  EXPECT_EQ(timeline["t0"].get<double>(), copy.t.front());
  EXPECT_EQ(timeline["t1"].get<double>(), copy.t.back());
  const json sc = c.next();
  ASSERT_EQ(sc["type"], "scene");
  ASSERT_EQ(sc["fixtures"].size(), 2u);
  EXPECT_EQ(sc["fixtures"][0]["name"], "on_path");
  EXPECT_EQ(sc["fixtures"][0]["plugin"], "curve_following");
  EXPECT_FALSE(sc["fixtures"][1].contains("plugin"));
  EXPECT_EQ(sc["modes"], json::array({"follow", "scan"}));
  EXPECT_EQ(sc["has_slave"], true);
  std::size_t meshes = 0, curves = 0;
  for (const json& m : sc["models"]) {
    meshes += m["kind"] == "mesh";
    curves += m["kind"] == "curve";
  }
  EXPECT_EQ(meshes, 2u);
  EXPECT_EQ(curves, 1u);
  for (std::size_t k = 0; k < meshes; ++k) {
    std::string bin;
    ASSERT_TRUE(c.next(&bin).is_null()) << "a binary mesh after the scene";
    EXPECT_EQ(bin.substr(0, 4), "VFXM");
  }

  // Frames are the bag's ticks, to the bit.
  vfix_query_cache cache{};
  auto check_frame = [&](const json& f) {
    const std::size_t i = f["tick"].get<std::size_t>();
    ASSERT_LT(i, copy.ticks());
    EXPECT_EQ(f["t"].get<double>(), copy.t[i]);
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(f["master"]["f"][a].get<double>(), copy.master_f[i][a]);
      EXPECT_EQ(f["master"]["p"][a].get<double>(), copy.master_p[i][a]);
      EXPECT_EQ(f["slave"]["f"][a].get<double>(), copy.slave_f[i][a]);
      EXPECT_EQ(f["fixtures"][1]["f"][a].get<double>(), copy.fixture_f[1][i][a]);
    }
    EXPECT_EQ(f["mode"], std::string(copy.mode_at(copy.t[i])));
    EXPECT_LE(f["t"].get<double>(), f["replay"]["t"].get<double>());
    vfix_surface_point sp{};
    sp.struct_size = sizeof sp;
    ASSERT_EQ(scene.surface->closest_surface(copy.master_p[i].data(), &cache, &sp), 0);
    EXPECT_NEAR(f["distance"]["surface"].get<double>(), sp.signed_distance, 1e-12);
    EXPECT_TRUE(f["distance"]["path"].is_number());
  };
  for (int k = 0; k < 3; ++k) {
    const json f = next_of(c, "frame");
    ASSERT_FALSE(f.is_null());
    check_frame(f);
  }
  EXPECT_TRUE(replay->playhead().started);
  EXPECT_TRUE(replay->playhead().playing);

  // Pause, then seek: the frames come to rest at the last tick at or
  // before the target.
  c.ws.write(asio::buffer(std::string(R"({"type":"pause"})")));
  c.ws.write(asio::buffer(std::string(R"({"type":"seek","t":2.1005})")));
  json at;
  for (int k = 0; k < 50; ++k) {
    at = next_of(c, "frame");
    ASSERT_FALSE(at.is_null());
    if (at["tick"] == 100) break;
  }
  ASSERT_EQ(at["tick"], 100) << at.dump();
  check_frame(at);
  EXPECT_FALSE(at["replay"]["playing"].get<bool>());
  EXPECT_EQ(replay->playhead().t, 2.1005);
  EXPECT_EQ(replay->counters().seeks, 1u);
  // Paused: it stays there.
  const json still = next_of(c, "frame");
  EXPECT_EQ(still["tick"], 100);

  // A bad message is answered; a change is refused.
  c.ws.write(asio::buffer(std::string(R"({"type":"seek","t":"x"})")));
  EXPECT_EQ(next_of(c, "event")["kind"], "warning");
  c.ws.write(asio::buffer(std::string(R"({"type":"set","param":"a.b","value":"1 N/m","id":3})")));
  const json refused = next_of(c, "set_result");
  EXPECT_EQ(refused["ok"], false);
  EXPECT_EQ(refused["id"], 3);

  // Play at 20x: the mode switch at 2.2 s comes as an event, and the
  // playhead stops at the end on the bag's last tick.
  c.ws.write(asio::buffer(std::string(R"({"type":"speed","x":20})")));
  c.ws.write(asio::buffer(std::string(R"({"type":"play"})")));
  json mode_event, last;
  for (int k = 0; k < 400; ++k) {
    const json m = c.next();
    if (m.is_null()) continue;
    if (m["type"] == "event" && m["kind"] == "mode") mode_event = m;
    if (m["type"] == "frame") {
      EXPECT_GE(m["tick"].get<uint64_t>(), 100u);
      last = m;
      if (m["tick"] == 499 && !m["replay"]["playing"].get<bool>()) break;
    }
  }
  ASSERT_FALSE(last.is_null());
  EXPECT_EQ(last["tick"], 499);
  check_frame(last);
  ASSERT_FALSE(mode_event.is_null());
  EXPECT_EQ(mode_event["text"], "follow -> scan");
  EXPECT_DOUBLE_EQ(mode_event["t"].get<double>(), copy.modes[1].first);
  EXPECT_EQ(replay->playhead().t, copy.t.back());
  EXPECT_FALSE(replay->finished()) << "without once, the replay waits at the end";
  replay->stop("stopped");
  EXPECT_EQ(next_of(c, "end")["reason"], "stopped");
}

TEST(ReplayView, OnceEndsAfterOnePlayThroughAndWithoutModelsSaysSo) {
  const std::filesystem::path path = write_test_bag("once.bag");
  record::BagReadError read_error;
  std::optional<record::TrialBag> bag = record::read_trial_bag(path, &read_error);
  std::filesystem::remove(path);
  ASSERT_TRUE(bag) << read_error.text();
  view::ReplayOptions o = replay_options();
  o.once = true;
  o.speed = 10;
  view::ReplayScene scene;
  scene.note = "no models: the bag names no script";
  std::string error;
  auto replay = view::ReplayView::start(o, std::move(*bag), scene, &error);
  ASSERT_TRUE(replay) << error;
  Client c;
  c.connect(replay->port(), "127.0.0.1:" + std::to_string(replay->port()));
  EXPECT_EQ(c.next()["type"], "hello");
  EXPECT_EQ(c.next()["type"], "timeline");
  const json note = c.next();
  EXPECT_EQ(note["type"], "event");
  EXPECT_EQ(note["kind"], "warning");
  EXPECT_EQ(note["text"], scene.note);
  const json sc = c.next();
  ASSERT_EQ(sc["type"], "scene");
  EXPECT_TRUE(sc["models"].empty());
  const json f = next_of(c, "frame");
  ASSERT_FALSE(f.is_null());
  EXPECT_TRUE(f["distance"]["surface"].is_null());
  const auto t0 = std::chrono::steady_clock::now();
  while (!replay->finished() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(3))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_TRUE(replay->finished()) << "0.5 s at 10x";
  replay->stop("replayed");
  json last;
  for (int k = 0; k < 200; ++k) {
    const json m = c.next();
    if (m.is_null()) continue;
    if (m["type"] == "frame") last = m;
    if (m["type"] == "end") {
      EXPECT_EQ(m["reason"], "replayed");
      break;
    }
  }
  EXPECT_EQ(last["tick"], 499) << "the play-through's last frame is kept";
}

// The scene messages until one whose model `name` is decimated, and the
// binary mesh that follows it (the decimated mesh's T in `*triangles`).
json decimated_scene(Client& c, const std::string& name, uint32_t* triangles, bool* saw_pending) {
  for (int i = 0; i < 2000; ++i) {
    const json m = c.next();
    if (m.is_null() || m["type"] != "scene") continue;
    for (const json& model : m["models"]) {
      if (model["name"] != name) continue;
      if (model.value("pending", false)) *saw_pending = true;
      if (!model["decimated"].get<bool>()) break;
      // Its binary message is among the ones that follow (one per mesh
      // sent whole or decimated, in the models' order).
      std::size_t binaries = 0;
      for (const json& other : m["models"])
        if (other["kind"] == "mesh" && other["binary"] == true) ++binaries;
      for (std::size_t k = 0; k < binaries; ++k) {
        std::string bin;
        if (!c.next(&bin).is_null()) return nullptr;
        if (u32(bin, 4) == model["id"].get<uint32_t>()) *triangles = u32(bin, 16);
      }
      return model;
    }
  }
  return nullptr;
}

TEST(LiveView, AMeshOverTheBudgetGoesPendingThenDecimated) {
  // The loop need not run: the scene is the main thread's and the
  // decimation its own thread's. The budget is an option: half the
  // phantom's triangles.
  Running run(0.25);
  const model::Model* surface = run.built->generation->models().find("surface");
  ASSERT_NE(surface, nullptr);
  const uint32_t source = static_cast<uint32_t>(surface->surface_now()->mesh->triangle_count());
  view::LiveViewOptions o = options();
  o.decimate.max_triangles = source / 2;
  std::string error;
  auto view = view::LiveView::start(o, run.telemetry, &error);
  ASSERT_TRUE(view) << error;
  view->set_scene(*run.built->generation);
  Client c;
  c.connect(view->port(), "127.0.0.1:" + std::to_string(view->port()));
  EXPECT_EQ(c.next()["type"], "hello");
  // The main thread's poll, as run_session's loop does it.
  std::atomic<bool> polling{true};
  std::thread poll([&] {
    while (polling.load()) {
      view->poll_scene(*run.built->generation);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  });
  uint32_t shown = 0;
  bool saw_pending = false;
  const json m = decimated_scene(c, "surface", &shown, &saw_pending);
  polling = false;
  poll.join();
  ASSERT_FALSE(m.is_null());
  EXPECT_TRUE(saw_pending) << "the first scene cannot have waited for the decimation";
  EXPECT_EQ(m["triangles"], source);
  EXPECT_LE(m["displayed_triangles"].get<uint32_t>(), source / 2);
  EXPECT_EQ(shown, m["displayed_triangles"].get<uint32_t>());
  EXPECT_EQ(m["decimation"]["method"], "meshoptimizer simplify");
  EXPECT_GE(m["decimation"]["max_error"].get<double>(), 0);
  EXPECT_LT(m["decimation"]["max_error"].get<double>(), 1e-3);
  EXPECT_GE(view->decimator().stats().decimated, 1u);
}

TEST(ReplayView, ABagsLargeMeshIsDecimatedTheSameWay) {
  const std::filesystem::path path = write_test_bag("decimate.bag");
  record::BagReadError read_error;
  std::optional<record::TrialBag> bag = record::read_trial_bag(path, &read_error);
  std::filesystem::remove(path);
  ASSERT_TRUE(bag) << read_error.text();
  BuildError berror;
  std::shared_ptr<SceneModels> models = load_models(scenetest::demo_spec(), &berror);
  ASSERT_TRUE(models) << berror.message;
  const model::Model* surface = models->library.find("surface");
  ASSERT_NE(surface, nullptr);
  const uint32_t source = static_cast<uint32_t>(surface->surface_now()->mesh->triangle_count());
  view::ReplayScene scene;
  scene.library = &models->library;
  view::ReplayOptions o = replay_options();
  o.decimate.max_triangles = source / 2;
  std::string error;
  auto replay = view::ReplayView::start(o, std::move(*bag), scene, &error);
  ASSERT_TRUE(replay) << error;
  Client c;
  c.connect(replay->port(), "127.0.0.1:" + std::to_string(replay->port()));
  uint32_t shown = 0;
  bool saw_pending = false;
  const json m = decimated_scene(c, "surface", &shown, &saw_pending);
  ASSERT_FALSE(m.is_null());
  EXPECT_EQ(m["triangles"], source);
  EXPECT_LE(shown, source / 2);
  EXPECT_GT(shown, 0u);
  EXPECT_EQ(m["decimation"]["method"], "meshoptimizer simplify");
  replay->stop("done");
}

// The script's scan plan in a replay: in the scene, and the scan's
// progress from the bag's slave while the bag's mode follows it ("scan"
// from 2.2 s), none before.
TEST(ReplayView, TheScriptsScanPlanAndTheScansProgressFromTheBagsSlave) {
  const std::filesystem::path path = write_test_bag("plan.bag");
  record::BagReadError read_error;
  std::optional<record::TrialBag> bag = record::read_trial_bag(path, &read_error);
  std::filesystem::remove(path);
  ASSERT_TRUE(bag) << read_error.text();
  const explore::ScanPlan planned = explore::plan_raster(
      {Vec3(0.02, 0.02, 0), Vec3(0.04, 0.02, 0), Vec3(0.04, 0.04, 0), Vec3(0.02, 0.04, 0)}, 0.004);
  model::ModelLibrary library;
  std::string error;
  const model::Model* raster = library.add_curve(
      "raster", geometry::Curve::from_polyline(planned.points), "", &error);
  ASSERT_NE(raster, nullptr) << error;
  view::ReplayOptions o = replay_options();
  o.once = true;
  o.speed = 5;
  view::ReplayScene scene;
  scene.library = &library;
  scene.scan_plans = {{"raster", {"scan"}}};
  auto replay = view::ReplayView::start(o, std::move(*bag), scene, &error);
  ASSERT_TRUE(replay) << error;
  Client c;
  c.connect(replay->port(), "127.0.0.1:" + std::to_string(replay->port()));
  const json sc = next_of(c, "scene");
  ASSERT_TRUE(sc["scan_plan"].is_object()) << sc.dump();
  EXPECT_EQ(sc["scan_plan"]["name"], "raster");
  ASSERT_EQ(sc["scan_plan"]["points"].size(), planned.points.size());
  for (int a = 0; a < 3; ++a)
    EXPECT_EQ(sc["scan_plan"]["points"][0][a].get<double>(), planned.points[0][a]);
  EXPECT_EQ(sc["models"][0]["scan_plan"], true);
  int with = 0, without = 0;
  for (int k = 0; k < 400; ++k) {
    const json m = c.next();
    if (m.is_null()) continue;
    if (m["type"] == "end" || (m["type"] == "frame" && m["tick"] == 499)) break;
    if (m["type"] != "frame") continue;
    if (!m.contains("scan")) {
      ++without;
      EXPECT_EQ(m["mode"], "follow");
      continue;
    }
    ++with;
    EXPECT_EQ(m["mode"], "scan");
    vfix_query_cache cache{};
    vfix_curve_point cp{};
    cp.struct_size = sizeof cp;
    const double q[3] = {m["slave"]["p"][0], m["slave"]["p"][1], m["slave"]["p"][2]};
    ASSERT_EQ(raster->closest_curve(q, &cache, &cp), 0);
    EXPECT_NEAR(m["scan"]["s"].get<double>(), cp.s, 1e-9);
    EXPECT_NEAR(m["scan"]["length"].get<double>(), planned.length, 1e-9);
  }
  EXPECT_GT(with, 0);
  EXPECT_GT(without, 0);
  replay->stop("replayed");
}

TEST(ReplayView, ABagWithoutTicksIsRefused) {
  std::string error;
  auto replay = view::ReplayView::start(replay_options(), record::TrialBag{}, {}, &error);
  EXPECT_FALSE(replay);
  EXPECT_NE(error.find("no ticks"), std::string::npos) << error;
}

// `vfix run --view --view-allow-changes`: a page's change goes to the
// session's main loop, is checked as a script's value is, and is built and
// swapped in as a --watch reload is (ramped from the old forces); a bad one
// is refused with the check's own words and leaves the scene running.
// The real command (model_mediated.vfx, real time, ended by SIGTERM once
// the page is done), so that the flag, the queue and the report are the
// user's.
struct VfixProcess {
  pid_t pid = -1;
  int out_fd = -1, err_fd = -1;
  std::string out, err;
  std::thread out_reader, err_reader;
  std::mutex m;
  std::condition_variable cv;
  bool err_done = false;

  explicit VfixProcess(const std::vector<std::string>& args) {
    int out_pipe[2], err_pipe[2];
    if (pipe(out_pipe) != 0 || pipe(err_pipe) != 0) throw std::runtime_error("pipe");
    pid = fork();
    if (pid == 0) {
      dup2(out_pipe[1], 1);
      dup2(err_pipe[1], 2);
      close(out_pipe[0]);
      close(err_pipe[0]);
      std::vector<char*> argv;
      for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
    close(out_pipe[1]);
    close(err_pipe[1]);
    out_fd = out_pipe[0];
    err_fd = err_pipe[0];
    out_reader = std::thread([this] { drain(out_fd, out, nullptr); });
    err_reader = std::thread([this] { drain(err_fd, err, &err_done); });
  }
  void drain(int fd, std::string& into, bool* done) {
    char buf[4096];
    for (ssize_t n; (n = read(fd, buf, sizeof buf)) > 0;) {
      std::lock_guard<std::mutex> lock(m);
      into.append(buf, static_cast<std::size_t>(n));
      cv.notify_all();
    }
    std::lock_guard<std::mutex> lock(m);
    if (done != nullptr) *done = true;
    cv.notify_all();
  }
  // The port of "vfix: live view at http://127.0.0.1:PORT/" on stderr, or 0.
  uint16_t wait_port() {
    std::unique_lock<std::mutex> lock(m);
    const std::string mark = "live view at http://127.0.0.1:";
    cv.wait_for(lock, std::chrono::seconds(30),
                [&] { return err_done || err.find(mark) != std::string::npos; });
    const std::size_t at = err.find(mark);
    return at == std::string::npos ? 0 : static_cast<uint16_t>(std::stoi(err.substr(at + mark.size())));
  }
  int finish() {  // SIGTERM, then the exit status
    kill(pid, SIGTERM);
    int status = 0;
    waitpid(pid, &status, 0);
    out_reader.join();
    err_reader.join();
    close(out_fd);
    close(err_fd);
    pid = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  ~VfixProcess() {
    if (pid > 0) finish();
  }
};

TEST(LiveView, APagesChangeIsCheckedBuiltAndRampedAsAReload) {
  const auto t0 = std::chrono::steady_clock::now();
  // The script's scene with a 0.1 s ramp: the start's own is soon over, so
  // that a ramp after the answer is the hand-over's.
  const std::string script = testing::TempDir() + "view_changes.vfx";
  {
    std::ofstream f(script);
    f << "ramp 0.1 s\ninclude \"" << VFIX_SCRIPTS << "/model_mediated.vfx\"\n";
  }
  VfixProcess vfix({VFIX_BINARY, "run", script, "--no-rt",
                    "--guardian", "off", "--json", "--seconds", "60", "--view", "127.0.0.1:0",
                    "--view-rate", "60", "--view-allow-changes", "--watch"});
  const uint16_t port = vfix.wait_port();
  ASSERT_NE(port, 0) << vfix.err;
  Client c;
  c.connect(port, "127.0.0.1:" + std::to_string(port));
  // Each answer at once (the server's side sets it too).
  c.ws.next_layer().set_option(tcp::no_delay(true));
  const json hello = c.next();
  EXPECT_EQ(hello["read_only"], false);
  json scene = c.next();
  ASSERT_EQ(scene["type"], "scene");
  // The scene's instances: each parameter's value in SI with its unit and range.
  auto param_of = [](const json& sc, const std::string& inst, const std::string& name) {
    for (const json& i : sc["instances"])
      if (i["name"] == inst)
        for (const json& p : i["params"])
          if (p["name"] == name) return p;
    return json();
  };
  json k = param_of(scene, "on_surface", "stiffness");
  ASSERT_FALSE(k.is_null()) << scene["instances"].dump();
  EXPECT_EQ(k["value"], 1000.0);  // the script's 1 N/mm
  EXPECT_EQ(k["unit"], "N/m");
  EXPECT_EQ(k["text"], "1000 N/m");
  EXPECT_EQ(k["range"], "[0, 5000] N/m");
  EXPECT_EQ(k["editable"], true);
  EXPECT_EQ(param_of(scene, "on_surface", "surface")["editable"], false) << "a model: the script's";
  EXPECT_EQ(param_of(scene, "master", "period")["editable"], false) << "a device: restart";
  EXPECT_EQ(param_of(scene, "follow", "force")["text"], "0.7 N") << "a mode's behaviour";

  int id = 0;
  // Sends a set and reads on to its answer; the messages before it are kept.
  std::vector<json> before;
  auto set = [&](const std::string& param, const std::string& value) {
    const int my = ++id;
    c.ws.write(asio::buffer(json{{"type", "set"}, {"param", param}, {"value", value}, {"id", my}}.dump()));
    before.clear();
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < until) {
      std::string bin;
      json m = c.next(&bin);
      if (!m.is_null() && m["type"] == "set_result" && m["id"] == my) return m;
      if (!m.is_null()) before.push_back(std::move(m));
    }
    return json();
  };
  const std::string k_who = "fixture on_surface: surface_following.stiffness: ";
  const std::vector<std::pair<std::array<std::string, 2>, std::string>> bad = {
      {{"on_surface.stiffness", "800"}, k_who + "800 needs a unit: a stiffness, e.g. 800 N/m"},
      {{"on_surface.stiffness", "800 mm"}, k_who + "expected a stiffness (N/m), got a length (mm)"},
      {{"on_surface.stiffness", "9000 N/m"}, k_who + "9000 N/m is outside [0, 5000] N/m"},
      {{"on_surface.stiffness", "nan N/m"}, k_who + "a number must be finite; nan is not a value"},
      {{"on_surfac.stiffness", "800 N/m"},
       "no fixture, mode or device named 'on_surfac' in the running scene (did you mean "
       "'on_surface'?)"},
      {{"on_surface.stifness", "800 N/m"},
       "fixture on_surface: surface_following: no parameter 'stifness' (did you mean "
       "'stiffness'?)"},
      {{"master.period", "4 s"}, "the master device changed; restart vfix to apply it"},
  };
  for (const auto& [what, message] : bad) {
    const json r = set(what[0], what[1]);
    ASSERT_FALSE(r.is_null()) << what[0] << " = " << what[1];
    EXPECT_EQ(r["ok"], false);
    EXPECT_EQ(r["message"], message) << what[0] << " = " << what[1];
    for (const json& m : before) EXPECT_NE(m["type"], "scene") << "a refused change sends no scene";
  }

  // Past the start's own ramp.
  {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    for (json m; std::chrono::steady_clock::now() < until;) {
      m = c.next();
      if (!m.is_null() && m["type"] == "frame" && m["t"].get<double>() > 0.15 && !m["ramping"].get<bool>())
        break;
    }
  }
  // A good one, and a second while it is being applied: busy.
  const int good = ++id;
  c.ws.write(asio::buffer(json{{"type", "set"}, {"param", "on_surface.stiffness"},
                               {"value", "0.8 N/mm"}, {"id", good}}.dump()));
  c.ws.write(asio::buffer(json{{"type", "set"}, {"param", "on_surface.damping"},
                               {"value", "3 N*s/m"}, {"id", ++id}}.dump()));
  json ok, busy, new_scene, update;
  bool ramping = false, gain = false;
  // Bounded in time, not messages (frames come at 60 Hz): 20 s for a
  // sanitized build on a loaded machine.
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < until &&
         (ok.is_null() || busy.is_null() || !ramping || !gain)) {
    std::string bin;
    json m = c.next(&bin);
    if (m.is_null()) continue;
    if (m["type"] == "set_result" && m["id"] == good) ok = m;
    else if (m["type"] == "set_result") busy = m;
    else if (m["type"] == "scene") new_scene = m;
    else if (m["type"] == "event" && m["kind"] == "update") update = m;
    else if (m["type"] == "frame") {
      // The new generation's first mode ramps in from the old forces (the
      // script has one mode and no rules, and the start's ramp is over:
      // a ramp now is the hand-over's, whose frames may come before the
      // answer), and its fixture renders the new gain (k- along the
      // normal, +z).
      ramping = ramping || m["ramping"].get<bool>();
      for (const json& e : m["fixtures"][0]["elements"]) gain = gain || e["k_neg"][2] == 800.0;
    }
  }
  ASSERT_FALSE(ok.is_null()) << vfix.err;
  EXPECT_EQ(ok["ok"], true) << ok.dump();
  EXPECT_EQ(ok["message"], "fixture on_surface: stiffness = 800 N/m (was 1000 N/m); applied "
                           "(generation 2, ramped from the old forces)");
  ASSERT_FALSE(busy.is_null());
  EXPECT_EQ(busy["ok"], false);
  EXPECT_EQ(busy["busy"], true);
  EXPECT_EQ(busy["message"], "busy: the change of on_surface.stiffness is being applied; send "
                             "this one once it is answered");
  ASSERT_FALSE(new_scene.is_null()) << "the new scene came before the answer";
  EXPECT_GT(new_scene["generation"].get<int>(), scene["generation"].get<int>());
  EXPECT_EQ(param_of(new_scene, "on_surface", "stiffness")["value"], 800.0);
  EXPECT_EQ(update["text"], "fixture on_surface: stiffness = 800 N/m (was 1000 N/m) from the "
                            "page: a new scene");
  EXPECT_TRUE(ramping) << "a frame of the hand-over's ramp";
  EXPECT_TRUE(gain) << "a frame with the new gain, k- = 800 N/m";
  // The same value again: nothing to build.
  const json same = set("on_surface.stiffness", "800 N/m");
  EXPECT_EQ(same["ok"], true);
  EXPECT_EQ(same["message"], "fixture on_surface: stiffness = 800 N/m (unchanged): nothing to apply");

  // --watch: the script edited after the page's change is the source of
  // truth: its values replace the page's, and the page is told which.
  {
    std::ofstream f(script, std::ios::app);
    f << "# edited\n";
  }
  json edited, replaced;
  const auto until_edit = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < until_edit && (edited.is_null() || replaced.is_null())) {
    std::string bin;
    json m = c.next(&bin);
    if (m.is_null()) continue;
    if (m["type"] == "scene") edited = m;
    if (m["type"] == "event" && m["kind"] == "update") replaced = m;
  }
  ASSERT_FALSE(replaced.is_null()) << vfix.err;
  EXPECT_EQ(replaced["text"], "the script was reloaded: a new scene; its values replace the "
                              "page's changes (on_surface.stiffness)");
  EXPECT_EQ(param_of(edited, "on_surface", "stiffness")["value"], 1000.0);

  // Gone before the run stops: its end would wait for a page that no
  // longer reads.
  c.ws.next_layer().close();
  ASSERT_EQ(vfix.finish(), 0) << vfix.err;
  const json report = json::parse(vfix.out, nullptr, false);
  ASSERT_FALSE(report.is_discarded()) << vfix.out;
  const json& reloads = report["reloads"];
  EXPECT_EQ(reloads["applied"], 2) << reloads.dump();
  EXPECT_EQ(reloads["refused"], bad.size()) << reloads.dump();
  bool counted = false;
  for (const json& e : reloads["events"])
    if (e["applied"] == true && e["generation"] == 3) {
      EXPECT_FALSE(e.contains("source")) << "the script's";
    } else if (e["applied"] == true) {
      counted = true;
      EXPECT_EQ(e["source"], "page");
      EXPECT_EQ(e["generation"], 2);
      EXPECT_EQ(e["change"], "fixture on_surface: stiffness = 800 N/m (was 1000 N/m)");
    }
  EXPECT_TRUE(counted) << reloads.dump();
  EXPECT_NE(vfix.err.find("vfix: the page changed fixture on_surface: stiffness = 800 N/m (was "
                          "1000 N/m); applied (generation 2)"),
            std::string::npos)
      << vfix.err;
  EXPECT_NE(vfix.err.find("reloaded (generation 3); the page's changes (on_surface.stiffness) are "
                          "replaced by the script's values"),
            std::string::npos)
      << vfix.err;
  std::printf("      the session with the page's changes: %.2f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

TEST(ViewAccess, HostOriginAndToken) {
  using view::check_access;
  const view::AccessPolicy loop{"127.0.0.1", 8765, ""};
  EXPECT_EQ(check_access(loop, "/", "127.0.0.1:8765", "", false).status, 0);
  EXPECT_EQ(check_access(loop, "/", "localhost:8765", "", false).status, 0);
  EXPECT_EQ(check_access(loop, "/", "[::1]:8765", "", false).status, 0);
  EXPECT_EQ(check_access(loop, "/", "evil.example:8765", "", false).status, 403) << "DNS rebinding";
  EXPECT_EQ(check_access(loop, "/", "127.0.0.1:9999", "", false).status, 403);
  EXPECT_EQ(check_access(loop, "/", "", "", false).status, 400);
  EXPECT_EQ(check_access(loop, "/ws", "127.0.0.1:8765", "http://127.0.0.1:8765", true).status, 0);
  EXPECT_EQ(check_access(loop, "/ws", "127.0.0.1:8765", "http://evil.example", true).status, 403);
  const view::AccessPolicy open{"0.0.0.0", 8765, "abc123"};
  EXPECT_EQ(check_access(open, "/", "10.1.2.3:8765", "", false).status, 403) << "no token";
  EXPECT_EQ(check_access(open, "/?token=abc12", "10.1.2.3:8765", "", false).status, 403);
  EXPECT_EQ(check_access(open, "/?token=abc1234", "10.1.2.3:8765", "", false).status, 403);
  EXPECT_EQ(check_access(open, "/?token=abc123", "10.1.2.3:8765", "", false).status, 0);
  EXPECT_EQ(check_access(open, "/ws?x=1&token=abc123", "10.1.2.3:8765", "http://10.1.2.3:8765", true)
                .status, 0);
  EXPECT_EQ(view::random_token().size(), 32u);
  EXPECT_NE(view::random_token(), view::random_token());
  std::string h, e;
  uint16_t p = 0;
  ASSERT_TRUE(view::parse_view_address("", &h, &p, &e));
  EXPECT_EQ(h, "127.0.0.1");
  EXPECT_EQ(p, 8765);
  ASSERT_TRUE(view::parse_view_address("0.0.0.0:9000", &h, &p, &e));
  EXPECT_EQ(h, "0.0.0.0");
  EXPECT_EQ(p, 9000);
  ASSERT_TRUE(view::parse_view_address("[::1]:0", &h, &p, &e));
  EXPECT_EQ(h, "::1");
  EXPECT_FALSE(view::parse_view_address("host:99999", &h, &p, &e));
}

TEST(ViewAccess, TheServerRefusesAForeignHostOrOrigin) {
  Telemetry telemetry;
  std::string error;
  auto view = view::LiveView::start(options(), telemetry, &error);
  ASSERT_TRUE(view) << error;
  const uint16_t port = view->port();
  const std::string host = "127.0.0.1:" + std::to_string(port);
  EXPECT_EQ(http_status(port, "/no-such-file", host), 404);
  EXPECT_EQ(http_status(port, "/", "rebound.example:" + std::to_string(port)), 403);
  EXPECT_EQ(http_status(port, "/ws", host, "http://evil.example", true), 403);
  EXPECT_EQ(http_status(port, "/ws", host, "http://" + host, true), 101);
  EXPECT_GE(view->counters().server.refused, 2u);
}

// A non-loopback bind needs the token: on the machine's first non-loopback
// IPv4 address, when it has one (the check itself is tested above).
TEST(ViewAccess, NonLoopbackNeedsTheToken) {
  std::string addr;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) == 0) {
    for (ifaddrs* i = list; i != nullptr && addr.empty(); i = i->ifa_next) {
      if (i->ifa_addr == nullptr || i->ifa_addr->sa_family != AF_INET) continue;
      char text[INET_ADDRSTRLEN] = {};
      inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(i->ifa_addr)->sin_addr, text, sizeof text);
      if (!view::is_loopback_host(text)) addr = text;
    }
    freeifaddrs(list);
  }
  if (addr.empty()) GTEST_SKIP() << "no non-loopback IPv4 address on this machine";
  Telemetry telemetry;
  std::string error;
  view::LiveViewOptions o = options();
  o.server.host = addr;
  auto view = view::LiveView::start(o, telemetry, &error);
  ASSERT_TRUE(view) << error;
  const std::string url = view->url();
  const std::size_t at = url.find("?token=");
  ASSERT_NE(at, std::string::npos) << url;
  const std::string token = url.substr(at + 7);
  const std::string host = addr + ":" + std::to_string(view->port());
  asio::io_context ioc;
  auto status = [&](const std::string& target) {
    tcp::socket s(ioc);
    s.connect(tcp::endpoint(asio::ip::make_address(addr), view->port()));
    http::request<http::empty_body> req{http::verb::get, target, 11};
    req.set(http::field::host, host);
    http::write(s, req);
    beast::flat_buffer b;
    http::response<http::string_body> res;
    http::read(s, b, res);
    return static_cast<int>(res.result_int());
  };
  EXPECT_EQ(status("/"), 403);
  EXPECT_EQ(status("/?token=" + token + "x"), 403);
  EXPECT_NE(status("/?token=" + token), 403);
}

}  // namespace
