#include "swarmform/agents/agents.hpp"

#include <chrono>
#include <fmt/format.h>
#include <limits>
#include <stdexcept>

namespace swarmform::agents {

namespace {

// A sample from another process: sizes agree and every robot id exists.
void check(const States& s, std::size_t robots) {
  if (s.robots.size() != s.states.size()) throw std::runtime_error("malformed States message");
  for (int id : s.robots)
    if (id < 0 || static_cast<std::size_t>(id) >= robots) throw std::runtime_error(fmt::format("States names robot {}", id));
}

}  // namespace

// ---------------------------------------------------------------------------- coordinator

Coordinator::Coordinator(const Scenario& scenario, std::uint64_t seed, Method method, bool record_trajectory,
                         Clock clock)
    : scenario_(scenario),
      clock_(clock),
      seed_(seed),
      method_(method),
      record_(record_trajectory),
      params_(ControllerParams::from(scenario)),
      n_(static_cast<std::size_t>(scenario.robots.count)),
      starts_(n_, Vec2::Zero()),
      present_(n_, 0),
      at_goal_(n_, 0) {}

std::vector<Message> Coordinator::handle(const Message& m) {
  if (const auto* hello = std::get_if<Hello>(&m)) {
    if (hello->robots.size() != hello->starts.size()) throw std::runtime_error("malformed Hello message");
    agents_[hello->agent] = hello->robots;
    for (std::size_t i = 0; i < hello->robots.size(); ++i) {
      const auto id = static_cast<std::size_t>(hello->robots[i]);
      if (id >= n_) throw std::runtime_error(fmt::format("robot agent {} hosts robot {}, but the scenario has {}", hello->agent, id, n_));
      if (!present_[id]) ++present_count_;
      present_[id] = 1;
      starts_[id] = hello->starts[i];
    }
    if (present_count_ < n_ || grouped_) return {};
    // Everyone is here: group (the paper's Section III) and tell everyone.
    grouped_ = true;
    const auto t0 = std::chrono::steady_clock::now();
    double objective = 0;
    const std::vector<int> group_of = method_ == Method::kGrouped ? group_starts(scenario_, starts_, seed_, &objective)
                                                                  : std::vector<int>(n_, 0);
    const double grouping_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    plan_ = plan_groups(scenario_, starts_, seed_, method_, group_of);
    plan_.grouping_time_s = grouping_time;
    plan_.grouping_objective = objective;
    begin_run(result_, scenario_, plan_, record_);
    current_.assign(n_, MovingDisk{});
    for (std::size_t i = 0; i < n_; ++i) current_[i].position = starts_[i];
    return {GroupingMsg{group_of, starts_}};
  }
  if (const auto* plan = std::get_if<PlanMsg>(&m)) {
    if (!grouped_) return {};  // not from this run: nobody can plan before the grouping
    if (plan->group < 0 || static_cast<std::size_t>(plan->group) >= plan_.groups.size())
      throw std::runtime_error(fmt::format("a plan from group agent {}, but this run has {} group(s)", plan->group,
                                           plan_.groups.size()));
    const auto& mine = plan_.groups[static_cast<std::size_t>(plan->group)];
    if (plan->goals != mine.goals)
      throw std::runtime_error(fmt::format("group agent {} planned other goals than the coordinator", plan->group));
    plans_[plan->group] = *plan;
    if (plans_.size() < plan_.groups.size()) return {};
    step_ = 1;
    started_at_ = std::chrono::steady_clock::now();
    Control go;
    go.step = 1;
    go.states = current_;
    latest_ = current_;
    return {go};
  }
  if (const auto* s = std::get_if<States>(&m); s && clock_ == Clock::kRealtime) {
    if (step_ == 0 || s->step <= latest_step_[s->agent]) return {};
    check(*s, n_);
    latest_step_[s->agent] = s->step;
    for (std::size_t i = 0; i < s->robots.size(); ++i) latest_[static_cast<std::size_t>(s->robots[i])] = s->states[i];
    return {};
  }
  if (const auto* s = std::get_if<States>(&m)) {
    if (s->step == 0 || step_ == 0 || s->step < step_ || !seen_states_.first(s->step, s->agent)) return {};
    check(*s, n_);
    auto& slot = states_[s->step];
    if (slot.empty()) slot.assign(n_, MovingDisk{});
    for (std::size_t i = 0; i < s->robots.size(); ++i) slot[static_cast<std::size_t>(s->robots[i])] = s->states[i];
    states_count_[s->step] += s->robots.size();
    return finish_step();
  }
  if (const auto* c = std::get_if<Command>(&m)) {
    if (clock_ == Clock::kLockstep && (c->step < step_ || !seen_commands_.first(c->step, c->group))) return {};
    if (c->robots.size() != c->goals.size()) throw std::runtime_error("malformed Command message");
    for (int id : c->robots)
      if (id < 0 || static_cast<std::size_t>(id) >= n_) throw std::runtime_error(fmt::format("Command names robot {}", id));
    for (std::size_t i = 0; i < c->robots.size(); ++i) result_.goal[static_cast<std::size_t>(c->robots[i])] = c->goals[i];
    if (clock_ == Clock::kRealtime) return {};
    commands_count_[c->step] += c->robots.size();
    return finish_step();
  }
  return {};
}

int Coordinator::at_goal_count() const {
  int count = 0;
  for (char c : at_goal_) count += c != 0;
  return count;
}

std::string Coordinator::waiting_for() const {
  if (!grouped_) {
    std::string missing;
    int shown = 0, count = 0;
    for (std::size_t i = 0; i < n_; ++i)
      if (!present_[i]) {
        ++count;
        if (shown++ < 8) missing += (missing.empty() ? "" : ", ") + std::to_string(i);
      }
    return fmt::format("a Hello from {} robot(s): {}{}", count, missing, count > 8 ? ", ..." : "");
  }
  if (step_ == 0) {
    std::string missing;
    for (std::size_t g = 0; g < plan_.groups.size(); ++g)
      if (!plans_.count(static_cast<int>(g))) missing += (missing.empty() ? "" : ", ") + std::to_string(g);
    return "the plans of group agent(s) " + missing;
  }
  std::string missing;
  for (const auto& [agent, robots] : agents_)
    if (!seen_states_.has(step_, agent)) missing += fmt::format("{}robot agent {}", missing.empty() ? "" : ", ", agent);
  for (std::size_t g = 0; g < plan_.groups.size(); ++g)
    if (!seen_commands_.has(step_, static_cast<int>(g)))
      missing += fmt::format("{}group agent {}", missing.empty() ? "" : ", ", g);
  return fmt::format("step {}: {}", step_, missing.empty() ? "nothing" : missing);
}

std::vector<Message> Coordinator::finish_step() {
  if (done_ || step_ == 0 || states_count_[step_] < n_ || commands_count_[step_] < n_) return {};
  const std::vector<MovingDisk> next = std::move(states_[step_]);
  states_.erase(step_);
  states_count_.erase(step_);
  commands_count_.erase(step_);
  seen_states_.forget_before(step_ + 1);
  seen_commands_.forget_before(step_ + 1);
  return judge(next);
}

std::chrono::microseconds Coordinator::tick_period() const {
  if (clock_ != Clock::kRealtime) return std::chrono::microseconds(0);
  return std::chrono::microseconds(static_cast<long>(scenario_.controller.dt * 1e6));
}

// Realtime: every dt, the latest state of every robot is the swarm after step_.
std::vector<Message> Coordinator::tick() {
  if (done_ || step_ == 0) return {};
  return judge(latest_);
}

std::vector<Message> Coordinator::judge(const std::vector<MovingDisk>& next) {
  const double dt = scenario_.controller.dt;
  const StepTally tally = record_step(result_, scenario_, current_, next, at_goal_, step_, record_);
  const int at_goal_count = tally.at_goal;
  const double remaining = tally.remaining;
  current_ = next;
  Control next_control;
  next_control.step = step_ + 1;
  if (at_goal_count == static_cast<int>(n_)) {
    result_.formed = true;
    next_control.stop = next_control.formed = true;
  } else {
    if (stall_.update(step_, remaining, scenario_.controller.stall_steps, scenario_.robots.max_speed, dt))
      result_.stalls = stall_.stalls;
    if (step_ == scenario_.controller.max_steps) {
      result_.reason = fmt::format("step limit {} reached with {} of {} robots at their goals ({} stalls)",
                                   scenario_.controller.max_steps, at_goal_count, n_, result_.stalls);
      next_control.stop = true;
    }
  }
  if (next_control.stop) {
    done_ = true;
    end_run(result_, current_, dt);
    return {next_control};
  }
  next_control.breaking = stall_.breaking(step_ + 1);
  next_control.stalls = stall_.stalls;
  if (next_control.breaking) {
    next_control.at_goal = at_goal_;
    next_control.near_unfinished = parked_near_unfinished(current_, at_goal_, params_);
  }
  next_control.states = current_;
  ++step_;
  return {next_control};
}

// ---------------------------------------------------------------------------- group agent

GroupAgent::GroupAgent(const Scenario& scenario, std::uint64_t seed, Method method, int group)
    : scenario_(scenario), seed_(seed), method_(method), group_(group), params_(ControllerParams::from(scenario)) {}

std::vector<Message> GroupAgent::handle(const Message& m) {
  if (const auto* g = std::get_if<GroupingMsg>(&m)) {
    if (mine_) return {};
    // Every group agent plans every group (deterministic, so they all agree, and the rule
    // that keeps letters apart needs them all) and keeps its own.
    const Plan plan = plan_groups(scenario_, g->starts, seed_, method_, g->group_of);
    mine_ = plan.groups.at(static_cast<std::size_t>(group_));
    if (!params_.reassign) {  // keep the plan's assignment: robots[i] -> goals[i]
      for (std::size_t i = 0; i < mine_->robots.size(); ++i) warm_.row_to_col.push_back(static_cast<int>(i));
      have_warm_ = true;
    }
    std::vector<Message> out{PlanMsg{group_, mine_->robots, mine_->goals}};
    if (control_) {  // the first step was called before the grouping arrived
      auto more = try_step();
      out.insert(out.end(), more.begin(), more.end());
    }
    return out;
  }
  if (const auto* c = std::get_if<Control>(&m)) {
    if (c->stop) {
      done_ = true;
      return {};
    }
    if (c->step < next_) return {};
    control_ = *c;
    return try_step();
  }
  return {};
}

std::vector<Message> GroupAgent::try_step() {
  if (!control_ || !mine_) return {};
  const int k = control_->step;
  if (control_->states.size() != static_cast<std::size_t>(scenario_.robots.count))
    throw std::runtime_error(fmt::format("Control of step {} carries {} states, not {}", k, control_->states.size(),
                                         scenario_.robots.count));
  Points positions;
  for (int id : mine_->robots) positions.push_back(control_->states[static_cast<std::size_t>(id)].position);
  ControllerParams p = params_;
  p.steer_around = !control_->breaking;
  GroupCommand cmd = group_step(positions, mine_->goals, have_warm_ ? &warm_ : nullptr, scenario_.obstacles, p);
  warm_ = std::move(cmd.assignment);
  have_warm_ = true;
  Command out;
  out.step = k;
  out.group = group_;
  out.robots = mine_->robots;
  for (std::size_t i = 0; i < mine_->robots.size(); ++i) {
    const auto id = static_cast<std::size_t>(mine_->robots[i]);
    Vec2 pref = cmd.preferred[i];
    if (control_->breaking)
      pref = break_symmetry(id, pref, control_->at_goal[id], control_->near_unfinished[id], control_->stalls,
                            scenario_.robots.max_speed);
    out.preferred.push_back(pref);
    out.goals.push_back(mine_->goals[static_cast<std::size_t>(cmd.goal_of_robot[i])]);
  }
  next_ = k + 1;
  control_.reset();
  return {out};
}

// ---------------------------------------------------------------------------- robot agent

RobotAgent::RobotAgent(const Scenario& scenario, int agent, std::vector<int> robots, Points starts, Clock clock)
    : scenario_(scenario),
      agent_(agent),
      robots_(std::move(robots)),
      starts_(std::move(starts)),
      params_(ControllerParams::from(scenario)),
      n_(static_cast<std::size_t>(scenario.robots.count)),
      clock_(clock) {
  for (const auto& p : starts_) mine_.push_back(MovingDisk{p, Vec2::Zero()});
  latest_preferred_.assign(robots_.size(), Vec2::Zero());
}

std::chrono::microseconds RobotAgent::tick_period() const {
  if (clock_ != Clock::kRealtime) return std::chrono::microseconds(0);
  return std::chrono::microseconds(static_cast<long>(scenario_.controller.dt * 1e6));
}

// Realtime: one step of my robots with what I know now; my own robots' states are exact, the
// others' are the coordinator's latest view.
std::vector<Message> RobotAgent::tick() {
  if (done_ || !latest_) return {};
  std::vector<MovingDisk> before = *latest_;
  for (std::size_t j = 0; j < robots_.size(); ++j) before[static_cast<std::size_t>(robots_[j])] = mine_[j];
  const NeighborGrid grid(before, params_.orca.neighbor_dist);
  States s{step_, agent_, robots_, {}};
  for (std::size_t j = 0; j < robots_.size(); ++j)
    s.states.push_back(robot_step(static_cast<std::size_t>(robots_[j]), step_, before, grid, scenario_.obstacles,
                                  latest_preferred_[j], params_));
  mine_ = s.states;
  ++step_;
  return {s};
}

std::vector<Message> RobotAgent::start() { return {Hello{agent_, robots_, starts_}}; }

std::vector<Message> RobotAgent::handle(const Message& m) {
  if (clock_ == Clock::kRealtime) {
    if (const auto* c = std::get_if<Command>(&m)) {
      auto& last = command_step_[c->group];
      if (c->step <= last) return {};
      last = c->step;
      for (std::size_t i = 0; i < c->robots.size(); ++i)
        for (std::size_t j = 0; j < robots_.size(); ++j)
          if (robots_[j] == c->robots[i]) latest_preferred_[j] = c->preferred[i];
    } else if (const auto* c = std::get_if<Control>(&m)) {
      if (c->stop) done_ = true;
      else if (c->states.size() == n_) latest_ = c->states;
    }
    return {};
  }
  if (const auto* c = std::get_if<Command>(&m)) {
    if (c->step < step_ || !seen_commands_.first(c->step, c->group)) return {};
    auto& prefs = preferred_[c->step];
    if (prefs.empty()) prefs.assign(robots_.size(), Vec2::Zero());
    for (std::size_t i = 0; i < c->robots.size(); ++i)
      for (std::size_t j = 0; j < robots_.size(); ++j)
        if (robots_[j] == c->robots[i]) {
          prefs[j] = c->preferred[i];
          ++preferred_count_[c->step];
        }
    return try_step();
  }
  if (const auto* c = std::get_if<Control>(&m)) {
    if (c->stop) {
      done_ = true;
      return {};
    }
    if (c->step < step_) return {};
    if (c->states.size() != n_)
      throw std::runtime_error(fmt::format("Control of step {} carries {} states, not {}", c->step, c->states.size(), n_));
    before_[c->step] = c->states;
    return try_step();
  }
  return {};
}

std::string RobotAgent::waiting_for() const {
  const auto it = preferred_count_.find(step_);
  return fmt::format("step {}: {} the coordinator's go, commands for {} of {} robots", step_,
                     before_.count(step_) ? "has" : "no", it == preferred_count_.end() ? 0 : it->second,
                     robots_.size());
}

std::vector<Message> RobotAgent::try_step() {
  std::vector<Message> out;
  while (!done_ && before_.count(step_) && preferred_count_[step_] >= robots_.size()) {
    const auto& before = before_[step_];
    const NeighborGrid grid(before, params_.orca.neighbor_dist);
    States s{step_, agent_, robots_, {}};
    for (std::size_t j = 0; j < robots_.size(); ++j)
      s.states.push_back(robot_step(static_cast<std::size_t>(robots_[j]), step_, before, grid, scenario_.obstacles,
                                    preferred_[step_][j], params_));
    before_.erase(step_);
    preferred_.erase(step_);
    preferred_count_.erase(step_);
    seen_commands_.forget_before(step_ + 1);
    out.push_back(std::move(s));
    ++step_;
  }
  return out;
}

// ---------------------------------------------------------------------------- in process

class MemoryEndpoint : public Bus {
 public:
  explicit MemoryEndpoint(MemoryHub& hub) : hub_(hub) { hub_.inboxes_.push_back(&inbox_); }
  ~MemoryEndpoint() override { std::erase(hub_.inboxes_, &inbox_); }
  void publish(const Message& m) override {
    for (auto* box : hub_.inboxes_)
      if (box != &inbox_) box->push_back(m);
  }
  std::vector<Message> receive() override {
    std::vector<Message> out(inbox_.begin(), inbox_.end());
    inbox_.clear();
    return out;
  }
  bool wait(std::chrono::milliseconds) override { return !inbox_.empty(); }

