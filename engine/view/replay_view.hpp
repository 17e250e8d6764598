// `vfix view BAG`: a recording replayed in the live view's page (docs/view.md,
// "Replay"). The same server (view_server.hpp) and protocol as the live
// view, with source "replay": a `timeline` {t0, t1} after hello, frames
// built from the bag's ticks at display rate, mode events from the bag's
// mode changes, and the page's seek / play / pause / speed obeyed.
//
// One playhead for every page: a seek, play, pause or speed from any page
// moves it for all of them. It rests at t0 until the first page connects,
// then plays at the given speed; at t1 it stops (or, with `once`, the replay
// ends: finished() turns true). A frame shows the last tick at or before the
// playhead.
//
// Threads: the replay thread makes the frames; the page's messages arrive
// on the server's I/O thread; the playhead is shared under a mutex. Nothing
// here waits for a page (the server drops frames for a slow one).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <vfix/abi.h>

#include "record/trial_bag.hpp"
#include "view/display_mesh.hpp"
#include "view/frames.hpp"
#include "view/view_server.hpp"

namespace vfix::model {
class Model;
class ModelLibrary;
}  // namespace vfix::model

namespace vfix::view {

// The scene a replay shows: models from the recording's script, or none.
struct ReplayScene {
  const model::ModelLibrary* library = nullptr;  // null: no models (say why in `note`)
  const model::Model* surface = nullptr;         // the frames' distance.surface (signed), or null
  const model::Model* curve = nullptr;           // the frames' distance.path, or null
  std::vector<std::string> fixture_plugins;      // by the bag's fixture index; "" unknown
  // The script's scan plans (scan_plans_of its spec): the scene message's
  // scan_plan, and the frames' scan progress from the bag's slave while
  // the bag's mode follows the shown one.
  std::vector<ScanPlanRef> scan_plans;
  std::string note;  // a "warning" event each page gets after the timeline (empty: none)
};

struct ReplayOptions {
  ViewServerOptions server;      // a non-loopback host gets a token, as the live view's
  double rate_hz = 30;           // frames per second to the page
  double speed = 1;              // the playhead's initial speed (replay s per wall s)
  bool once = false;             // end after one play-through (finished())
  std::string script;            // hello's
  int stop_grace_ms = 300;
  DecimateOptions decimate;      // the bag's large meshes, as the live view's
};

struct ReplayCounters {
  ViewServerStats server;
  uint64_t frames = 0;  // frames made (each sent to every client)
  uint64_t seeks = 0;   // seeks obeyed
};

// The playhead's state (for tests and the command's summary).
struct Playhead {
  double t = 0;      // s, in the bag's time
  bool playing = false;
  double speed = 1;
  bool started = false;  // a page connected: the playhead moves
};

class ReplayView {
 public:
  // [main] Binds, sends hello/timeline/scene to each page as it connects,
  // and starts the replay thread; null with `error` when the bag has no
  // ticks or the address cannot be bound. `scene`'s models must outlive
  // the view.
  static std::unique_ptr<ReplayView> start(ReplayOptions options, record::TrialBag bag,
                                           ReplayScene scene, std::string* error);
  ~ReplayView();
  ReplayView(const ReplayView&) = delete;
  ReplayView& operator=(const ReplayView&) = delete;

  std::string url() const;  // with ?token= when one is needed
  uint16_t port() const { return server_->port(); }
  double t0() const { return bag_.t.front(); }
  double t1() const { return bag_.t.back(); }

  // [any] The page's messages, as the server hands them over (public for
  // tests): seek {t}, play, pause, speed {x}; the reply (if any) for that
  // page.
  std::string handle(const std::string& text);

  Playhead playhead() const;
  // [any] With `once`: the playhead reached t1 and the last frame went out.
  bool finished() const { return finished_.load(std::memory_order_acquire); }
  // [main] Stops the replay thread, says `reason` to the pages, closes.
  void stop(const std::string& reason);
  ReplayCounters counters() const;
  // [any] The decimation thread of the bag's large meshes (tests).
  MeshDecimator& decimator() { return *decimator_; }

 private:
  ReplayView(ReplayOptions options, record::TrialBag bag, ReplayScene scene,
             std::unique_ptr<ViewServer> server);
  void run();
  void send_scene();  // the constructor's, then the replay thread's
  std::string frame(std::size_t i, std::size_t from, const Playhead& p);

  ReplayOptions o_;
  record::TrialBag bag_;
  ReplayScene scene_;
  std::vector<std::string> mode_names_;
  std::unique_ptr<ViewServer> server_;
  std::vector<SceneFixture> fixtures_;
  std::unique_ptr<MeshDecimator> decimator_;
  bool pending_ = false;         // the scene sent lacks a decimated mesh
  uint64_t decimated_seen_ = 0;  // the decimator's ready_count() then
  mutable std::mutex mutex_;  // the playhead, set by the page (I/O thread) and the replay thread
  Playhead head_;
  bool seeked_ = false;       // under mutex_: the next frame starts afresh
  std::atomic<bool> stop_{false}, finished_{false};
  std::atomic<uint64_t> frames_{0}, seeks_{0};
  vfix_query_cache surface_cache_{}, curve_cache_{};  // the replay thread's
  const model::Model* scan_plan_ = nullptr;  // the shown scan plan's model, or null
  std::vector<std::string> scan_modes_;      // the modes that follow it
  vfix_query_cache scan_cache_{};             // the replay thread's
  std::thread thread_;
};

}  // namespace vfix::view
