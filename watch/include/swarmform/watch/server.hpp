// The live view's web server on 127.0.0.1 (cpp-httplib, Debian's 0.11): the page at "/",
// the run as Server-Sent Events at "/events", and small JSON endpoints (docs/watch.md).
// It only reads the LiveView; a page that reads slowly gets fewer frames, never older ones.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "swarmform/watch/live_view.hpp"

namespace httplib {
class Server;
}

namespace swarmform::watch {

struct ServerOptions {
  int port = 0;  // 0: kDefaultPort if free, else any free port
  int fps = 30;  // frames per second at most, per connection
};
inline constexpr int kDefaultPort = 8480;

class LiveServer {
 public:
  // Listens at once; throws InputError (field --port) if it cannot.
  LiveServer(LiveView& view, ServerOptions options);
  ~LiveServer();
  int port() const { return port_; }
  std::string url() const;
  // Makes frames at the page's rate: call often (watcher/main.cpp's loop does).
  void pump(Clock::time_point now);
  // What the page last said of itself (POST /api/page), or null.
  nlohmann::json page_report() const;
  std::uint64_t frames_sent() const { return frames_sent_.load(); }
  int clients() const { return clients_.load(); }

 private:
  LiveView& view_;
  ServerOptions o_;
  std::unique_ptr<httplib::Server> http_;
  std::thread thread_;
  int port_ = 0;
  // Frames are paced by a token bucket: fps tokens a second, at most 2 saved, so that a frame
  // can follow a whole step at once and the rate stays at most fps on average.
  double tokens_ = 2;
  Clock::time_point filled_{};
  mutable std::mutex report_mutex_;
  nlohmann::json report_;
  std::atomic<std::uint64_t> frames_sent_{0};
  std::atomic<int> clients_{0};
  std::atomic<bool> closing_{false};
};

// The page (watch/page/live.html), built into the program.
const std::string& live_page();

}  // namespace swarmform::watch
