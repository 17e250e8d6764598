// `vfix run --view`: the live view of a run (docs/view.md). The server
// (view_server.hpp) and the decimator thread: it reads the haptic thread's
// telemetry (its own reader slot, Telemetry::kView) at several times the
// display rate, keeps the force's min and max over the ticks a frame
// covers, and sends a frame at the display rate; mode changes become
// events. Nothing of it runs on the haptic thread, and nothing in it waits
// for the haptic thread or for a browser.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <vfix/abi.h>

#include "view/display_mesh.hpp"
#include "view/frames.hpp"
#include "view/view_server.hpp"

namespace vfix {
class SceneGeneration;
class Telemetry;
namespace model {
class Model;
}
}

namespace vfix::view {

struct LiveViewOptions {
  ViewServerOptions server;
  double rate_hz = 30;          // frames per second to the page
  bool allow_changes = false;   // --view-allow-changes: the page's `set` reaches take_change()
  HelloInfo hello;
  int stop_grace_ms = 300;      // at stop, how long clients get to take their queues
  // The models the frames' distance is measured to, by name in each scene
  // (set_scene): "" or a name the scene lacks, none (null in the frames).
  std::string distance_surface, distance_curve;
  // Meshes above max_triangles are decimated for the page on the view's
  // decimation thread (display_mesh.hpp), never on the main or haptic one.
  DecimateOptions decimate;
  // The scene's scan plans (scan_plans_of the script's spec), by name in
  // each scene: the scene message's scan_plan, and the frames' scan
  // progress while a mode that follows the shown one is active.
  std::vector<ScanPlanRef> scan_plans;
};

// A page's `set` (docs/view.md), on its way to the session's main loop.
struct ParamChange {
  uint64_t client = 0;   // the server's id of the page that asked
  std::string id_json;   // the message's "id", as JSON text ("" without one)
  std::string param;     // "on_surface.stiffness"
  std::string value;     // "800 N/m", as typed
};

struct LiveViewCounters {
  ViewServerStats server;
  uint64_t frames = 0;          // frames the decimator made (each sent to every client)
  // The last frame made: the run's final tick once stop() has run (the
  // report's view.last_frame; the browser test compares the page with it).
  uint64_t last_tick = 0;
  double last_t = 0;            // s
  double last_master_f = 0;     // N, |composed master force|
};

// "HOST:PORT", "HOST", ":PORT", "PORT" or "" (the defaults) -> host and
// port; false with `error` for anything else.
bool parse_view_address(const std::string& text, std::string* host, uint16_t* port,
                        std::string* error);

// The page's directory: VFIX_WEB_DIR if set, else share/vfix/web beside the
// executable's bin/ (the build tree's and the install tree's layout).
std::filesystem::path default_web_dir();

class LiveView {
 public:
  // [main] Binds, and starts the server and the decimator; null with
  // `error` when the address cannot be bound. A non-loopback host gets a
  // token (in url()).
  static std::unique_ptr<LiveView> start(LiveViewOptions options, Telemetry& telemetry,
                                         std::string* error);
  ~LiveView();

  // The page's address (with ?token= when one is needed).
  std::string url() const;
  uint16_t port() const { return server_->port(); }

  // [main] Describe `g` to the page now (at start and after a swap), and
  // again whenever one of its models' generation changes (call
  // poll_scene every few ms: it compares generations and is cheap). A mesh
  // over the triangle budget goes "pending" until the decimation thread
  // has made its display mesh; poll_scene then sends the scene again (the
  // same generation) with it. The
  // frames' distances are to g's models from then on: call it with a new
  // generation before the old one is destroyed.
  void set_scene(const SceneGeneration& g);
  void poll_scene(const SceneGeneration& g);

  // [any] An exploration sample in contact (the exploration log's thread):
  // sent with the next frame as a "contacts" message, at most one per 5 ms
  // of loop time and 64 per message (the rest are skipped, not queued).
  void contact(double t, const Vec3& p_W, const Vec3& n_W, double f_N);

  // [any] An event for the page ("mode", "rule", "update", "warning").
  void event(double t, const std::string& kind, const std::string& text);

