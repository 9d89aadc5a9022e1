#include "swarmform/watch/server.hpp"

#include <fmt/format.h>
#include <httplib.h>

#include <condition_variable>

#include "swarmform/error.hpp"

namespace swarmform::watch {

namespace {

std::string event(const char* name, const std::string& data) {
  return fmt::format("event: {}\ndata: {}\n\n", name, data);
}

// Wakes every connection's stream when a frame is made.
struct FrameSignal {
  std::mutex mutex;
  std::condition_variable cv;
  std::uint64_t seq = 0;
};
FrameSignal& frame_signal() {
  static FrameSignal s;
  return s;
}

// One page's stream: what it was sent last, so that each event goes once and only when new.
struct Stream {
  std::uint64_t setup = ~0ull, frame = 0, goals = ~0ull;
  std::string status;
  Clock::time_point procs{};
};

}  // namespace

LiveServer::LiveServer(LiveView& view, ServerOptions options)
    : view_(view), o_(options), http_(std::make_unique<httplib::Server>()) {
  if (o_.fps < 1 || o_.fps > 120)
    throw InputError("command line", "--fps", fmt::format("{}: must be 1..120", o_.fps));
  auto& s = *http_;
  // Not httplib's default SO_REUSEPORT: a second watcher on a port in use must fail, not
  // share the port's connections with the first.
  s.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  s.Get("/", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(live_page(), "text/html; charset=utf-8");
  });
  s.Get("/api/status", [this](const httplib::Request&, httplib::Response& res) {
    nlohmann::json j = view_.summary();
    j["frames_sent"] = frames_sent_.load();
    j["clients"] = clients_.load();
    res.set_content(j.dump(), "application/json");
  });
  s.Post("/api/page", [this](const httplib::Request& req, httplib::Response& res) {
    nlohmann::json j = nlohmann::json::parse(req.body, nullptr, false);
    if (j.is_discarded() || !j.is_object()) {
      res.status = 400;
      return;
    }
    std::lock_guard lock(report_mutex_);
    report_ = std::move(j);
    res.status = 204;
  });
  s.Get("/events", [this](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-cache");
    auto stream = std::make_shared<Stream>();
    ++clients_;
    res.set_chunked_content_provider(
        "text/event-stream",
        [this, stream](std::size_t, httplib::DataSink& sink) {
          std::string out;
          if (const auto v = view_.setup_version(); v != stream->setup) {
            stream->setup = v;
            out += event("setup", view_.setup().dump());
          }
          const auto now = Clock::now();
          if (now - stream->procs >= std::chrono::milliseconds(500)) {
            stream->procs = now;
            out += event("procs", view_.procs(now).dump());
          }
          if (auto f = view_.last_frame(); f && f->seq > stream->frame) {
            stream->frame = f->seq;
            std::string data = f->body;
            if (f->goals_version != stream->goals) {
              stream->goals = f->goals_version;
              data += ",\"goals\":\"" + f->goals + "\"";
            }
            out += event("frame", data + "}");
            ++frames_sent_;
          }
          if (auto status = view_.status().dump(); status != stream->status) {
            stream->status = status;
            out += event("status", status);
          }
          if (!out.empty() && !sink.write(out.data(), out.size())) return false;
          if (closing_) {  // the watcher ends: the stream ends properly, the page says so
            sink.done();
            return true;
          }
          auto& signal = frame_signal();
          std::unique_lock lock(signal.mutex);
          const auto seen = signal.seq;
          signal.cv.wait_for(lock, std::chrono::milliseconds(100),
                             [&] { return signal.seq != seen || closing_; });
          return sink.is_writable() && !closing_;
        },
        [this](bool) { --clients_; });
  });
  if (o_.port != 0) {
    if (!s.bind_to_port("127.0.0.1", o_.port))
      throw InputError(
          "command line", "--port",
          fmt::format("cannot listen on 127.0.0.1:{} (in use, or not allowed)", o_.port));
    port_ = o_.port;
  } else {
    port_ =
        s.bind_to_port("127.0.0.1", kDefaultPort) ? kDefaultPort : s.bind_to_any_port("127.0.0.1");
    if (port_ <= 0)
      throw InputError("command line", "--port", "cannot listen on any port of 127.0.0.1");
  }
  thread_ = std::thread([this] { http_->listen_after_bind(); });
  // Listening before anything can stop it: httplib 0.11's stop() before listen_after_bind()
  // has begun is lost, and the join in the destructor would wait for ever.
  for (int i = 0; i < 2000 && !http_->is_running(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

LiveServer::~LiveServer() {
  closing_ = true;
  frame_signal().cv.notify_all();
  for (int i = 0; i < 50 && clients_.load() > 0; ++i)  // the streams' last events
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  http_->stop();
  if (thread_.joinable()) thread_.join();
}

std::string LiveServer::url() const { return fmt::format("http://127.0.0.1:{}/", port_); }

void LiveServer::pump(Clock::time_point now) {
  const auto interval = std::chrono::microseconds(1'000'000 / o_.fps);
  if (filled_ != Clock::time_point{})
    tokens_ =
        std::min(2.0, tokens_ + std::chrono::duration<double>(now - filled_).count() * o_.fps);
  filled_ = now;
  if (tokens_ < 1 || !view_.frame_due(now, interval)) return;
  const auto before = view_.last_frame();
  const auto f = view_.make_frame(now);
  if (f == before) return;
  tokens_ -= 1;
  auto& signal = frame_signal();
  {
    std::lock_guard lock(signal.mutex);
    ++signal.seq;
  }
  signal.cv.notify_all();
}

nlohmann::json LiveServer::page_report() const {
  std::lock_guard lock(report_mutex_);
  return report_;
}

}  // namespace swarmform::watch
