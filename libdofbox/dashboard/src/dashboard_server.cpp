// The dashboard's HTTP + WebSocket server (Boost.Beast) and its bus thread. Beast and
// Asio stay in this file: the public header names neither.
//
// Threads: the network runs on the calling thread (one io_context); every bus
// transaction runs on the bus thread (DashboardBench). They meet in Hub: the network
// queues checked requests for the bus thread; the bus thread hands messages back with
// net::post, so every session is only ever touched on the network thread.
#include "dofbox/dashboard/dashboard.hpp"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <deque>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "dofbox/base/clock.hpp"
#include "dofbox/base/errors.hpp"
#include "dofbox/base/install_paths.hpp"
#include "dofbox/base/interrupt.hpp"
#include "dofbox/bus/port_holders.hpp"
#include "dofbox/dashboard/dashboard_bench.hpp"
#include "dofbox/dashboard/dashboard_messages.hpp"
#include "dofbox/dashboard/step_model.hpp"
#include "dofbox/lab/cli_checks.hpp"

namespace dofbox {

namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using nlohmann::json;

/// A page may send this many messages at once, then kMessageRate_per_s.
constexpr double kMessageBurst = 100.0;
constexpr double kMessageRate_per_s = 50.0;
/// Requests waiting for the bus thread, at most; beyond, a request is refused.
constexpr std::size_t kMaxQueuedRequests = 32;
/// A page that cannot keep up: messages waiting to be written to it, at most.
constexpr std::size_t kMaxQueuedWrites = 256;

// ---- the page's files ----

struct PageFile {
  std::string content_type;
  std::string body;
};

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw Error(fmt::format("{} not found{}", path.string(),
                            path.string().find("vendor") != std::string::npos
                                ? ": the plotting library is missing; run scripts/install-deps.sh (it installs uPlot "
                                  "from the npm registry into data/dashboard/vendor/)"
                                : ""));
  }
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// URL path -> file, read once at the start: a missing file stops the program before
/// the URL is printed, and no request can name a file outside this list.
std::map<std::string, PageFile> load_page_files() {
  const std::filesystem::path dir = data_directory() / "dashboard";
  const std::filesystem::path uplot = dir / "vendor" / "node_modules" / "uplot" / "dist";
  std::map<std::string, PageFile> files;
  files["/"] = {"text/html; charset=utf-8", read_file(dir / "index.html")};
  files["/dashboard.js"] = {"text/javascript; charset=utf-8", read_file(dir / "dashboard.js")};
  files["/dashboard.css"] = {"text/css; charset=utf-8", read_file(dir / "dashboard.css")};
  files["/uPlot.iife.min.js"] = {"text/javascript; charset=utf-8", read_file(uplot / "uPlot.iife.min.js")};
  files["/uPlot.min.css"] = {"text/css; charset=utf-8", read_file(uplot / "uPlot.min.css")};
  return files;
}

class Hub;

// ---- one page's WebSocket ----

class PageSession : public std::enable_shared_from_this<PageSession> {
 public:
  PageSession(tcp::socket&& socket, Hub& hub, std::uint64_t id) : ws_(std::move(socket)), hub_(hub), id_(id) {}

  void run(http::request<http::string_body> request);
  void send(std::shared_ptr<const std::string> message, bool droppable);
  void close();
  std::uint64_t id() const { return id_; }

  /// Token bucket: false when the page sends faster than the server takes messages.
  bool take_token() {
    const auto now = std::chrono::steady_clock::now();
    tokens_ = std::min(kMessageBurst,
                       tokens_ + kMessageRate_per_s * std::chrono::duration<double>(now - last_token_).count());
    last_token_ = now;
    if (tokens_ < 1.0) return false;
    tokens_ -= 1.0;
    return true;
  }

 private:
  void read_next();
  void write_next();

  websocket::stream<beast::tcp_stream> ws_;
  Hub& hub_;
  std::uint64_t id_;
  beast::flat_buffer buffer_;
  std::deque<std::pair<std::shared_ptr<const std::string>, bool>> writes_;
  bool writing_{false};
  bool open_{false};
  double tokens_{kMessageBurst};
  std::chrono::steady_clock::time_point last_token_{std::chrono::steady_clock::now()};
};

