// The one translation unit with Boost.Beast (view_server.hpp says why).
// Everything runs on the server's I/O thread; the public calls post to it.
#include "view/view_server.hpp"

#include <atomic>
#include <chrono>
#include <deque>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include "view/access.hpp"

namespace vfix::view {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

namespace {

struct Out {
  std::shared_ptr<const std::string> data;
  bool binary = false;
  bool frame = false;
  bool close_after = false;
};

const char* content_type(const std::filesystem::path& p) {
  const std::string e = p.extension().string();
  if (e == ".html") return "text/html; charset=utf-8";
  if (e == ".js" || e == ".mjs") return "text/javascript; charset=utf-8";
  if (e == ".css") return "text/css; charset=utf-8";
  if (e == ".json" || e == ".map") return "application/json";
  if (e == ".png") return "image/png";
  if (e == ".svg") return "image/svg+xml";
  return "application/octet-stream";
}

}  // namespace

class WsClient;
class HttpSession;

// The clients' and sessions' handlers point at this state by a plain
// pointer: it outlives every handler that runs (stop() joins the thread and
// runs the cancelled handlers out before ~ViewServer), and the handlers
// never run after, so no ownership cycle keeps it (and the meshes) alive.
struct ViewServer::Impl {
  ViewServerOptions options;
  AccessPolicy policy;
  asio::io_context ioc{1};
  tcp::acceptor acceptor{ioc};
  std::thread thread;
  uint16_t port = 0;
  std::atomic<bool> stopped{false};  // set by stop(): later posts are not made

  // I/O thread only.
  std::set<std::shared_ptr<WsClient>> clients;
  std::vector<std::weak_ptr<HttpSession>> https;  // closed at stop
  std::shared_ptr<const std::string> hello;
  std::vector<std::shared_ptr<const std::string>> intro;
  std::shared_ptr<const std::string> scene;
  std::vector<std::shared_ptr<const std::string>> meshes;
  std::function<std::string(const std::string&)> handler;
  std::function<std::string(uint64_t, const std::string&)> client_handler;
  uint64_t next_client = 1;

  std::atomic<uint64_t> n_clients{0}, n_now{0}, frames_sent{0}, frames_dropped{0},
      max_dropped{0}, refused{0}, disconnected{0};

  void accept();
  void greet(WsClient& c);
  void remove(const std::shared_ptr<WsClient>& c);
};

class WsClient : public std::enable_shared_from_this<WsClient> {
 public:
  WsClient(tcp::socket socket, ViewServer::Impl* server)
      : ws_(std::move(socket)), server_(std::move(server)), id_(server_->next_client++) {}

  uint64_t id() const { return id_; }

  void start(http::request<http::string_body> req) {
    {
      // Small messages go at once: with Nagle a set_result or frame written
      // while an earlier one is unacknowledged waits for the page's delayed
      // ACK (40 ms on Linux).
      beast::error_code ec;
      beast::get_lowest_layer(ws_).socket().set_option(tcp::no_delay(true), ec);
    }
    if (server_->options.send_buffer > 0) {
      beast::error_code ec;
      beast::get_lowest_layer(ws_).socket().set_option(
          asio::socket_base::send_buffer_size(static_cast<int>(server_->options.send_buffer)), ec);
    }
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.async_accept(req, [self = shared_from_this()](beast::error_code ec) {
      if (ec) return;
      self->open_ = true;
      self->server_->clients.insert(self);
      self->server_->n_clients.fetch_add(1);
      self->server_->n_now.fetch_add(1);
      self->server_->greet(*self);
      self->read();
    });
  }

  void send(Out out) {
    if (!open_ || closing_) return;
    if (out.frame) {
      if (frames_queued_ >= server_->options.queue_frames) {
        ++dropped_;
        server_->frames_dropped.fetch_add(1);
        uint64_t m = server_->max_dropped.load();
        while (dropped_ > m && !server_->max_dropped.compare_exchange_weak(m, dropped_)) {
        }
        return;
      }
      ++frames_queued_;
    } else if (queue_.size() - frames_queued_ >= server_->options.queue_messages) {
      // Too far behind on messages that cannot be dropped: let it go.
      server_->disconnected.fetch_add(1);
      close();
      return;
    }
    queue_.push_back(std::move(out));
    if (!writing_) write_next();
  }

