#include "swarmform/agents/group_agent.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace swarmform::agents {

GroupAgent::GroupAgent(const Scenario& scenario, std::uint64_t seed, Method method, int group,
                       Clock clock)
    : scenario_(scenario),
      seed_(seed),
      method_(method),
      group_(group),
      clock_(clock),
      n_(static_cast<std::size_t>(scenario.robots.count)),
      lock_(n_) {}

std::vector<Message> GroupAgent::handle(const Message& m) {
  if (const auto* g = std::get_if<GroupingMsg>(&m)) return on_grouping(*g);
  if (const auto* c = std::get_if<Control>(&m)) {
    if (c->stop) done_ = true;
    return {};
  }
  const auto* s = std::get_if<States>(&m);
  if (!s || s->step == 0) return {};
  check_states(*s, n_);
  if (clock_ == Clock::kRealtime) {
    if (live_.states.empty() || s->step <= live_.latest_step[s->agent]) return {};
    live_.latest_step[s->agent] = s->step;
    for (std::size_t i = 0; i < s->robots.size(); ++i)
      live_.states[static_cast<std::size_t>(s->robots[i])] = s->states[i];
    return {};
  }
  if (s->step < next_ - 1 || !lock_.seen.first(s->step, s->agent)) return {};
  lock_.states.add(*s);
  return try_step();
}

std::vector<Message> GroupAgent::on_grouping(const GroupingMsg& g) {
  if (controller_) return {};
  if (g.starts.size() != n_ || g.group_of.size() != n_)
    throw std::runtime_error("malformed Grouping message");
  // Every group agent plans every group (deterministic, so they all agree, and the rule that
  // keeps letters apart needs them all) and keeps its own.
  const Plan plan = plan_groups(scenario_, g.starts, seed_, method_, g.group_of);
  const ControllerParams params = ControllerParams::from(scenario_);
  controller_.emplace(plan.groups.at(static_cast<std::size_t>(group_)), params);
  std::vector<MovingDisk> start;
  for (const auto& p : g.starts) start.push_back(MovingDisk{p, Vec2::Zero()});
  std::vector<Message> out{
      PlanMsg{group_, controller_->group().robots, controller_->group().goals}};
  if (clock_ == Clock::kRealtime) {
    live_.states = std::move(start);
    return out;
  }
  lock_.judge.emplace(scenario_, params);
  lock_.states.put(0, std::move(start), g.starts);  // step 0: the starts
  for (auto& c : try_step()) out.push_back(std::move(c));
  return out;
}

std::string GroupAgent::waiting_for() const {
  if (!controller_) return "the grouping";
  return fmt::format("step {}: states of step {} for {} of {} robots", next_, next_ - 1,
                     lock_.states.count(next_ - 1), n_);
}

Command GroupAgent::command(int k, const std::vector<MovingDisk>& before,
                            const StepJudge::Verdict* verdict) {
  GroupController::Step step = controller_->step(before, verdict, scenario_);
  return Command{
      k,     group_, controller_->group().robots, std::move(step.preferred), std::move(step.goals),
      before};
}

// ---------------------------------------------------------------------------- lock step

// Command{k} once every robot's state after step k-1 is in, judged as the coordinator judges
// it (formed, the step limit, a stall to break).
std::vector<Message> GroupAgent::try_step() {
  std::vector<Message> out;
  while (controller_ && !done_ && next_ > 0 && lock_.states.complete(next_ - 1)) {
    const int k = next_;
    const auto [before, goals] = lock_.states.take(k - 1);
    std::optional<StepJudge::Verdict> v;
    if (k > 1) v = lock_.judge->judge(k - 1, before, goals);
    lock_.seen.forget_before(k);
    if (v && (v->formed || v->limit)) {  // the coordinator stops the run after this step
      next_ = -1;
      break;
    }
    out.push_back(command(k, before, v ? &*v : nullptr));
    ++next_;
  }
  return out;
}

// ---------------------------------------------------------------------------- realtime

std::chrono::microseconds GroupAgent::tick_period() const {
  return realtime_period(scenario_.controller.dt, clock_);
}

// Every dt, commands from the latest state of every robot (no stall breaking).
std::vector<Message> GroupAgent::tick() {
  if (!controller_ || done_) return {};
  return {command(next_++, live_.states, nullptr)};
}

}  // namespace swarmform::agents
