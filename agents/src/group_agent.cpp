#include "swarmform/agents/group_agent.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <climits>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <utility>

#include "swarmform/parallel.hpp"

namespace swarmform::agents {

// One group's steering; the agent hands it its robots' part of each States sample.
class GroupAgent::Steering {
 public:
  Steering(const Scenario& scenario, int group, int host, Clock clock)
      : scenario_(scenario),
        group_(group),
        host_(host),
        clock_(clock),
        n_(static_cast<std::size_t>(scenario.robots.count)) {}

  int group() const { return group_; }
  bool direct() const { return direct_; }
  const std::vector<int>& robots() const { return controller_->group().robots; }
  int last_step() const { return next_ - 1; }
  PlanMsg plan() const { return {group_, controller_->group().robots, controller_->group().goals}; }
  bool planned() const { return planned_; }
  // Lock step: the plan, once, when every robot's States{0} is in (it is connected).
  std::optional<PlanMsg> plan_when_connected() {
    if (planned_ || !controller_ || lock_.states.count(0) < controller_->group().robots.size())
      return std::nullopt;
    planned_ = true;
    return plan();
  }

  // `direct`: lock step, its commands go to each robot agent with the host's other direct
  // groups (GroupAgent::direct_groups); its probe says so.
  std::vector<Message> on_grouping(const GroupingMsg& g, bool direct) {
    if (controller_) return {};
    direct_ = direct;
    PlannedGroup mine;  // its robots in ascending id order, each with its planned goal
    mine.id = group_;
    for (std::size_t i = 0; i < n_; ++i)
      if (g.group_of[i] == group_) {
        mine.robots.push_back(static_cast<int>(i));
        mine.goals.push_back(g.goals[i]);
      }
    if (mine.robots.empty())
      throw std::runtime_error(fmt::format("the grouping gives group {} no robot", group_));
    controller_.emplace(std::move(mine), ControllerParams::from(scenario_));
    for (const auto& p : g.starts) before_.push_back(MovingDisk{p, Vec2::Zero()});
    before_goals_ = g.starts;
    // Lock step: a probe first (RobotAgent::connect); step 1 once every robot's States{0} is
    // in and the coordinator has every group's plan (GroupAgent::flush).
    if (clock_ == Clock::kLockstep)
      return {Command{
          0, group_, {}, host_, -1, direct ? std::vector<int>{group_} : std::vector<int>{}}};
    planned_ = true;
    std::vector<Message> out{plan()};
    out.push_back(command());  // step 1: from the starts
    return out;
  }

  // Its robots of a States sample, at `at` in it; `goals`: the sample's (GoalBook::goals_of).
  void on_states(const States& s, const std::vector<std::size_t>& at, const Points& goals) {
    if (!controller_) return;
    if (clock_ == Clock::kRealtime) {
      if (s.step == 0 || s.step <= live_.latest_step[s.agent]) return;
      live_.latest_step[s.agent] = s.step;
      if (live_.time_ns.empty()) live_.time_ns.assign(n_, 0), live_.step_of.assign(n_, 0);
      for (std::size_t i : at) {
        const auto id = static_cast<std::size_t>(s.robots[i]);
        before_[id] = s.states[i];
        live_.time_ns[id] = s.time_ns;
        live_.step_of[id] = s.step;
      }
      live_.news = true;
      return;
    }
    if (s.step < next_ - 1 || !lock_.seen.first(s.step, s.agent)) return;
    std::vector<int> robots;
    std::vector<MovingDisk> states;
    Points mine;
    for (std::size_t i : at) {
      robots.push_back(s.robots[i]);
      states.push_back(s.states[i]);
      mine.push_back(goals[i]);
    }
    lock_.states.add(s.step, robots, states, mine);
  }

  // Lock step: each of its robots' states after step next_ - 1 is in.
  bool ready() const {
    return controller_ && lock_.states.count(next_ - 1) >= controller_->group().robots.size();
  }
  void take_ready() {
    lock_.states.take(next_ - 1, before_, before_goals_);
    lock_.seen.forget_before(next_);
  }

