#include "swarmform/agents/group_agent.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace swarmform::agents {

GroupAgent::GroupAgent(const Scenario& scenario, int group, Clock clock)
    : scenario_(scenario),
      group_(group),
      clock_(clock),
      n_(static_cast<std::size_t>(scenario.robots.count)) {}

std::vector<Message> GroupAgent::handle(const Message& m) {
  if (const auto* g = std::get_if<GroupingMsg>(&m)) return on_grouping(*g);
  if (const auto* c = std::get_if<Control>(&m)) {
    if (c->stop) done_ = true;
    return {};
  }
  const auto* s = std::get_if<States>(&m);
  if (!s || s->group != group_ || s->step == 0 || !controller_) return {};
  check_states(*s, n_);
  if (clock_ == Clock::kRealtime) {
    if (s->step <= live_.latest_step[s->agent]) return {};
    live_.latest_step[s->agent] = s->step;
    for (std::size_t i = 0; i < s->robots.size(); ++i)
      before_[static_cast<std::size_t>(s->robots[i])] = s->states[i];
    return {};
  }
  if (s->step < next_ - 1 || !lock_.seen.first(s->step, s->agent)) return {};
  lock_.states.add(s->step, s->robots, s->states, s->goals);
  return try_step();
}

std::vector<Message> GroupAgent::on_grouping(const GroupingMsg& g) {
  if (controller_) return {};
  if (g.starts.size() != n_ || g.group_of.size() != n_ || g.goals.size() != n_)
    throw std::runtime_error("malformed Grouping message");
  PlannedGroup mine;  // its robots in ascending id order, each with its planned goal
  mine.id = group_;
  for (std::size_t i = 0; i < n_; ++i)
    if (g.group_of[i] == group_) {
      mine.robots.push_back(static_cast<int>(i));
      mine.goals.push_back(g.goals[i]);
    }
  if (mine.robots.empty()) throw std::runtime_error("the grouping gives this group no robot");
  controller_.emplace(std::move(mine), ControllerParams::from(scenario_));
  for (const auto& p : g.starts) before_.push_back(MovingDisk{p, Vec2::Zero()});
  before_goals_ = g.starts;
  std::vector<Message> out{
      PlanMsg{group_, controller_->group().robots, controller_->group().goals}};
  if (clock_ == Clock::kLockstep) out.push_back(command(next_++));  // step 1: from the starts
  return out;
}

std::string GroupAgent::waiting_for() const {
  if (!controller_) return "the grouping";
  return fmt::format("step {}: states of step {} for {} of {} robots", next_, next_ - 1,
                     lock_.states.count(next_ - 1), controller_->group().robots.size());
}

Command GroupAgent::command(int k) {
  return Command{k, group_, controller_->group().robots, controller_->step(before_)};
}

// ---------------------------------------------------------------------------- lock step

// Command{k} once each of its robots' states after step k-1 is in. The coordinator judges the
// step; a command after the last one is never used.
std::vector<Message> GroupAgent::try_step() {
  std::vector<Message> out;
  while (!done_ && lock_.states.count(next_ - 1) >= controller_->group().robots.size()) {
    lock_.states.take(next_ - 1, before_, before_goals_);
    lock_.seen.forget_before(next_);
    out.push_back(command(next_++));
  }
  return out;
}

// ---------------------------------------------------------------------------- realtime

std::chrono::microseconds GroupAgent::tick_period() const {
  return realtime_period(scenario_.controller.dt, clock_);
}

// Every dt, commands from the latest state of each of its robots.
std::vector<Message> GroupAgent::tick() {
  if (!controller_ || done_) return {};
  return {command(next_++)};
}

}  // namespace swarmform::agents
