// The live view's HTTP + WebSocket server (docs/view.md): the page's static
// files, and at /ws the messages of the protocol. Boost.Beast, all of it in
// view_server.cpp (one translation unit: Beast costs ~5 s and 400 MB to
// compile), behind this header.
//
// Threads: the server runs its own I/O thread. Every call below may be made
// from any thread (they post to it); none waits for a client. Each client
// has a bounded send queue: a frame for a client whose queue holds
// `queue_frames` frames already is dropped and counted (in the client's
// next frame, `dropped`, and in stats()); other messages (scene, meshes,
// events) are kept, and a client that lets more than `queue_messages` of
// them pile up is disconnected. So a slow or stalled browser never backs
// up into the engine. Never on the haptic thread (it allocates).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace vfix::view {

struct ViewServerOptions {
  std::string host = "127.0.0.1";  // bind address (an IP address or "localhost")
  uint16_t port = 8765;            // 0: an ephemeral port (port() says which)
  std::filesystem::path web_dir;   // the page's files; empty or missing: 404 with a hint
  std::string token;               // required as ?token= when non-empty
  uint32_t queue_frames = 4;       // frames queued per client before dropping
  uint32_t queue_messages = 512;   // other messages queued before disconnecting
  // Bytes: the kernel's send buffer per WebSocket (SO_SNDBUF); 0 keeps the
  // system's (autotuned, up to net.ipv4.tcp_wmem's max). Frames drop once
  // the kernel's buffer and the queue are full.
  uint32_t send_buffer = 0;
};

struct ViewServerStats {
  uint64_t clients = 0;         // WebSocket clients that connected, over the run
  uint64_t clients_now = 0;     // connected now
  uint64_t frames_sent = 0;     // frames written, summed over clients
  uint64_t frames_dropped = 0;  // frames dropped for full queues, summed over clients
  uint64_t max_client_dropped = 0;  // the most one client dropped
  uint64_t refused = 0;         // requests refused by the access checks
  uint64_t disconnected = 0;    // clients closed for a full message queue
};

class ViewServer {
 public:
  // [main] Binds and starts the I/O thread; null with `error` set when the
  // address cannot be bound.
  static std::unique_ptr<ViewServer> start(const ViewServerOptions& options, std::string* error);
  ~ViewServer();  // stop() if not stopped
  ViewServer(const ViewServer&) = delete;
  ViewServer& operator=(const ViewServer&) = delete;

  uint16_t port() const noexcept;  // the bound port

  // [any] What a new client gets on connecting, in order: `hello`, then the
  // scene message and its binary meshes. set_scene also sends the new scene
  // and meshes to every connected client.
  void set_hello(std::string hello_json);
  // [any] Messages every new client gets after hello and before the scene
  // (a replay's timeline, a note on what it lacks); replaces the previous.
  // Sent only to clients that connect after the call.
  void set_intro(std::vector<std::string> messages);
  void set_scene(std::string scene_json, std::vector<std::string> meshes);
  // [any] A frame for every client, droppable. `frame_json` is an object;
  // the server adds each client's "dropped" count to it.
  void broadcast_frame(std::string frame_json);
  // [any] A message for every client, kept (events, contacts).
  void broadcast(std::string json);
  // [any] Page -> server text messages: the handler's return (if not
  // empty) is sent back to that client. Called on the I/O thread.
  void set_handler(std::function<std::string(const std::string&)> handler);
  // [any] The same with the sending client's id (unique over the server's
  // life), for an answer that comes later through send_to; replaces
  // set_handler's handler. Called on the I/O thread.
  void set_client_handler(std::function<std::string(uint64_t client, const std::string&)> handler);
  // [any] A kept message for one client; nothing if it has gone.
  void send_to(uint64_t client, std::string json);

  // [main] Sends `end_json` to every client, closes them (waiting at most
  // `grace_ms` for their queues), and stops the thread.
  void stop(const std::string& end_json, int grace_ms = 300);

  ViewServerStats stats() const;

  struct Impl;

 private:
  explicit ViewServer(std::shared_ptr<Impl> impl);
  std::shared_ptr<Impl> impl_;
};

}  // namespace vfix::view