  std::string waiting_for() const {
    if (!controller_) return "the grouping";
    return fmt::format("group {}, step {}: states of step {} for {} of {} robots", group_, next_,
                       next_ - 1, lock_.states.count(next_ - 1),
                       controller_->group().robots.size());
  }

  // Command{next_} from its robots' states after the step before (in before_). A command
  // after the last step is never used: the coordinator judges.
  Command command() {
    live_.news = false;
    return Command{next_++, group_, controller_->assign(before_), host_};
  }

  // Realtime: a command is due as soon as every robot of the group has a state after a step
  // it did not command from (then it is the lock step's command), or at the tick at the latest.
  bool fresh() const {
    return controller_ && !live_.step_of.empty() && least_step() > live_.commanded_from;
  }
  Command command_fresh() {
    live_.commanded_from = least_step();
    live_.since_tick = true;
    return command();
  }
  bool commanded_since_tick() { return std::exchange(live_.since_tick, false); }
  // A state came in since its last command (else a command would only repeat the last one,
  // and change the assignment's warm start).
  bool has_news() const { return live_.news; }

  // Realtime: the step of the oldest latest state among its robots.
  int least_step() const {
    int least = INT_MAX;
    for (int id : controller_->group().robots)
      least = std::min(least, live_.step_of[static_cast<std::size_t>(id)]);
    return least;
  }

  // Realtime: the age of its robots' states it commands from.
  void add_age(DataAge& age, std::int64_t now_ns, double dt) const {
    if (!controller_ || live_.time_ns.empty()) return;
    for (int id : controller_->group().robots)
      if (const std::int64_t t = live_.time_ns[static_cast<std::size_t>(id)]; t > 0)
        age.add_wall(t, now_ns, dt);
  }

 private:
  const Scenario& scenario_;
  int group_, host_;
  Clock clock_;
  std::size_t n_;
  std::optional<GroupController> controller_;  // once the grouping is in
  int next_ = 1;                               // the next step to command
  bool planned_ = false;                       // its plan went out
  bool direct_ = false;                        // on_grouping's `direct`
  std::vector<MovingDisk> before_;             // by robot id; its own robots only
  Points before_goals_;

