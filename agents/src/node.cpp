#include "swarmform/agents/node.hpp"

#include <fmt/format.h>

#include <map>
#include <thread>

namespace swarmform::agents {

namespace {

using Wall = std::chrono::steady_clock;

double seconds(Wall::duration d) { return std::chrono::duration<double>(d).count(); }

}  // namespace

std::string role_name(Role role) {
  switch (role) {
    case Role::kCoordinator:
      return "coordinator";
    case Role::kGroupAgent:
      return "group agent";
    case Role::kRobotAgent:
      return "robot agent";
  }
  return "unknown role";
}

NodeResult run_node(Agent& agent, Bus& bus, const NodeOptions& o) {
  const auto t0 = Wall::now();
  const bool coordinator = o.role == Role::kCoordinator;
  std::map<std::pair<int, int>, Wall::time_point> last_heard;  // (role, id) -> when
  bool heard_coordinator = false;
  std::uint64_t beats = 0;
  auto next_beat = t0;
  const auto tick_period = agent.tick_period();
  auto next_tick = t0 + tick_period;
  int watched_step = -1;
  auto step_since = t0;
  NodeResult result;

  auto fail = [&](std::string why) {
    result.ok = false;
    result.failure = std::move(why);
    if (coordinator) {  // everyone stops, and knows why
      Control stop;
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
      if (now >= next_beat) {
        bus.publish(Heartbeat{o.role, o.id, agent.last_step(), ++beats});
        next_beat = now + o.heartbeat_period;
        if (o.tick) o.tick();
        for (const auto& [who, when] : last_heard)
          if (now - when > o.lost_after)
            return fail(fmt::format("{} {} lost: silent for {:.1f} s (killed, stopped or cut off)",
                                    role_name(static_cast<Role>(who.first)), who.second,
                                    seconds(now - when)));
        if (coordinator && o.started && !o.started() && now - t0 > o.start_timeout)
          return fail(fmt::format("the run did not start within {:.0f} s: still waiting for {}",
                                  seconds(o.start_timeout),
                                  o.waiting_for ? o.waiting_for() : "its peers"));
        if (o.step) {
          if (const int k = o.step(); k != watched_step) {
            watched_step = k;
            step_since = now;
          } else if (k > 0 && now - step_since > o.stuck_after) {
            return fail(fmt::format("stuck: no progress for {:.0f} s, still waiting for {}",
                                    seconds(now - step_since),
                                    o.waiting_for ? o.waiting_for() : "its peers"));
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
      }
      const auto wake = tick_period.count() > 0 ? std::min(next_beat, next_tick) : next_beat;
      const auto left = std::chrono::duration_cast<std::chrono::microseconds>(wake - Wall::now());
      if (left.count() > 0)
        bus.wait(std::chrono::duration_cast<std::chrono::milliseconds>(
            left + std::chrono::microseconds(999)));
      for (const auto& m : bus.receive()) {
        if (const auto* h = std::get_if<Heartbeat>(&m)) {
          // Robot and group agents watch the coordinator; the coordinator watches everyone.
          if (coordinator || h->role == Role::kCoordinator)
            last_heard[{static_cast<int>(h->role), h->id}] = Wall::now();
          heard_coordinator = heard_coordinator || h->role == Role::kCoordinator;
          continue;
        }
        if (const auto* c = std::get_if<Config>(&m)) {
          if (o.check_config) {
            if (auto why = o.check_config(*c); !why.empty()) {
              result.bad_input = true;
              result.failure = std::move(why);
              return result;
            }
          }
          continue;
        }
        if (const auto* c = std::get_if<Control>(&m)) {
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
    }
  } catch (const std::exception& e) {
    return fail(fmt::format("{} {}: {}", role_name(o.role), o.id, e.what()));
  }
  result.ok = true;
  return result;
}

}  // namespace swarmform::agents