  // The frame with this client's drop count: `{"type":"frame",...}` ->
  // `{"type":"frame",...,"dropped":n}`.
  void send_frame(const std::string& frame) {
    if (!open_ || closing_) return;
    if (frames_queued_ >= server_->options.queue_frames) {
      send(Out{nullptr, false, true, false});  // counts the drop
      return;
    }
    auto text = std::make_shared<std::string>(frame, 0, frame.empty() ? 0 : frame.size() - 1);
    *text += ",\"dropped\":" + std::to_string(dropped_) + "}";
    send(Out{std::move(text), false, true, false});
  }

  void close() {
    if (closing_) return;
    closing_ = true;
    beast::error_code ec;
    beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_both, ec);
    beast::get_lowest_layer(ws_).socket().close(ec);
  }

  bool idle() const { return queue_.empty(); }

 private:
  void write_next() {
    if (queue_.empty() || closing_) {
      writing_ = false;
      return;
    }
    writing_ = true;
    const Out& o = queue_.front();
    ws_.binary(o.binary);
    ws_.async_write(asio::buffer(*o.data), [self = shared_from_this()](beast::error_code ec,
                                                                       std::size_t) {
      Out done = std::move(self->queue_.front());
      self->queue_.pop_front();
      if (done.frame) {
        --self->frames_queued_;
        self->server_->frames_sent.fetch_add(1);
      }
      if (ec) {
        self->writing_ = false;
        self->close();
        return;
      }
      if (done.close_after) {
        self->writing_ = false;
        self->closing_ = true;
        self->ws_.async_close(websocket::close_code::normal, [self](beast::error_code) {});
        return;
      }
      self->write_next();
    });
  }

  void read() {
    ws_.async_read(rbuf_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) {
        self->open_ = false;
        self->close();
        self->server_->remove(self);
        return;
      }
      std::string msg = beast::buffers_to_string(self->rbuf_.data());
      self->rbuf_.consume(self->rbuf_.size());
      if (self->server_->client_handler || self->server_->handler) {
        std::string reply = self->server_->client_handler
                                ? self->server_->client_handler(self->id_, msg)
                                : self->server_->handler(msg);
        if (!reply.empty())
          self->send(Out{std::make_shared<const std::string>(std::move(reply)), false, false,
                         false});
      }
      self->read();
    });
  }

  websocket::stream<beast::tcp_stream> ws_;
  ViewServer::Impl* server_;
  uint64_t id_;
  beast::flat_buffer rbuf_;
  std::deque<Out> queue_;
  uint32_t frames_queued_ = 0;
  uint64_t dropped_ = 0;
  bool open_ = false, writing_ = false, closing_ = false;
};

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket socket, ViewServer::Impl* server)
      : stream_(std::move(socket)), server_(std::move(server)) {}

  void cancel() {
    beast::error_code ec;
    stream_.socket().close(ec);
  }

  void read() {
    req_ = {};
    stream_.expires_after(std::chrono::seconds(30));
    http::async_read(stream_, buf_, req_, [self = shared_from_this()](beast::error_code ec,
                                                                      std::size_t) {
      if (ec) return;  // closed, timed out, or not HTTP: nothing to answer
      self->handle();
    });
  }

 private:
  void respond(http::status status, std::string body, const char* type, bool head = false) {
    auto res = std::make_shared<http::response<http::string_body>>(status, req_.version());
    res->set(http::field::server, "vfix");
    res->set(http::field::content_type, type);
    res->set(http::field::cache_control, "no-store");
    res->keep_alive(req_.keep_alive());
    res->body() = std::move(body);
    res->prepare_payload();
    if (head) res->body().clear();
    http::async_write(stream_, *res, [self = shared_from_this(), res](beast::error_code ec,
                                                                      std::size_t) {
      if (ec || !res->keep_alive()) {
        beast::error_code ignored;
        self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
        return;
      }
      self->read();
    });
  }

  void handle() {
    const std::string target(req_.target());
    const auto sv = [](beast::string_view v) { return std::string_view(v.data(), v.size()); };
    const bool upgrade = websocket::is_upgrade(req_);
    const AccessDecision d =
        check_access(server_->policy, target, sv(req_[http::field::host]),
                     sv(req_[http::field::origin]), upgrade);
    if (d.status != 0) {
      server_->refused.fetch_add(1);
      respond(static_cast<http::status>(d.status), "vfix view: " + d.why + "\n",
              "text/plain; charset=utf-8");
      return;
    }
    const std::string path(target_path(target));
    if (upgrade) {
      if (path != "/ws") {
        respond(http::status::not_found, "vfix view: the WebSocket is at /ws\n", "text/plain");
        return;
      }
      stream_.expires_never();
      std::make_shared<WsClient>(stream_.release_socket(), server_)->start(std::move(req_));
      return;
    }
    if (req_.method() != http::verb::get && req_.method() != http::verb::head) {
      respond(http::status::method_not_allowed, "vfix view: GET or HEAD only\n", "text/plain");
      return;
    }
    // Only names made of safe characters, no "..": the files of web_dir.
    std::string rel = path == "/" ? "index.html" : path.substr(1);
    bool ok = !rel.empty() && rel.find("..") == std::string::npos && rel.front() != '/';
    for (char c : rel)
      ok = ok && ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                  c == '.' || c == '_' || c == '-' || c == '/');
    const std::filesystem::path file = server_->options.web_dir / rel;
    std::error_code ec;
    if (!ok || server_->options.web_dir.empty() || !std::filesystem::is_regular_file(file, ec)) {
      std::string why = "vfix view: no " + path + "\n";
      if (rel == "index.html")
        why += "the page is not installed: looked in '" + server_->options.web_dir.string() +
               "' (share/vfix/web next to the vfix executable's bin/)\n";
      respond(http::status::not_found, why, "text/plain; charset=utf-8");
      return;
    }
    std::ifstream in(file, std::ios::binary);
    std::ostringstream body;
    body << in.rdbuf();
    respond(http::status::ok, body.str(), content_type(file), req_.method() == http::verb::head);
  }

  beast::tcp_stream stream_;
  ViewServer::Impl* server_;
  beast::flat_buffer buf_;
  http::request<http::string_body> req_;
};