// ---- the meeting point of the network and the bus thread ----

struct QueuedRequest {
  std::uint64_t session{};
  DashboardRequest request;
};

class Hub {
 public:
  explicit Hub(net::io_context& io) : io_(io) {}

  // -- network thread --
  void join(const std::shared_ptr<PageSession>& s) {
    sessions_[s->id()] = s;
    if (!controller_) controller_ = s->id();
    send_role(*s);
    if (!state_.empty()) s->send(std::make_shared<const std::string>(state_), false);
    if (bench_ready_) enqueue(s->id(), DashboardRequest{std::nullopt, RefreshRequest{}});
  }

  void leave(std::uint64_t id) {
    if (sessions_.erase(id) == 0) return;
    if (controller_ != id) return;
    controller_.reset();
    stop_requested_ = true;
    enqueue(id, DashboardRequest{std::nullopt, StopAllRequest{}}, /*from_page=*/false);
    std::fprintf(stderr, "dashboard: the page that held the controls closed or lost its connection: motors off\n");
    if (!sessions_.empty()) {
      controller_ = sessions_.begin()->first;
      if (auto next = sessions_.begin()->second.lock()) send_role(*next);
    }
  }

  void on_message(PageSession& s, const std::string& text, bool binary) {
    const auto refuse = [&](std::optional<std::int64_t> id, const std::string& why) {
      ++refusals_;
      s.send(std::make_shared<const std::string>(refusal_message(id, why)), false);
    };
    if (!s.take_token()) {
      refuse(std::nullopt, fmt::format("too many messages: a page may send {:g} at once, then {:g} a second; this one "
                                       "was not carried out", kMessageBurst, kMessageRate_per_s));
      return;
    }
    try {
      if (binary) throw RefusedRequest(std::nullopt, "a binary WebSocket message: the dashboard takes JSON text");
      if (!bench_ready_) {
        throw RefusedRequest(std::nullopt, fmt::format("the bench is not open yet: {}", port_text_));
      }
      DashboardRequest r = parse_dashboard_request(text, modules_);
      if (controller_ != s.id()) {
        throw RefusedRequest(r.id, "view only: another page holds the controls (close it to take them over)");
      }
      if (std::holds_alternative<StopAllRequest>(r.what)) stop_requested_ = true;
      const std::optional<std::int64_t> id = r.id;
      if (!enqueue(s.id(), std::move(r))) {
        throw RefusedRequest(id, fmt::format("the bench is busy: {} requests wait already; this one was not "
                                               "carried out", kMaxQueuedRequests));
      }
    } catch (const RefusedRequest& e) {
      refuse(e.id(), e.what());
    }
  }

  // -- bus thread (everything that reaches the sessions goes through post) --
  void publish(const std::string& message, bool droppable) {
    auto shared = std::make_shared<const std::string>(message);
    net::post(io_, [this, shared, droppable] {
      for (auto& [id, weak] : sessions_) {
        if (auto s = weak.lock()) s->send(shared, droppable);
      }
    });
  }
  /// A message every page sees on connecting too (the hello, or the port's state).
  void set_state(const std::string& message, bool ready, std::vector<std::uint8_t> modules, std::string port_text) {
    net::post(io_, [this, message, ready, modules = std::move(modules), port_text = std::move(port_text)] {
      state_ = message;
      bench_ready_ = ready;
      modules_ = modules;
      port_text_ = port_text;
      for (auto& [id, weak] : sessions_) {
        if (auto s = weak.lock()) {
          s->send(std::make_shared<const std::string>(message), false);
          if (ready) enqueue(id, DashboardRequest{std::nullopt, RefreshRequest{}});
        }
      }
    });
  }
  void reply(std::uint64_t session, const std::string& message) {
    net::post(io_, [this, session, message] {
      const auto it = sessions_.find(session);
      if (it == sessions_.end()) return;
      if (auto s = it->second.lock()) s->send(std::make_shared<const std::string>(message), false);
    });
  }
  std::optional<QueuedRequest> next_request() {
    std::lock_guard lock(mutex_);
    if (queue_.empty()) return std::nullopt;
    QueuedRequest r = std::move(queue_.front());
    queue_.pop_front();
    return r;
  }
  bool take_stop_request() { return stop_requested_.exchange(false); }
  bool stop_pending() const { return stop_requested_.load(); }
  void stop_network() {
    net::post(io_, [this] {
      for (auto& [id, weak] : sessions_) {
        if (auto s = weak.lock()) s->close();
      }
      if (on_stop) on_stop();
    });
  }
  std::function<void()> on_stop;