  // [main] The scene's plugin instances and their parameters, sent in the
  // scene message from the next set_scene on (docs/view.md, "instances").
  void set_params(std::vector<InstanceParams> instances);
  // [main] A new generation runs (a reload, a page's change): the page gets
  // its scene (set_scene) and an "update" event with `text`.
  void swapped(const SceneGeneration& g, const std::string& text);

  // Parameter changes (allow_changes): a page's `set` waits in a queue of
  // one between the server's thread and the session's main loop. While
  // one is queued or being applied, another is answered busy at once
  // (set_result ok:false, "busy":true); without allow_changes every `set`
  // is refused at once (read-only). Nothing of it touches the haptic thread.
  // [main] The queued change, taken out (it stays "pending" for other
  // pages' sets until answered).
  std::optional<ParamChange> take_change();
  // [main] The answer to a taken change: set_result to the page that asked
  // (ok, message); the next change may come.
  void answer_change(const ParamChange& change, bool ok, const std::string& message);

  // [main] Blocks until a page has connected (it is sent hello, the scene
  // and its meshes first) or `give_up` returns true (polled every 10 ms):
  // `vfix run --view-wait`, so that a page sees a run from its first tick.
  // True when a page connected.
  bool wait_for_client(const std::function<bool()>& give_up);
  // [main] Stops the decimator (which first sends a frame of the final
  // tick, if it has not yet), says `reason` to the page, closes.
  void stop(const std::string& reason);
  LiveViewCounters counters() const;
  // [any] The decimation thread's (tests; the replay's twin in replay_view).
  MeshDecimator& decimator() { return *decimator_; }

 private:
  LiveView(LiveViewOptions options, Telemetry& telemetry, std::unique_ptr<ViewServer> server);
  void run();
  uint64_t model_stamp(const SceneGeneration& g) const;
  std::string on_message(uint64_t client, const std::string& text);  // the server's thread
  void send_scene(const SceneGeneration& g);

  LiveViewOptions o_;
  Telemetry& telemetry_;
  std::unique_ptr<ViewServer> server_;
  std::unique_ptr<MeshDecimator> decimator_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> frames_{0};
  // The decimator's last frame (written by it, read by counters()).
  std::atomic<uint64_t> last_tick_{0};
  std::atomic<double> last_t_{0}, last_master_f_{0};
  mutable std::mutex names_mutex_;  // the decimator's names, replaced by set_scene (main)
  SceneNames names_;
  // The frames' distances (the decimator's, per frame): the models of the
  // current scene and the decimator's query caches. Under names_mutex_, and
  // queried under it: once set_scene returns, the decimator no longer
  // touches the previous scene's models (the caller may destroy them).
  const model::Model* distance_surface_ = nullptr;
  const model::Model* distance_curve_ = nullptr;
  vfix_query_cache surface_cache_{}, curve_cache_{};
  // The shown scan plan's model and the modes (by index) that follow it;
  // under names_mutex_ as the distances' models.
  const model::Model* scan_plan_ = nullptr;
  std::vector<uint32_t> scan_modes_;
  vfix_query_cache scan_cache_{};
  struct Contact { Vec3 p, n; double f; };
  std::vector<Contact> contacts_;     // under names_mutex_, taken by the decimator
  double last_contact_t_ = -1;        // under names_mutex_
  uint64_t names_version_ = 0;
  const SceneGeneration* scene_ = nullptr;  // main only
  uint64_t stamp_ = 0;                      // main only: the models' generations, summed
  uint64_t scene_generation_ = 0;           // main only
  std::vector<InstanceParams> instances_;   // main only
  std::mutex change_mutex_;                 // the queue of one: the server's thread and main
  std::optional<ParamChange> queued_;       // under change_mutex_
  bool change_pending_ = false;             // under change_mutex_: queued or being applied
  std::string pending_param_;               // under change_mutex_: for the busy answer
  bool pending_ = false;                    // main only: the scene sent lacks a decimated mesh
  uint64_t decimated_seen_ = 0;             // main only: the decimator's ready_count() then
};

}  // namespace vfix::view