void ViewServer::Impl::accept() {
  acceptor.async_accept([self = this](beast::error_code ec, tcp::socket socket) {
    if (ec) return;  // the acceptor closed (stop)
    auto h = std::make_shared<HttpSession>(std::move(socket), self);
    // Forget the ended ones now and then: the list stays short.
    if (self->https.size() > 64)
      std::erase_if(self->https, [](const std::weak_ptr<HttpSession>& w) { return w.expired(); });
    self->https.push_back(h);
    h->read();
    self->accept();
  });
}

void ViewServer::Impl::greet(WsClient& c) {
  if (hello) c.send(Out{hello, false, false, false});
  for (const auto& m : intro) c.send(Out{m, false, false, false});
  if (scene) {
    c.send(Out{scene, false, false, false});
    for (const auto& m : meshes) c.send(Out{m, true, false, false});
  }
}

void ViewServer::Impl::remove(const std::shared_ptr<WsClient>& c) {
  if (clients.erase(c) > 0) n_now.fetch_sub(1);
}

ViewServer::ViewServer(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}

std::unique_ptr<ViewServer> ViewServer::start(const ViewServerOptions& options,
                                              std::string* error) {
  auto impl = std::make_shared<Impl>();
  impl->options = options;
  try {
    const std::string host = options.host == "localhost" ? "127.0.0.1" : options.host;
    const tcp::endpoint ep(asio::ip::make_address(host), options.port);
    impl->acceptor.open(ep.protocol());
    impl->acceptor.set_option(asio::socket_base::reuse_address(true));
    impl->acceptor.bind(ep);
    impl->acceptor.listen(asio::socket_base::max_listen_connections);
    impl->port = impl->acceptor.local_endpoint().port();
  } catch (const std::exception& e) {
    if (error != nullptr)
      *error = "cannot listen on " + options.host + ":" + std::to_string(options.port) + ": " +
               e.what();
    return nullptr;
  }
  impl->policy = AccessPolicy{options.host, impl->port, options.token};
  impl->accept();
  impl->thread = std::thread([i = impl.get()] {
    // An exception here is a bug of this file, not of a client (every
    // handler takes its error code): end the view, never the run.
    try {
      i->ioc.run();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "vfix view: the server stopped: %s\n", e.what());
    }
  });
  return std::unique_ptr<ViewServer>(new ViewServer(std::move(impl)));
}

ViewServer::~ViewServer() {
  if (!impl_->stopped) stop("{\"type\":\"end\",\"reason\":\"stopped\"}", 0);
}

uint16_t ViewServer::port() const noexcept { return impl_->port; }

void ViewServer::set_hello(std::string hello_json) {
  if (impl_->stopped.load()) return;
  auto msg = std::make_shared<const std::string>(std::move(hello_json));
  asio::post(impl_->ioc, [i = impl_.get(), msg] { i->hello = msg; });
}

void ViewServer::set_intro(std::vector<std::string> messages) {
  if (impl_->stopped.load()) return;
  auto list = std::make_shared<std::vector<std::shared_ptr<const std::string>>>();
  for (std::string& m : messages) list->push_back(std::make_shared<const std::string>(std::move(m)));
  asio::post(impl_->ioc, [i = impl_.get(), list] { i->intro = *list; });
}