 private:
  bool enqueue(std::uint64_t session, DashboardRequest r, bool from_page = true) {
    std::lock_guard lock(mutex_);
    if (from_page && queue_.size() >= kMaxQueuedRequests) return false;
    queue_.push_back({session, std::move(r)});
    return true;
  }
  void send_role(PageSession& s) {
    const bool controls = controller_ == s.id();
    s.send(std::make_shared<const std::string>(
               json{{"type", "role"},
                    {"controller", controls},
                    {"text", controls ? "this page holds the controls"
                                      : "view only: another page holds the controls"}}
                   .dump()),
           false);
  }

  net::io_context& io_;
  // Network thread only.
  std::map<std::uint64_t, std::weak_ptr<PageSession>> sessions_;
  std::optional<std::uint64_t> controller_;
  std::string state_;
  bool bench_ready_{false};
  std::vector<std::uint8_t> modules_;
  std::string port_text_{"opening"};
  std::size_t refusals_{};
  // Shared.
  std::mutex mutex_;
  std::deque<QueuedRequest> queue_;
  std::atomic<bool> stop_requested_{false};
};

void PageSession::run(http::request<http::string_body> request) {
  websocket::stream_base::timeout t{};
  t.handshake_timeout = std::chrono::seconds(5);
  t.idle_timeout = std::chrono::milliseconds(static_cast<int>(kPageTimeout_s * 1000));
  t.keep_alive_pings = true;
  beast::get_lowest_layer(ws_).expires_never();
  ws_.set_option(t);
  // Far above kMaxMessageBytes: a long message is refused in words, not by a dropped line.
  ws_.read_message_max(1 << 20);
  ws_.async_accept(request, [self = shared_from_this()](beast::error_code ec) {
    if (ec) return;
    self->open_ = true;
    self->hub_.join(self);
    self->read_next();
  });
}

void PageSession::read_next() {
  ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
    if (ec) {
      self->open_ = false;
      self->hub_.leave(self->id_);
      return;
    }
    self->hub_.on_message(*self, beast::buffers_to_string(self->buffer_.data()), !self->ws_.got_text());
    self->buffer_.consume(self->buffer_.size());
    self->read_next();
  });
}

void PageSession::send(std::shared_ptr<const std::string> message, bool droppable) {
  if (!open_) return;
  if (droppable && writes_.size() >= kMaxQueuedWrites) return;  // a page that cannot keep up loses samples, not replies
  writes_.emplace_back(std::move(message), droppable);
  if (!writing_) write_next();
}

void PageSession::write_next() {
  if (writes_.empty() || !open_) {
    writing_ = false;
    return;
  }
  writing_ = true;
  ws_.text(true);
  ws_.async_write(net::buffer(*writes_.front().first), [self = shared_from_this()](beast::error_code ec, std::size_t) {
    self->writes_.pop_front();
    if (ec) {
      self->writing_ = false;
      return;  // the read side sees the error too and leaves
    }
    self->write_next();
  });
}

void PageSession::close() {
  if (!open_) return;
  open_ = false;
  ws_.async_close(websocket::close_code::going_away, [self = shared_from_this()](beast::error_code) {});
}

