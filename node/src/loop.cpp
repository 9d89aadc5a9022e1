#include "swarmform/node/loop.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

namespace swarmform::node {

using agents::Role;

namespace {

using Wall = std::chrono::steady_clock;

double seconds(Wall::duration d) { return std::chrono::duration<double>(d).count(); }

// The agent's progress line, once a second, on one line of a terminal or a line each in a log.
class Progress {
 public:
  explicit Progress(bool on) : on_(on), tty_(isatty(STDERR_FILENO)) {}
  ~Progress() {
    if (on_ && tty_ && printed_) fmt::print(stderr, "\r{:70}\r", "");
  }
  void show(const agents::Agent& agent, Wall::time_point now) {
    if (!on_ || now - last_ < std::chrono::seconds(1)) return;
    last_ = now;
    std::string line = agent.progress();
    if (line.empty()) return;
    // A pacing step that did not move since the last line: say what it waits for.
    const int step = agent.pacing_step().value_or(0);
    if (step > 0 && step == last_step_) line += "  waiting for " + agent.waiting_for();
    last_step_ = step;
    printed_ = true;
    if (tty_)
      fmt::print(stderr, "\r{:70}", line);
    else
      fmt::print(stderr, "{}\n", line);
  }

 private:
  bool on_, tty_, printed_ = false;
  Wall::time_point last_ = Wall::now();  // the first line after a second
  int last_step_ = 0;
};

// Publishes a heartbeat every period until destroyed, and at once when asked.
class Beater {
 public:
  Beater(agents::Bus& bus, const NodeOptions& o, const std::atomic<int>& last_step)
      : bus_(bus), o_(o), last_step_(last_step), thread_([this] {
          std::unique_lock lock(mutex_);
          while (!stop_) {
            beat_now();
            wake_.wait_for(lock, o_.heartbeat_period, [this] { return stop_; });
          }
        }) {}
  void set(agents::Liveness state) {
    state_.store(static_cast<int>(state));
    beat_now();
  }
  void beat_now() {
    bus_.publish(agents::Heartbeat{o_.role, o_.id, last_step_.load(), ++beats_,
                                   static_cast<agents::Liveness>(state_.load()), o_.host});
  }
  ~Beater() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }

 private:
  agents::Bus& bus_;
  const NodeOptions& o_;
  const std::atomic<int>& last_step_;
  std::atomic<int> state_{0};
  std::atomic<std::uint64_t> beats_{0};
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread thread_;  // last: starts after the members it uses
};

using agents::Liveness;
using Peer = std::pair<int, int>;  // (role, id)

// The coordinator, the run over: it says so (and repeats the final Control, which a lossy
// link may have dropped) until every process it heard has said it finished, or for
// `lost_after` at most, then releases them.
void close_run(agents::Bus& bus, Beater& beater, const NodeOptions& o,
               const std::map<Peer, Wall::time_point>& heard,
               const std::optional<agents::Control>& last_control) {
  beater.set(Liveness::kFinished);
  std::set<Peer> finished;
  const auto until = Wall::now() + o.lost_after;
  auto resend = Wall::now() + std::chrono::milliseconds(200);
  while (Wall::now() < until && finished.size() < heard.size()) {
    bus.wait(std::chrono::milliseconds(20));
    for (const auto& m : bus.receive())
      if (const auto* h = std::get_if<agents::Heartbeat>(&m))
        if (h->state != Liveness::kRunning && heard.count({static_cast<int>(h->role), h->id}))
          finished.insert({static_cast<int>(h->role), h->id});
    if (Wall::now() >= resend) {
      if (last_control) bus.publish(*last_control);
      beater.beat_now();
      resend += std::chrono::milliseconds(200);
    }
  }
  for (int i = 0; i < 3; ++i) {  // a released heartbeat lost on the way costs a bounded wait
    beater.set(Liveness::kReleased);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

// An agent that has seen the run end: it says so until the coordinator releases it, or for
// `lost_after` at most. It never reports the coordinator lost from here.
void linger(agents::Bus& bus, Beater& beater, const NodeOptions& o) {
  beater.set(Liveness::kFinished);
  const auto until = Wall::now() + o.lost_after;
  while (Wall::now() < until) {
    bus.wait(std::chrono::milliseconds(20));
    for (const auto& m : bus.receive())
      if (const auto* h = std::get_if<agents::Heartbeat>(&m))
        if (h->role == agents::Role::kCoordinator && h->state == Liveness::kReleased) return;
  }
}

}  // namespace

NodeResult run_node(agents::Agent& agent, agents::Bus& bus, const NodeOptions& o) {
  const auto t0 = Wall::now();
  const bool coordinator = o.role == Role::kCoordinator;
  std::map<std::pair<int, int>, Wall::time_point> last_heard;  // (role, id) -> when
  bool heard_coordinator = false;
  auto next_beat = t0;
  const auto tick_period = agent.tick_period();
  auto next_tick = t0 + tick_period;
  int watched_step = -1;
  auto step_since = t0;
  Progress progress(o.show_progress);
  NodeResult result;
  // Heartbeats from a thread of their own: a process busy with a long computation (planning
  // thousands of robots) is alive, not lost.
  std::atomic<int> last_step{agent.last_step()};
  Beater beater(bus, o, last_step);
  std::optional<agents::Control> last_control;  // the coordinator's, repeated at the end
  bool coordinator_finished = false;            // an agent heard that the run is over
  auto send = [&](const agents::Message& m) {
    if (const auto* c = std::get_if<agents::Control>(&m)) last_control = *c;
    bus.publish(m);
  };

  auto fail = [&](std::string why) {
    result.ok = false;
    result.failure = std::move(why);
    if (coordinator) {  // everyone stops, and knows why
      agents::Control stop;
      stop.stop = true;
      stop.failure = result.failure;
      bus.publish(stop);
    }
    return result;
  };

  try {
    for (const auto& m : agent.start()) send(m);
    while (!agent.done() && !coordinator_finished) {
      if (o.interrupted && o.interrupted->load())
        return fail(fmt::format("{} {} interrupted", role_name(o.role), o.id));
      const auto now = Wall::now();
      last_step.store(agent.last_step());
      if (now >= next_beat) {
        next_beat = now + o.heartbeat_period;
        progress.show(agent, now);
        if (const auto k = agent.pacing_step()) {
          if (*k == 0 && now - t0 > o.start_timeout)
            return fail(fmt::format("the run did not start within {:.0f} s: still waiting for {}",
                                    seconds(o.start_timeout), agent.waiting_for()));
          if (*k != watched_step) {
            watched_step = *k;
            step_since = now;
          } else if (*k > 0 && now - step_since > o.stuck_after) {
            return fail(fmt::format("stuck: no progress for {:.0f} s, still waiting for {}",
                                    seconds(now - step_since), agent.waiting_for()));
          }
        }
        if (!coordinator && !heard_coordinator && now - t0 > o.start_timeout)
          return fail(fmt::format("{} {}: no coordinator within {:.0f} s", role_name(o.role), o.id,
                                  seconds(o.start_timeout)));
      }
      if (tick_period.count() > 0 && now >= next_tick) {
        for (const auto& m : agent.tick()) send(m);
        next_tick += tick_period;
        if (next_tick < now) next_tick = now + tick_period;  // fell behind: skip, do not rush
        // On the run's clock: every process's step k starts at the same time, so each has
        // the others' step k - 1 (docs/distributed.md, "Realtime").
        if (const auto origin = agent.tick_origin()) {
          const auto after = Wall::now() - *origin;
          const auto periods = after.count() < 0 ? 0 : after / tick_period + 1;
          next_tick = *origin + periods * tick_period;
        }
      }
      const auto wake = tick_period.count() > 0 ? std::min(next_beat, next_tick) : next_beat;
      const auto left = std::chrono::duration_cast<std::chrono::microseconds>(wake - Wall::now());
      if (left.count() > 0)
        bus.wait(std::chrono::duration_cast<std::chrono::milliseconds>(
            left + std::chrono::microseconds(999)));
      // Everything that arrived before now is handled below: silence is measured up to here.
      const auto received_at = Wall::now();
      for (const auto& m : bus.receive()) {
        if (const auto* h = std::get_if<agents::Heartbeat>(&m)) {
          // Robot and group agents watch the coordinator; the coordinator watches everyone.
          if (coordinator || h->role == Role::kCoordinator)
            last_heard[{static_cast<int>(h->role), h->id}] = received_at;
          heard_coordinator = heard_coordinator || h->role == Role::kCoordinator;
          // The coordinator says the run is over: its stop was lost on the way.
          if (!coordinator && h->role == Role::kCoordinator && h->state != Liveness::kRunning)
            coordinator_finished = true;
          continue;
        }
        if (const auto* c = std::get_if<agents::Config>(&m)) {
          if (o.expected_config) {
            if (auto why = agents::config_mismatch(*c, *o.expected_config); !why.empty()) {
              result.bad_input = true;
              result.failure = std::move(why);
              return result;
            }
          }
          continue;
        }
        if (const auto* c = std::get_if<agents::Control>(&m)) {
          heard_coordinator = true;
          if (c->stop && !c->failure.empty()) {
            const std::string mine = agent.waiting_for();
            agent.handle(m);
            result.failure =
                c->failure + (mine.empty() ? "" : " (this process was waiting for " + mine + ")");
            return result;
          }
        }
        for (const auto& out : agent.handle(m)) send(out);
      }
      for (const auto& out : agent.flush()) send(out);
      // Up to the receive, not now: a peer heard while this process was busy (planning
      // thousands of robots) is not lost.
      for (const auto& [who, when] : last_heard)
        if (received_at - when > o.lost_after)
          return fail(fmt::format("{} {} lost: silent for {:.1f} s (killed, stopped or cut off)",
                                  role_name(static_cast<Role>(who.first)), who.second,
                                  seconds(received_at - when)));
    }
  } catch (const std::exception& e) {
    return fail(fmt::format("{} {}: {}", role_name(o.role), o.id, e.what()));
  }
  if (coordinator)
    close_run(bus, beater, o, last_heard, last_control);
  else
    linger(bus, beater, o);
  result.ok = true;
  return result;
}

}  // namespace swarmform::node
