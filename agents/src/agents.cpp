#include "swarmform/agents/agents.hpp"

#include <fmt/format.h>

#include <chrono>
#include <limits>
#include <stdexcept>

namespace swarmform::agents {

namespace {

// A sample from another process: sizes agree and every robot id exists.
void check(const States& s, std::size_t robots) {
  if (s.robots.size() != s.states.size()) throw std::runtime_error("malformed States message");
  for (int id : s.robots)
    if (id < 0 || static_cast<std::size_t>(id) >= robots)
      throw std::runtime_error(fmt::format("States names robot {}", id));
}

// Realtime: every dt of wall time; lock step: never.
std::chrono::microseconds realtime_period(const Scenario& scenario, Clock clock) {
  if (clock != Clock::kRealtime) return std::chrono::microseconds(0);
  return std::chrono::microseconds(static_cast<long>(scenario.controller.dt * 1e6));
}

}  // namespace

// ---------------------------------------------------------------------------- gathering a step

void StepStates::add(const States& s) {
  Step& step = steps_[s.step];
  if (step.states.empty()) {
    step.states.assign(n_, MovingDisk{});
    step.goals.assign(n_, Vec2::Zero());
  }
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    step.states[static_cast<std::size_t>(s.robots[i])] = s.states[i];
    step.goals[static_cast<std::size_t>(s.robots[i])] = s.goals[i];
  }
  step.count += s.robots.size();
}

void StepStates::put(int step, std::vector<MovingDisk> states, Points goals) {
  const std::size_t count = states.size();
  steps_[step] = Step{std::move(states), std::move(goals), count};
}

bool StepStates::complete(int step) const { return count(step) >= n_; }

std::size_t StepStates::count(int step) const {
  const auto it = steps_.find(step);
  return it == steps_.end() ? 0 : it->second.count;
}

std::pair<std::vector<MovingDisk>, Points> StepStates::take(int step) {
  auto node = steps_.extract(step);
  return {std::move(node.mapped().states), std::move(node.mapped().goals)};
}

// ---------------------------------------------------------------------------- judging a step

StepJudge::Verdict StepJudge::judge(int step, const std::vector<MovingDisk>& states,
                                    const Points& goals) {
  // The tally of record_step in core/src/sim.cpp, term for term, so that the sums agree.
  const double tolerance = scenario_.controller.goal_tolerance;
  Verdict v;
  v.at_goal.resize(states.size());
  for (std::size_t i = 0; i < states.size(); ++i) {
    const double off = (states[i].position - goals[i]).norm();
    v.at_goal[i] = off <= tolerance;
    if (v.at_goal[i]) ++v.at_goal_count;
    v.remaining += std::max(0.0, off - tolerance);
  }
  if (v.at_goal_count == static_cast<int>(states.size())) {
    v.formed = true;
    return v;
  }
  stall_.update(step, v.remaining, scenario_.controller.stall_steps, scenario_.robots.max_speed,
                scenario_.controller.dt);
  v.stalls = stall_.stalls;
  if (step == scenario_.controller.max_steps) {
    v.limit = true;
    return v;
  }
  v.breaking = stall_.breaking(step + 1);
  if (v.breaking) v.near_unfinished = parked_near_unfinished(states, v.at_goal, params_);
  return v;
}

// ---------------------------------------------------------------------------- coordinator

Coordinator::Coordinator(const Scenario& scenario, std::uint64_t seed, Method method,
                         bool record_trajectory, Clock clock)
    : scenario_(scenario),
      seed_(seed),
      method_(method),
      record_(record_trajectory),
      clock_(clock),
      params_(ControllerParams::from(scenario)),
      n_(static_cast<std::size_t>(scenario.robots.count)),
      starts_(n_, Vec2::Zero()),
      present_(n_, 0),
      states_(n_),
      at_goal_(n_, 0) {}