  struct Lockstep {
    StepStates states;
    SeenOnce seen;
  } lock_;
  struct Realtime {
    std::map<int, int> latest_step;     // robot agent -> its latest step
    std::vector<std::int64_t> time_ns;  // by robot id: when its latest state was taken
    std::vector<int> step_of;           // by robot id: the step of its latest state
    int commanded_from = 0;             // the step the last fresh command was made from
    bool since_tick = false;            // a fresh command since the last tick
    bool news = false;                  // a state since the last command
  } live_;
};

GroupAgent::GroupAgent(const Scenario& scenario, std::vector<int> groups, Clock clock, int threads)
    : scenario_(scenario), clock_(clock) {
  if (groups.empty()) throw std::invalid_argument("a group agent needs at least one group");
  std::sort(groups.begin(), groups.end());
  id_ = groups.front();
  slot_of_group_.assign(static_cast<std::size_t>(groups.back()) + 1, -1);
  for (int g : groups) {
    if (g < 0) throw std::invalid_argument("a group id is negative");
    slot_of_group_[static_cast<std::size_t>(g)] = static_cast<int>(groups_.size());
    groups_.push_back(std::make_unique<Steering>(scenario, g, id_, clock));
  }
  if (threads > 1 && groups_.size() > 1) pool_ = std::make_unique<ThreadPool>(threads);
}

GroupAgent::~GroupAgent() = default;

std::vector<Message> GroupAgent::handle(const Message& m) {
  std::vector<Message> out;
  if (const auto* g = std::get_if<GroupingMsg>(&m)) {
    if (!group_of_.empty()) return out;
    const auto n = static_cast<std::size_t>(scenario_.robots.count);
    if (g->starts.size() != n || g->group_of.size() != n || g->goals.size() != n)
      throw std::runtime_error("malformed Grouping message");
    if (clock_ == Clock::kLockstep &&
        (g->agent_of.size() != n ||
         std::any_of(g->agent_of.begin(), g->agent_of.end(), [](int a) { return a < 0; })))
      throw std::runtime_error("malformed Grouping message: no robot agent for each robot");
    group_of_ = g->group_of;
    agent_of_ = g->agent_of;
    book_ = GoalBook(g->group_of, g->goals);
    if (clock_ == Clock::kRealtime && g->start_ns > 0)
      origin_ = std::chrono::steady_clock::now() +
                std::chrono::nanoseconds(g->start_ns - wall_ns()) +
                std::chrono::microseconds(static_cast<long>(scenario_.controller.dt * 0.8e6));
    std::set<int> reached;  // lock step: the robot agents of my direct groups
    const std::vector<char> direct =
        clock_ == Clock::kLockstep ? direct_groups(reached) : std::vector<char>(groups_.size(), 0);
    for (std::size_t k = 0; k < groups_.size(); ++k)
      for (auto& o : groups_[k]->on_grouping(*g, direct[k])) out.push_back(std::move(o));
    // A probe on the path to each of those robot agents too (RobotAgent::connect).
    for (int a : reached) out.push_back(Command{0, id_, {}, id_, a, {}});
    return out;
  }
  if (const auto* c = std::get_if<Control>(&m)) {
    (c->stop ? done_ : c->step == 0 ? control0_ : go_) = true;
    return out;
  }
  const auto* s = std::get_if<States>(&m);
  // Copies for this agent; before a robot agent heard of this agent (realtime), it addresses
  // a group of it by the group's id.
  if (!s || s->group < 0 || s->cell >= 0 || group_of_.empty()) return out;
  const auto to = static_cast<std::size_t>(s->group);
  if (to >= slot_of_group_.size() || slot_of_group_[to] < 0) return out;
  check_states(*s, group_of_.size());
  // Each robot to the steering of its group; one pass, in the sample's order.
  std::vector<std::vector<std::size_t>> at(groups_.size());
  for (std::size_t i = 0; i < s->robots.size(); ++i) {
    const auto g = static_cast<std::size_t>(group_of_[static_cast<std::size_t>(s->robots[i])]);
    const int slot = g < slot_of_group_.size() ? slot_of_group_[g] : -1;
    if (slot < 0)
      throw std::runtime_error(
          fmt::format("robot agent {} sent group agent {} robot {} of group {}", s->agent, id_,
                      s->robots[i], g));
    at[static_cast<std::size_t>(slot)].push_back(i);
  }
  const Points goals =
      clock_ == Clock::kLockstep ? book_.goals_of(*s) : Points{};  // realtime: unused
  for (std::size_t k = 0; k < groups_.size(); ++k)
    if (!at[k].empty()) groups_[k]->on_states(*s, at[k], goals);
  return out;
}

// Lock step: the commands of every group whose states are all in, assigned in parallel.
// Realtime: those of every group with a state after a new step of each of its robots.
std::vector<Message> GroupAgent::flush() {
  std::vector<Message> out;
  if (clock_ == Clock::kRealtime) {
    if (done_ || group_of_.empty()) return out;
    std::vector<Steering*> ready;
    for (auto& s : groups_)
      if (s->fresh()) ready.push_back(s.get());
    if (ready.empty()) return out;
    const std::int64_t now = wall_ns();
    for (auto* s : ready) s->add_age(age_, now, scenario_.controller.dt);
    return commands(ready, true);
  }
  // Each group's plan once it and the coordinator's control are connected; step 1 once the
  // coordinator has them all.
  if (control0_)
    for (auto& s : groups_)
      if (auto plan = s->plan_when_connected()) out.push_back(std::move(*plan));
  while (!done_ && go_) {
    std::vector<Steering*> ready;
    for (auto& s : groups_)
      if (s->ready()) ready.push_back(s.get());
    if (ready.empty()) break;
    for (auto* s : ready) s->take_ready();
    for (auto& o : commands(ready)) out.push_back(std::move(o));
  }
  return out;
}

// A group is direct if one of its robot agents is in another of my groups: its commands then
// go to each robot agent with the others it is in (one sample for all); else on its own topic
// (one sample to all, as good: each of its robot agents needs only it). By slot, from the
// grouping; `reached` gets the robot agents of the direct groups.
std::vector<char> GroupAgent::direct_groups(std::set<int>& reached) const {
  std::vector<std::set<int>> agents(groups_.size());
  for (std::size_t i = 0; i < group_of_.size(); ++i) {
    const auto g = static_cast<std::size_t>(group_of_[i]);
    if (g < slot_of_group_.size() && slot_of_group_[g] >= 0)
      agents[static_cast<std::size_t>(slot_of_group_[g])].insert(agent_of_[i]);
  }
  std::map<int, int> groups_of_agent;  // robot agent -> how many of my groups it is in
  for (const auto& in : agents)
    for (int a : in) ++groups_of_agent[a];
  std::vector<char> direct(groups_.size(), 0);
  for (std::size_t k = 0; k < groups_.size(); ++k) {
    for (int a : agents[k]) direct[k] = direct[k] || groups_of_agent[a] > 1;
    if (direct[k]) reached.insert(agents[k].begin(), agents[k].end());
  }
  return direct;
}

std::vector<Message> GroupAgent::commands(const std::vector<Steering*>& ready, bool fresh) {
  std::vector<Command> each(ready.size());
  auto one = [&](std::size_t k) {
    each[k] = fresh ? ready[k]->command_fresh() : ready[k]->command();
  };
  if (pool_)
    pool_->parallel_for(ready.size(), one);
  else
    for (std::size_t k = 0; k < ready.size(); ++k) one(k);
  if (clock_ == Clock::kRealtime) return {each.begin(), each.end()};
  // Lock step: a direct group's goals in one sample per robot agent and step for all the
  // direct groups it is in, in group order, its robots of each in ascending id order.
  std::vector<Message> out;
  std::map<std::pair<int, int>, Command> to;  // (step, robot agent)
  for (std::size_t k = 0; k < ready.size(); ++k) {
    Command& c = each[k];
    if (!ready[k]->direct()) {
      out.push_back(std::move(c));
      continue;
    }
    const std::vector<int>& robots = ready[k]->robots();
    for (std::size_t j = 0; j < robots.size(); ++j) {
      const int a = agent_of_[static_cast<std::size_t>(robots[j])];
      auto [it, added] = to.try_emplace({c.step, a}, Command{c.step, id_, {}, id_, a, {}});
      Command& mine = it->second;
      if (mine.groups.empty() || mine.groups.back() != c.group) mine.groups.push_back(c.group);
      mine.goal_index.push_back(c.goal_index[j]);
    }
  }
  for (auto& [key, c] : to) out.push_back(std::move(c));
  return out;
}

int GroupAgent::last_step() const {
  int least = groups_.front()->last_step();
  for (const auto& s : groups_) least = std::min(least, s->last_step());
  return least;
}

// The group that is furthest behind.
std::string GroupAgent::waiting_for() const {
  const Steering* behind = groups_.front().get();
  for (const auto& s : groups_)
    if (s->last_step() < behind->last_step()) behind = s.get();
  if (clock_ == Clock::kLockstep && !go_ && !group_of_.empty()) {
    if (!control0_) return "connecting: the coordinator's Control{0}";
    for (const auto& s : groups_)
      if (!s->planned()) return "connecting: " + s->waiting_for();
    return "connecting: the coordinator's go";
  }
  return behind->waiting_for();
}

std::chrono::microseconds GroupAgent::tick_period() const {
  return realtime_period(scenario_.controller.dt, clock_);
}

// Realtime: every dt, commands from the latest state of each robot of each group that had no
// fresh command since the last tick (some robot agent is late).
std::vector<Message> GroupAgent::tick() {
  if (done_ || group_of_.empty()) return {};
  std::vector<Steering*> late;
  const std::int64_t now = wall_ns();
  for (auto& s : groups_) {
    if (s->commanded_since_tick() || !s->has_news()) continue;
    late.push_back(s.get());
    s->add_age(age_, now, scenario_.controller.dt);
  }
  return commands(late);
}

}  // namespace swarmform::agents