// ---- plain HTTP: the page's files, and the upgrade to the WebSocket ----

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket&& socket, const std::map<std::string, PageFile>& files, Hub& hub, bool loopback,
              std::atomic<std::uint64_t>& ids)
      : stream_(std::move(socket)), files_(files), hub_(hub), loopback_(loopback), ids_(ids) {}

  void run() { read_next(); }

 private:
  void read_next() {
    request_ = {};
    stream_.expires_after(std::chrono::seconds(30));
    http::async_read(stream_, buffer_, request_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return;
      self->handle();
    });
  }

  /// A browser sends the page's Origin with the upgrade: a WebSocket opened by some
  /// other site (in the same browser) is refused, so that no web page can drive the
  /// motors. On loopback the Host must be the loopback name too (DNS rebinding).
  bool trusted() const {
    const std::string host(request_[http::field::host]);
    if (loopback_) {
      const auto colon = host.rfind(':');
      const std::string name = host.substr(0, colon);
      if (name != "127.0.0.1" && name != "localhost" && name != "[::1]") return false;
    }
    const auto origin = request_.find(http::field::origin);
    return origin == request_.end() || std::string(origin->value()) == "http://" + host;
  }

  void handle() {
    const std::string target(request_.target());
    if (websocket::is_upgrade(request_)) {
      if (target != "/ws" || !trusted()) {
        respond(http::status::forbidden, "text/plain", "WebSocket refused: only the dashboard's own page may connect\n");
        return;
      }
      std::make_shared<PageSession>(stream_.release_socket(), hub_, ++ids_)->run(std::move(request_));
      return;
    }
    if (request_.method() != http::verb::get && request_.method() != http::verb::head) {
      respond(http::status::method_not_allowed, "text/plain", "GET only\n");
      return;
    }
    const std::string path = target.substr(0, target.find('?'));
    const auto it = files_.find(path == "/index.html" ? "/" : path);
    if (it == files_.end() || !trusted()) {
      respond(http::status::not_found, "text/plain", fmt::format("{}: not a file of the dashboard\n", path));
      return;
    }
    respond(http::status::ok, it->second.content_type, it->second.body);
  }

  void respond(http::status status, const std::string& type, const std::string& body) {
    auto response = std::make_shared<http::response<http::string_body>>(status, request_.version());
    response->set(http::field::server, "dofbox dashboard");
    response->set(http::field::content_type, type);
    response->set(http::field::cache_control, "no-store");
    response->keep_alive(request_.keep_alive());
    if (request_.method() != http::verb::head) response->body() = body;
    response->prepare_payload();
    http::async_write(stream_, *response, [self = shared_from_this(), response](beast::error_code ec, std::size_t) {
      if (ec || !response->keep_alive()) {
        beast::error_code ignored;
        self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
        return;
      }
      self->read_next();
    });
  }

  beast::tcp_stream stream_;
  const std::map<std::string, PageFile>& files_;
  Hub& hub_;
  bool loopback_;
  std::atomic<std::uint64_t>& ids_;
  beast::flat_buffer buffer_;
  http::request<http::string_body> request_;
};

class Listener : public std::enable_shared_from_this<Listener> {
 public:
  Listener(net::io_context& io, tcp::endpoint at, const std::map<std::string, PageFile>& files, Hub& hub,
           bool loopback)
      : io_(io), acceptor_(io), files_(files), hub_(hub), loopback_(loopback) {
    acceptor_.open(at.protocol());
    acceptor_.set_option(net::socket_base::reuse_address(true));
    acceptor_.bind(at);
    acceptor_.listen();
  }
  std::uint16_t port() const { return acceptor_.local_endpoint().port(); }
  void run() { accept_next(); }
  void stop() {
    beast::error_code ignored;
    acceptor_.close(ignored);
  }

 private:
  void accept_next() {
    acceptor_.async_accept(net::make_strand(io_), [self = shared_from_this()](beast::error_code ec, tcp::socket s) {
      if (ec) return;  // closed
      std::make_shared<HttpSession>(std::move(s), self->files_, self->hub_, self->loopback_, self->ids_)->run();
      self->accept_next();
    });
  }

