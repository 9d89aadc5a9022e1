// What a watcher knows of a run, built from the messages it reads (docs/watch.md), and the
// texts of the page's events made from it. No DDS and no HTTP here: watcher/main.cpp feeds it
// from a bus, server.hpp serves it. Thread-safe: one thread takes messages, others read.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "swarmform/agents/data_age.hpp"
#include "swarmform/agents/goal_book.hpp"
#include "swarmform/agents/messages.hpp"
#include "swarmform/scenario.hpp"

namespace swarmform::watch {

using Clock = std::chrono::steady_clock;

struct ViewOptions {
  std::string dds;  // shown on the page
  int domain = 0;
  std::chrono::milliseconds lost_after{2000};  // a process silent this long is not fresh
};

// One frame of the page: every robot's latest position (and goal), encoded once for every
// connection. `goals_version` changes when a goal does.
struct Frame {
  std::uint64_t seq = 0;
  std::string body;   // the frame's JSON without its closing brace (goals are added per client)
  std::string goals;  // base64 float32 goals of this version
  std::uint64_t goals_version = 0;
};

enum class RunState { kWaiting, kRunning, kEnded };

class LiveView {
 public:
  explicit LiveView(ViewOptions options);
  // Takes what the bus delivered. `now` is the steady clock; states carry the wall clock.
  void take(const std::vector<agents::Message>& messages, Clock::time_point now);
  // Judges what silence says (the coordinator gone before the end) at `now`.
  void tick(Clock::time_point now);

  // The groups whose states topics to read, once the run's config is known (else empty): none
  // when a lock step's verdicts carry every state (cells.hpp verdict_carries_states).
  std::vector<int> groups() const;
  RunState state() const;
  bool heard_run() const;  // a coordinator or its config was heard

  // The page's events (docs/watch.md), as JSON.
  nlohmann::json setup() const;
  nlohmann::json procs(Clock::time_point now) const;
  nlohmann::json status() const;
  // The status with the latest step, the robots heard, the processes, and the watcher's own
  // part of the latency: publication to frame, p50/p95/max in ms, and of that the part before
  // a sample was taken from the bus (GET /api/status).
  nlohmann::json summary() const;
  // Whether a frame is worth making at `now`: a state arrived since the last frame, and either
  // every robot of the run is at the newest step (a whole step to show), or the first of those
  // states has waited `wait` (a step that does not complete: loss, a robot gone, realtime).
  bool frame_due(Clock::time_point now, Clock::duration wait) const;
  // A new frame if a state arrived since the last one made, else the last (or none).
  std::shared_ptr<const Frame> make_frame(Clock::time_point now);
  std::shared_ptr<const Frame> last_frame() const;
  std::uint64_t setup_version() const;  // changes when setup() does

 private:
  void take_config(const agents::Config& c);
  void size_for(std::size_t robots);  // room for robot ids 0..robots-1
  void take_states(int step, const std::vector<int>& robots, const std::vector<MovingDisk>& states,
                   const Points& goals, std::int64_t time_ns, Clock::time_point now);

  ViewOptions o_;
  mutable std::mutex mutex_;
  std::optional<Scenario> scenario_;
  std::string scenario_name_, scenario_problem_, clock_;
  std::vector<int> group_of_;
  agents::GoalBook book_;          // the groups' goals, which States name by index
  std::vector<float> xy_, goals_;  // 2 per robot; NaN until heard
  std::uint64_t goals_version_ = 0, setup_version_ = 0;
  bool goals_changed_ = false;
  int step_ = 0, seen_ = 0;
  std::vector<int> robot_step_;         // the step of each robot's latest state (-1: none)
  std::vector<std::int64_t> robot_ns_;  // its publication (wall ns)
  std::vector<char> unshown_;           // it is in no frame yet
  int at_newest_ = 0;                   // robots whose latest state is of step_
  bool fresh_states_ = false;
  Clock::time_point first_fresh_{};  // when the first state since the last frame came
  std::optional<Clock::time_point> first_state_, coordinator_heard_;
  RunState state_ = RunState::kWaiting;
  bool formed_ = false, config_heard_ = false, verdict_states_ = false;
  int end_step_ = 0;
  std::string reason_;
  struct Process {
    std::string host;
    int step = 0;
    agents::Liveness state = agents::Liveness::kRunning;
    Clock::time_point heard;
  };
  std::map<std::pair<int, int>, Process> procs_;  // by (role, id)
  std::uint64_t seq_ = 0;
  std::shared_ptr<const Frame> frame_;
  // Per frame: from the publication of the oldest state it shows for the first time to the
  // frame (ms). A state overwritten before any frame showed it is a dropped frame, not a lag.
  agents::Tally lag_ms_;
  agents::Tally heard_ms_;  // per states sample: from its publication to its taking (ms)
};

// Base64 of raw bytes (for float arrays in JSON).
std::string base64(const void* data, std::size_t bytes);

}  // namespace swarmform::watch
