#include "swarmform/node/loop.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <condition_variable>
#include <map>
#include <mutex>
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

// Publishes a heartbeat every period until destroyed.
class Beater {
 public:
  Beater(agents::Bus& bus, const NodeOptions& o, const std::atomic<int>& last_step)
      : thread_([&bus, o, &last_step, this] {
          std::uint64_t beats = 0;
          std::unique_lock lock(mutex_);
          while (!stop_) {
            bus.publish(agents::Heartbeat{o.role, o.id, last_step.load(), ++beats});
            wake_.wait_for(lock, o.heartbeat_period, [this] { return stop_; });
          }
        }) {}
  ~Beater() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }

 private:
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread thread_;  // last: starts after the members it uses
};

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
    for (const auto& m : agent.start()) bus.publish(m);
    while (!agent.done()) {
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
        for (const auto& m : agent.tick()) bus.publish(m);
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
        for (const auto& out : agent.handle(m)) bus.publish(out);
      }
      for (const auto& out : agent.flush()) bus.publish(out);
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
  result.ok = true;
  return result;
}

}  // namespace swarmform::node