  net::io_context& io_;
  tcp::acceptor acceptor_;
  const std::map<std::string, PageFile>& files_;
  Hub& hub_;
  bool loopback_;
  std::atomic<std::uint64_t> ids_{0};
};

// ---- the bus thread ----

/// Opens the bench (retrying while another program holds the port), then samples and
/// carries out requests until Ctrl-C. Returns the exit code.
int bus_thread(const BenchOptions& bench_options, const DashboardOptions& options, Hub& hub) {
  std::unique_ptr<BenchConnection> bench;
  std::string last_busy;
  while (!bench) {
    if (interrupt_requested()) return kExitInterrupted;
    try {
      bench = std::make_unique<BenchConnection>(bench_options);
    } catch (const std::exception& e) {
      const std::string message = e.what();
      const std::vector<PortHolder> holders =
          bench_options.port.empty() ? std::vector<PortHolder>{} : processes_holding(bench_options.port);
      if (holders.empty() && message.find("busy") == std::string::npos) {
        std::fprintf(stderr, "dofbox: error: %s\n", message.c_str());
        return kExitFailure;
      }
      json h = json::array();
      for (const auto& p : holders) h.push_back({{"pid", p.pid}, {"name", p.name}});
      const std::string& text = message;
      hub.set_state(json{{"type", "port"}, {"state", "busy"}, {"port", bench_options.port}, {"text", text},
                         {"holders", h}}.dump(-1, ' ', false, json::error_handler_t::replace),
                    false, {}, text);
      if (text != last_busy) std::fprintf(stderr, "dashboard: %s (retrying every second)\n", text.c_str());
      last_busy = text;
      WallClock().sleep_for(1.0);
    }
  }

  std::vector<std::string> notes;
  const std::filesystem::path root =
      options.results_root.empty() ? default_results_root() : std::filesystem::path(options.results_root);
  StepModel model = choose_step_model(root, notes);
  for (const auto& n : notes) std::fprintf(stderr, "dashboard: note: %s\n", n.c_str());
  std::printf("dashboard: model for the step prediction: %s (K = %.4g counts/(PWM s), tau = %.4g ms)\n",
              model.source.c_str(), model.plant.K, model.plant.tau_s * 1e3);

  DashboardBenchOptions bench_run;
  bench_run.sample_rate_hz = options.sample_rate_hz;
  bench_run.watchdog_ms = options.watchdog_ms;
  DashboardBenchHooks hooks;
  // Samples may be dropped for a page that cannot keep up; replies and results may not.
  hooks.publish = [&hub](const std::string& m) { hub.publish(m, m.find("\"type\":\"samples\"") != std::string::npos); };
  hooks.stop_requested = [&hub] { return hub.stop_pending(); };
  std::optional<DashboardBench> dash;
  try {
    dash.emplace(*bench, std::move(model), bench_run, hooks);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dofbox: error: %s\n", e.what());
    return kExitFailure;
  }
  if (bench->simulated()) {
    std::printf("dashboard: simulated bench: the model's %.2f g m^2 load pinned on every module\n",
                dash->model().load_inertia_kg_m2 * 1e3);
  }
  std::string modules_text;
  for (auto a : dash->modules()) modules_text += " " + module_key(a);
  std::printf("dashboard: %zu modules:%s\n", dash->modules().size(), modules_text.c_str());
  std::fflush(stdout);
  hub.set_state(dash->hello_message(), true, dash->modules(), "open");

  int code = kExitDone;
  try {
    while (!interrupt_requested()) {
      while (auto queued = hub.next_request()) {
        if (std::holds_alternative<StopAllRequest>(queued->request.what)) hub.take_stop_request();
        try {
          hub.reply(queued->session, dash->execute(queued->request));
        } catch (const RefusedRequest& e) {
          hub.reply(queued->session, refusal_message(e.id(), e.what()));
        }
      }
      if (hub.take_stop_request()) hub.publish(reply_message(std::nullopt, dash->stop_all("stop-all")), false);
      dash->sample();
    }
    code = kExitInterrupted;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dofbox: error: %s\n", e.what());
    hub.publish(json{{"type", "error"}, {"text", fmt::format("bench error: {}; motors off, the dashboard stopped", e.what())}}
                    .dump(-1, ' ', false, json::error_handler_t::replace),
                false);
    code = kExitFailure;
  }
  const std::string stopped = dash->stop_all(code == kExitInterrupted ? "interrupted" : "after the error");
  std::fprintf(stderr, "dashboard: %s\n", stopped.c_str());
  hub.publish(reply_message(std::nullopt, stopped), false);
  return code;
}

}  // namespace

