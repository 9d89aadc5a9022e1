#include "swarmform/agents/robot_agent.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace swarmform::agents {

RobotAgent::RobotAgent(const Scenario& scenario, int agent, std::vector<int> robots, Points starts,
                       Clock clock)
    : scenario_(scenario),
      agent_(agent),
      robots_(std::move(robots)),
      starts_(std::move(starts)),
      clock_(clock),
      params_(ControllerParams::from(scenario)),
      n_(static_cast<std::size_t>(scenario.robots.count)) {
  for (std::size_t j = 0; j < robots_.size(); ++j) slot_[robots_[j]] = j;
  for (const auto& p : starts_) live_.mine.push_back(MovingDisk{p, Vec2::Zero()});
  live_.preferred.assign(robots_.size(), Vec2::Zero());
  live_.goals = starts_;
}

std::vector<Message> RobotAgent::start() { return {Hello{agent_, robots_, starts_}}; }

std::vector<Message> RobotAgent::handle(const Message& m) {
  if (const auto* g = std::get_if<GroupingMsg>(&m)) {
    if (!groups_.empty()) return {};
    if (g->group_of.size() != n_) throw std::runtime_error("malformed Grouping message");
    for (int id : robots_) groups_.insert(g->group_of[static_cast<std::size_t>(id)]);
    return clock_ == Clock::kLockstep ? try_step() : std::vector<Message>{};
  }
  if (const auto* c = std::get_if<Control>(&m)) {
    if (c->stop) done_ = true;
    return {};
  }
  const auto* c = std::get_if<Command>(&m);
  if (!c) return {};
  if (c->robots.size() != c->preferred.size() || c->robots.size() != c->goals.size() ||
      c->states.size() != n_)
    throw std::runtime_error("malformed Command message");
  if (!groups_.empty() && !groups_.count(c->group)) return {};
  if (clock_ == Clock::kRealtime) {
    if (!live_.swarm || c->step > live_.swarm_step) {  // a newer view of the swarm
      live_.swarm = c->states;
      live_.swarm_step = c->step;
    }
    take_command(*c, live_.preferred, live_.goals);
    return {};
  }
  if (c->step < step_ || !lock_.seen.first(c->step, c->group)) return {};
  PendingStep& pending = lock_.steps[c->step];
  if (pending.groups_heard++ == 0) {
    pending.before = c->states;
    pending.preferred.assign(robots_.size(), Vec2::Zero());
    pending.goals = starts_;
  }
  take_command(*c, pending.preferred, pending.goals);
  return try_step();
}

void RobotAgent::take_command(const Command& c, Points& preferred, Points& goals) const {
  for (std::size_t i = 0; i < c.robots.size(); ++i)
    if (const auto it = slot_.find(c.robots[i]); it != slot_.end()) {
      preferred[it->second] = c.preferred[i];
      goals[it->second] = c.goals[i];
    }
}

States RobotAgent::step_mine(const std::vector<MovingDisk>& before, const Points& preferred,
                             const Points& goals) {
  States s{step_, agent_, robots_, {}, goals};
  s.states = step_robots(robots_, step_, before, preferred, scenario_.obstacles, params_);
  ++step_;
  return s;
}

std::string RobotAgent::waiting_for() const {
  if (groups_.empty()) return "the grouping";
  const auto it = lock_.steps.find(step_);
  return fmt::format("step {}: commands of {} of {} group(s)", step_,
                     it == lock_.steps.end() ? 0 : it->second.groups_heard, groups_.size());
}

// ---------------------------------------------------------------------------- lock step

// Step k once every group of my robots has sent Command{k}.
std::vector<Message> RobotAgent::try_step() {
  std::vector<Message> out;
  while (!done_ && !groups_.empty()) {
    const auto it = lock_.steps.find(step_);
    if (it == lock_.steps.end() || it->second.groups_heard < groups_.size()) break;
    out.emplace_back(step_mine(it->second.before, it->second.preferred, it->second.goals));
    lock_.steps.erase(it);
    lock_.seen.forget_before(step_);
  }
  return out;
}

// ---------------------------------------------------------------------------- realtime

std::chrono::microseconds RobotAgent::tick_period() const {
  return realtime_period(scenario_.controller.dt, clock_);
}

// One step of my robots with what I know now.
std::vector<Message> RobotAgent::tick() {
  if (done_ || !live_.swarm) return {};
  std::vector<MovingDisk> before = *live_.swarm;
  for (std::size_t j = 0; j < robots_.size(); ++j)
    before[static_cast<std::size_t>(robots_[j])] = live_.mine[j];
  States s = step_mine(before, live_.preferred, live_.goals);
  live_.mine = s.states;
  return {std::move(s)};
}

}  // namespace swarmform::agents