void ViewServer::set_scene(std::string scene_json, std::vector<std::string> meshes) {
  if (impl_->stopped.load()) return;
  auto scene = std::make_shared<const std::string>(std::move(scene_json));
  auto blobs = std::make_shared<std::vector<std::shared_ptr<const std::string>>>();
  for (std::string& m : meshes) blobs->push_back(std::make_shared<const std::string>(std::move(m)));
  asio::post(impl_->ioc, [i = impl_.get(), scene, blobs] {
    i->scene = scene;
    i->meshes = *blobs;
    for (const auto& c : std::vector<std::shared_ptr<WsClient>>(i->clients.begin(), i->clients.end())) {
      c->send(Out{scene, false, false, false});
      for (const auto& m : *blobs) c->send(Out{m, true, false, false});
    }
  });
}

void ViewServer::broadcast_frame(std::string frame_json) {
  if (impl_->stopped.load()) return;
  auto msg = std::make_shared<const std::string>(std::move(frame_json));
  asio::post(impl_->ioc, [i = impl_.get(), msg] {
    for (const auto& c : std::vector<std::shared_ptr<WsClient>>(i->clients.begin(), i->clients.end()))
      c->send_frame(*msg);
  });
}

void ViewServer::broadcast(std::string json) {
  if (impl_->stopped.load()) return;
  auto msg = std::make_shared<const std::string>(std::move(json));
  asio::post(impl_->ioc, [i = impl_.get(), msg] {
    for (const auto& c : std::vector<std::shared_ptr<WsClient>>(i->clients.begin(), i->clients.end()))
      c->send(Out{msg, false, false, false});
  });
}

void ViewServer::set_handler(std::function<std::string(const std::string&)> handler) {
  asio::post(impl_->ioc, [i = impl_.get(), h = std::move(handler)]() mutable { i->handler = std::move(h); });
}

void ViewServer::set_client_handler(
    std::function<std::string(uint64_t, const std::string&)> handler) {
  asio::post(impl_->ioc,
             [i = impl_.get(), h = std::move(handler)]() mutable { i->client_handler = std::move(h); });
}

void ViewServer::send_to(uint64_t client, std::string json) {
  if (impl_->stopped.load()) return;
  auto msg = std::make_shared<const std::string>(std::move(json));
  asio::post(impl_->ioc, [i = impl_.get(), client, msg] {
    for (const auto& c : i->clients)
      if (c->id() == client) {
        c->send(Out{msg, false, false, false});
        return;
      }
  });
}

void ViewServer::stop(const std::string& end_json, int grace_ms) {
  if (impl_->stopped.exchange(true)) return;
  auto msg = std::make_shared<const std::string>(end_json);
  asio::post(impl_->ioc, [i = impl_.get(), msg] {
    beast::error_code ec;
    i->acceptor.close(ec);
    for (const auto& c : i->clients) c->send(Out{msg, false, false, true});
  });
  // The clients that read get their end and a close; a stalled one is cut.
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(grace_ms);
  while (std::chrono::steady_clock::now() < until) {
    auto idle = std::make_shared<std::atomic<bool>>(false);
    asio::post(impl_->ioc, [i = impl_.get(), idle] {
      bool all = true;
      for (const auto& c : i->clients) all = all && c->idle();
      idle->store(all);
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (idle->load()) break;
  }
  asio::post(impl_->ioc, [i = impl_.get()] {
    for (const auto& c : i->clients) c->close();
    i->clients.clear();
    i->n_now.store(0);
    for (const auto& w : i->https)
      if (auto h = w.lock()) h->cancel();
    i->https.clear();
  });
  // With every socket closed the loop runs out of work and returns; a
  // handler that does not is cut off after a moment.
  const auto cut = std::chrono::steady_clock::now() + std::chrono::milliseconds(200);
  while (!impl_->ioc.stopped() && std::chrono::steady_clock::now() < cut)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  impl_->ioc.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
  // The handlers still queued hold the clients and this state: run them out
  // (each sees its error) so that nothing keeps the other alive.
  impl_->ioc.restart();
  impl_->ioc.poll();
}

ViewServerStats ViewServer::stats() const {
  ViewServerStats s;
  s.clients = impl_->n_clients.load();
  s.clients_now = impl_->n_now.load();
  s.frames_sent = impl_->frames_sent.load();
  s.frames_dropped = impl_->frames_dropped.load();
  s.max_client_dropped = impl_->max_dropped.load();
  s.refused = impl_->refused.load();
  s.disconnected = impl_->disconnected.load();
  return s;
}

}  // namespace vfix::view