CLI::App* add_dashboard_command(CLI::App& app, DashboardOptions& o) {
  auto* cmd = app.add_subcommand("dashboard", "live plots and controls of every module in a browser (127.0.0.1)");
  cmd->add_option("--http-port", o.http_port, "TCP port of the page (0: any free port; the URL is printed)")
      ->check(integer_in_range(0, 65535))
      ->capture_default_str();
  cmd->add_option("--listen", o.listen_address,
                  "address to listen on; anything but loopback lets other machines drive the motors (a warning)")
      ->capture_default_str();
  cmd->add_option("--rate", o.sample_rate_hz, "samples per second per module, at most")
      ->check(in_range(1.0, 500.0, "Hz"))
      ->capture_default_str();
  cmd->add_option("--out", o.results_root, "results root holding ex04 / ex05 runs (as the exercises' --out)");
  return cmd;
}

int run_dashboard(const BenchOptions& bench_options, const DashboardOptions& options) {
  if (!(options.watchdog_ms > 0.0)) {
    std::fprintf(stderr, "dofbox: error: --watchdog-ms %g: the dashboard drives motors only with the watchdog armed\n",
                 options.watchdog_ms);
    return kExitUsage;
  }
  boost::system::error_code ec;
  const auto address = net::ip::make_address(options.listen_address, ec);
  if (ec) {
    std::fprintf(stderr, "dofbox: error: --listen %s: not an IP address (%s)\n", options.listen_address.c_str(),
                 ec.message().c_str());
    return kExitUsage;
  }
  std::map<std::string, PageFile> files;
  try {
    files = load_page_files();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dofbox: error: %s\n", e.what());
    return kExitFailure;
  }

  net::io_context io;
  Hub hub(io);
  std::shared_ptr<Listener> listener;
  try {
    listener = std::make_shared<Listener>(io, tcp::endpoint(address, static_cast<std::uint16_t>(options.http_port)),
                                          files, hub, address.is_loopback());
  } catch (const boost::system::system_error& e) {
    std::fprintf(stderr, "dofbox: error: cannot listen on %s port %d: %s\n", options.listen_address.c_str(),
                 options.http_port, e.code().message().c_str());
    return kExitFailure;
  }
  if (!address.is_loopback()) {
    std::fprintf(stderr,
                 "WARNING: the dashboard listens on %s: anyone who reaches this machine on port %u can watch and "
                 "drive the motors (there is no password); the default, 127.0.0.1, keeps it to this machine\n",
                 options.listen_address.c_str(), listener->port());
  }
  const std::string host = address.is_v6() ? "[" + address.to_string() + "]" : address.to_string();
  const std::string shown_host = address.is_unspecified() ? "127.0.0.1" : host;
  std::printf("dashboard: http://%s:%u/ (Ctrl-C stops it and every motor)\n", shown_host.c_str(), listener->port());
  std::fflush(stdout);
  listener->run();
  hub.on_stop = [&] {
    listener->stop();
    // Let the close frames go out, then end.
    auto timer = std::make_shared<net::steady_timer>(io, std::chrono::milliseconds(200));
    timer->async_wait([&io, timer](beast::error_code) { io.stop(); });
  };

  int code = kExitDone;
  std::thread bus([&] {
    code = bus_thread(bench_options, options, hub);
    hub.stop_network();
  });
  io.run();
  bus.join();
  return code;
}

}  // namespace dofbox