 private:
  MemoryHub& hub_;
  std::deque<Message> inbox_;
};

std::unique_ptr<Bus> MemoryHub::endpoint() { return std::make_unique<MemoryEndpoint>(*this); }

InProcessRun run_in_process(const Scenario& scenario, std::uint64_t seed, Method method, int robots_per_agent) {
  const auto t0 = std::chrono::steady_clock::now();
  MemoryHub hub;
  const Points starts = make_starts(scenario, seed);
  std::vector<std::pair<std::unique_ptr<Agent>, std::unique_ptr<Bus>>> agents;
  auto coordinator = std::make_unique<Coordinator>(scenario, seed, method);
  Coordinator* coord = coordinator.get();
  agents.emplace_back(std::move(coordinator), hub.endpoint());
  const int groups = method == Method::kWhole ? 1 : static_cast<int>(scenario.patterns.size());
  for (int g = 0; g < groups; ++g)
    agents.emplace_back(std::make_unique<GroupAgent>(scenario, seed, method, g), hub.endpoint());
  const int n = scenario.robots.count;
  for (int first = 0, agent = 0; first < n; first += robots_per_agent, ++agent) {
    std::vector<int> ids;
    Points mine;
    for (int i = first; i < std::min(n, first + robots_per_agent); ++i) {
      ids.push_back(i);
      mine.push_back(starts[static_cast<std::size_t>(i)]);
    }
    agents.emplace_back(std::make_unique<RobotAgent>(scenario, agent, ids, mine), hub.endpoint());
  }
  for (auto& [agent, bus] : agents)
    for (const auto& m : agent->start()) bus->publish(m);
  while (!coord->done()) {
    bool moved = false;
    for (auto& [agent, bus] : agents) {
      for (const auto& m : bus->receive()) {
        moved = true;
        for (const auto& out : agent->handle(m)) bus->publish(out);
      }
    }
    if (!moved) throw std::runtime_error("in-process run: no message moved, the protocol is stuck");
  }
  InProcessRun run{coord->plan(), coord->result()};
  run.result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return run;
}

}  // namespace swarmform::agents