std::vector<Message> Coordinator::handle(const Message& m) {
  if (const auto* hello = std::get_if<Hello>(&m)) {
    if (hello->robots.size() != hello->starts.size())
      throw std::runtime_error("malformed Hello message");
    agents_[hello->agent] = hello->robots;
    for (std::size_t i = 0; i < hello->robots.size(); ++i) {
      const auto id = static_cast<std::size_t>(hello->robots[i]);
      if (id >= n_)
        throw std::runtime_error(fmt::format(
            "robot agent {} hosts robot {}, but the scenario has {}", hello->agent, id, n_));
      if (!present_[id]) ++present_count_;
      present_[id] = 1;
      starts_[id] = hello->starts[i];
    }
    if (present_count_ < n_ || grouped_) return {};
    // Everyone is here: group (the paper's Section III) and tell everyone; the group agents
    // plan and start the steps.
    grouped_ = true;
    const auto t0 = std::chrono::steady_clock::now();
    double objective = 0;
    const std::vector<int> group_of = method_ == Method::kGrouped
                                          ? group_starts(scenario_, starts_, seed_, &objective)
                                          : std::vector<int>(n_, 0);
    const double grouping_time =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    plan_ = plan_groups(scenario_, starts_, seed_, method_, group_of);
    plan_.grouping_time_s = grouping_time;
    plan_.grouping_objective = objective;
    begin_run(result_, scenario_, plan_, record_);
    current_.assign(n_, MovingDisk{});
    for (std::size_t i = 0; i < n_; ++i) current_[i].position = starts_[i];
    latest_ = current_;
    latest_goals_ = result_.goal;
    judge_.emplace(scenario_, params_);
    step_ = 1;
    started_at_ = std::chrono::steady_clock::now();
    return {GroupingMsg{group_of, starts_}};
  }
  if (const auto* plan = std::get_if<PlanMsg>(&m)) {
    if (!grouped_) return {};  // not from this run: nobody can plan before the grouping
    if (plan->group < 0 || static_cast<std::size_t>(plan->group) >= plan_.groups.size())
      throw std::runtime_error(
          fmt::format("a plan from group agent {}, but this run has {} group(s)", plan->group,
                      plan_.groups.size()));
    if (plan->goals != plan_.groups[static_cast<std::size_t>(plan->group)].goals)
      throw std::runtime_error(
          fmt::format("group agent {} planned other goals than the coordinator", plan->group));
    plans_[plan->group] = *plan;
    return {};
  }
  if (const auto* s = std::get_if<States>(&m)) {
    if (!grouped_ || done_ || s->step == 0) return {};
    check(*s, n_);
    if (s->goals.size() != s->robots.size())
      throw std::runtime_error("malformed States message: goals");
    if (clock_ == Clock::kRealtime) {
      if (s->step <= latest_step_[s->agent]) return {};
      latest_step_[s->agent] = s->step;
      for (std::size_t i = 0; i < s->robots.size(); ++i) {
        latest_[static_cast<std::size_t>(s->robots[i])] = s->states[i];
        latest_goals_[static_cast<std::size_t>(s->robots[i])] = s->goals[i];
      }
      return {};
    }
    if (s->step < step_ || !seen_states_.first(s->step, s->agent)) return {};
    states_.add(*s);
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
  std::string missing;
  for (const auto& [agent, robots] : agents_)
    if (!seen_states_.has(step_, agent))
      missing += fmt::format("{}robot agent {}", missing.empty() ? "" : ", ", agent);
  for (std::size_t g = 0; g < plan_.groups.size(); ++g)
    if (!plans_.count(static_cast<int>(g)))
      missing += fmt::format("{}the plan of group agent {}", missing.empty() ? "" : ", ", g);
  return fmt::format("step {}: {}", step_, missing.empty() ? "nothing" : missing);
}

std::vector<Message> Coordinator::finish_step() {
  std::vector<Message> out;
  while (!done_ && states_.complete(step_)) {
    const auto [next, goals] = states_.take(step_);
    seen_states_.forget_before(step_ + 1);
    for (auto& m : judge(next, goals)) out.push_back(std::move(m));
  }
  return out;
}

std::chrono::microseconds Coordinator::tick_period() const {
  return realtime_period(scenario_, clock_);
}

// Realtime: every dt, the latest state of every robot is the swarm after step_.
std::vector<Message> Coordinator::tick() {
  if (done_ || step_ == 0) return {};
  return judge(latest_, latest_goals_);
}

std::vector<Message> Coordinator::judge(const std::vector<MovingDisk>& next, const Points& goals) {
  result_.goal = goals;  // where each robot headed during this step
  record_step(result_, scenario_, current_, next, at_goal_, step_, record_);
  const StepJudge::Verdict v = judge_->judge(step_, next, goals);
  current_ = next;
  if (!v.formed) result_.stalls = v.stalls;  // a formed step is not judged for stalls
  Control stop;
  stop.step = step_ + 1;
  stop.stop = true;
  if (v.formed) {
    result_.formed = stop.formed = true;
  } else if (v.limit) {
    result_.reason =
        fmt::format("step limit {} reached with {} of {} robots at their goals ({} stalls)",
                    scenario_.controller.max_steps, v.at_goal_count, n_, result_.stalls);
  } else {
    ++step_;
    return {};
  }
  done_ = true;
  end_run(result_, current_, scenario_.controller.dt);
  return {stop};
}

// ---------------------------------------------------------------------------- group agent

GroupAgent::GroupAgent(const Scenario& scenario, std::uint64_t seed, Method method, int group,
                       Clock clock)
    : scenario_(scenario),
      seed_(seed),
      method_(method),
      group_(group),
      clock_(clock),
      params_(ControllerParams::from(scenario)),
      n_(static_cast<std::size_t>(scenario.robots.count)),
      states_(n_) {}

std::vector<Message> GroupAgent::handle(const Message& m) {
  if (const auto* g = std::get_if<GroupingMsg>(&m)) {
    if (mine_) return {};
    if (g->starts.size() != n_ || g->group_of.size() != n_)
      throw std::runtime_error("malformed Grouping message");
    // Every group agent plans every group (deterministic, so they all agree, and the rule
    // that keeps letters apart needs them all) and keeps its own.
    const Plan plan = plan_groups(scenario_, g->starts, seed_, method_, g->group_of);
    mine_ = plan.groups.at(static_cast<std::size_t>(group_));
    judge_.emplace(scenario_, params_);
    if (!params_.reassign) {  // keep the plan's assignment: robots[i] -> goals[i]
      for (std::size_t i = 0; i < mine_->robots.size(); ++i)
        warm_.row_to_col.push_back(static_cast<int>(i));
      have_warm_ = true;
    }
    std::vector<MovingDisk> start;
    for (const auto& p : g->starts) start.push_back(MovingDisk{p, Vec2::Zero()});
    latest_ = start;
    states_.put(0, std::move(start), g->starts);  // step 0: the starts
    std::vector<Message> out{PlanMsg{group_, mine_->robots, mine_->goals}};
    if (clock_ == Clock::kLockstep)
      for (auto& c : try_step()) out.push_back(std::move(c));
    return out;
  }
  if (const auto* s = std::get_if<States>(&m)) {
    if (s->step == 0) return {};
    check(*s, n_);
    if (s->goals.size() != s->robots.size())
      throw std::runtime_error("malformed States message: goals");
    if (clock_ == Clock::kRealtime) {
      if (latest_.empty() || s->step <= latest_step_[s->agent]) return {};
      latest_step_[s->agent] = s->step;
      for (std::size_t i = 0; i < s->robots.size(); ++i)
        latest_[static_cast<std::size_t>(s->robots[i])] = s->states[i];
      return {};
    }
    if (s->step < next_ - 1 || !seen_states_.first(s->step, s->agent)) return {};
    states_.add(*s);
    return try_step();
  }
  if (const auto* c = std::get_if<Control>(&m)) {
    if (c->stop) done_ = true;
  }
  return {};
}

std::string GroupAgent::waiting_for() const {
  if (!mine_) return "the grouping";
  return fmt::format("step {}: states of step {} for {} of {} robots", next_, next_ - 1,
                     states_.count(next_ - 1), n_);
}

Command GroupAgent::command(int k, const std::vector<MovingDisk>& before,
                            const StepJudge::Verdict* v) {
  Points positions;
  for (int id : mine_->robots) positions.push_back(before[static_cast<std::size_t>(id)].position);
  const bool breaking = v && v->breaking;
  ControllerParams p = params_;
  p.steer_around = !breaking;
  GroupCommand cmd =
      group_step(positions, mine_->goals, have_warm_ ? &warm_ : nullptr, scenario_.obstacles, p);
  warm_ = std::move(cmd.assignment);
  have_warm_ = true;
  Command out;
  out.step = k;
  out.group = group_;
  out.robots = mine_->robots;
  for (std::size_t i = 0; i < mine_->robots.size(); ++i) {
    const auto id = static_cast<std::size_t>(mine_->robots[i]);
    Vec2 pref = cmd.preferred[i];
    if (breaking)
      pref = break_symmetry(id, pref, v->at_goal[id], v->near_unfinished[id], v->stalls,
                            scenario_.robots.max_speed);
    out.preferred.push_back(pref);
    out.goals.push_back(mine_->goals[static_cast<std::size_t>(cmd.goal_of_robot[i])]);
  }
  out.states = before;
  return out;
}

// Lock step: Command{k} once every robot's state after step k-1 is in, judged as the
// coordinator judges it (formed, the step limit, a stall to break).
std::vector<Message> GroupAgent::try_step() {
  std::vector<Message> out;
  while (mine_ && !done_ && next_ > 0 && states_.complete(next_ - 1)) {
    const int k = next_;
    const auto [before, goals] = states_.take(k - 1);
    std::optional<StepJudge::Verdict> v;
    if (k > 1) v = judge_->judge(k - 1, before, goals);
    seen_states_.forget_before(k);
    if (v && (v->formed || v->limit)) {  // the coordinator stops the run after this step
      next_ = -1;
      break;
    }
    out.push_back(command(k, before, v ? &*v : nullptr));
    ++next_;
  }
  return out;
}

std::chrono::microseconds GroupAgent::tick_period() const {
  return realtime_period(scenario_, clock_);
}

// Realtime: every dt, commands from the latest state of every robot (no stall breaking).
std::vector<Message> GroupAgent::tick() {
  if (!mine_ || done_) return {};
  return {command(next_++, latest_, nullptr)};
}

// ---------------------------------------------------------------------------- robot agent

RobotAgent::RobotAgent(const Scenario& scenario, int agent, std::vector<int> robots, Points starts,
                       Clock clock)
    : scenario_(scenario),
      agent_(agent),
      robots_(std::move(robots)),
      starts_(std::move(starts)),
      clock_(clock),
      params_(ControllerParams::from(scenario)),
      n_(static_cast<std::size_t>(scenario.robots.count)) {
  for (const auto& p : starts_) mine_.push_back(MovingDisk{p, Vec2::Zero()});
  latest_preferred_.assign(robots_.size(), Vec2::Zero());
  latest_goal_ = starts_;
}

std::vector<Message> RobotAgent::start() { return {Hello{agent_, robots_, starts_}}; }

std::vector<Message> RobotAgent::handle(const Message& m) {
  if (const auto* g = std::get_if<GroupingMsg>(&m)) {
    if (!groups_.empty()) return {};
    if (g->group_of.size() != n_) throw std::runtime_error("malformed Grouping message");
    for (int id : robots_) groups_.insert(g->group_of[static_cast<std::size_t>(id)]);
    return try_step();
  }
  if (const auto* c = std::get_if<Command>(&m)) {
    if (c->robots.size() != c->preferred.size() || c->robots.size() != c->goals.size() ||
        c->states.size() != n_)
      throw std::runtime_error("malformed Command message");
    if (!groups_.empty() && !groups_.count(c->group)) return {};
    const bool realtime = clock_ == Clock::kRealtime;
    if (realtime) {
      if (!latest_ || c->step > latest_step_) {  // a newer view of the swarm
        latest_ = c->states;
        latest_step_ = c->step;
      }
    } else {
      if (c->step < step_ || !seen_commands_.first(c->step, c->group)) return {};
      if (!before_.count(c->step)) before_[c->step] = c->states;
      ++commands_count_[c->step];
      if (preferred_[c->step].empty()) {
        preferred_[c->step].assign(robots_.size(), Vec2::Zero());
        goal_[c->step] = starts_;
      }
    }
    // Realtime keeps the latest command of each robot; lock step, the command of this step.
    auto& prefs = realtime ? latest_preferred_ : preferred_[c->step];
    auto& goals = realtime ? latest_goal_ : goal_[c->step];
    for (std::size_t i = 0; i < c->robots.size(); ++i)
      for (std::size_t j = 0; j < robots_.size(); ++j)
        if (robots_[j] == c->robots[i]) {
          prefs[j] = c->preferred[i];
          goals[j] = c->goals[i];
        }
    return realtime ? std::vector<Message>{} : try_step();
  }
  if (const auto* c = std::get_if<Control>(&m)) {
    if (c->stop) done_ = true;
  }
  return {};
}

std::string RobotAgent::waiting_for() const {
  if (groups_.empty()) return "the grouping";
  const auto it = commands_count_.find(step_);
  return fmt::format("step {}: commands of {} of {} group(s)", step_,
                     it == commands_count_.end() ? 0 : it->second, groups_.size());
}

// Lock step: step k once every group of my robots has sent Command{k}.
std::vector<Message> RobotAgent::try_step() {
  std::vector<Message> out;
  while (!done_ && !groups_.empty() && commands_count_[step_] >= groups_.size()) {
    const auto& before = before_[step_];
    const NeighborGrid grid(before, params_.orca.neighbor_dist);
    States s{step_, agent_, robots_, {}, goal_[step_]};
    for (std::size_t j = 0; j < robots_.size(); ++j)
      s.states.push_back(robot_step(static_cast<std::size_t>(robots_[j]), step_, before, grid,
                                    scenario_.obstacles, preferred_[step_][j], params_));
    before_.erase(step_);
    preferred_.erase(step_);
    goal_.erase(step_);
    commands_count_.erase(step_);
    seen_commands_.forget_before(step_ + 1);
    out.push_back(std::move(s));
    ++step_;
  }
  return out;
}

std::chrono::microseconds RobotAgent::tick_period() const {
  return realtime_period(scenario_, clock_);
}

// Realtime: one step of my robots with what I know now: my robots' states are exact, the
// others' come from the latest command.
std::vector<Message> RobotAgent::tick() {
  if (done_ || !latest_) return {};
  std::vector<MovingDisk> before = *latest_;
  for (std::size_t j = 0; j < robots_.size(); ++j)
    before[static_cast<std::size_t>(robots_[j])] = mine_[j];
  const NeighborGrid grid(before, params_.orca.neighbor_dist);
  States s{step_, agent_, robots_, {}, latest_goal_};
  for (std::size_t j = 0; j < robots_.size(); ++j)
    s.states.push_back(robot_step(static_cast<std::size_t>(robots_[j]), step_, before, grid,
                                  scenario_.obstacles, latest_preferred_[j], params_));
  mine_ = s.states;
  ++step_;
  return {s};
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

InProcessRun run_in_process(const Scenario& scenario, std::uint64_t seed, Method method,
                            int robots_per_agent) {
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
  run.result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return run;
}

}  // namespace swarmform::agents
