#include "swarmform/agents/robot_agent.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "swarmform/parallel.hpp"

namespace swarmform::agents {

RobotAgent::RobotAgent(const Scenario& scenario, int agent, std::vector<int> robots, Points starts,
                       Clock clock, int threads)
    : scenario_(scenario),
      agent_(agent),
      robots_(std::move(robots)),
      starts_(std::move(starts)),
      clock_(clock),
      params_(ControllerParams::from(scenario)),
      n_(static_cast<std::size_t>(scenario.robots.count)),
      cells_(scenario, step_reach(params_)) {
  for (std::size_t j = 0; j < robots_.size(); ++j) slot_[robots_[j]] = j;
  live_.goals = starts_;
  if (threads > 1 && robots_.size() > 1) pool_ = std::make_unique<ThreadPool>(threads);
}

RobotAgent::~RobotAgent() = default;

std::vector<Message> RobotAgent::start() { return {Hello{agent_, robots_, starts_}}; }

std::vector<Message> RobotAgent::handle(const Message& m) {
  if (const auto* g = std::get_if<GroupingMsg>(&m)) return on_grouping(*g);
  if (const auto* c = std::get_if<Control>(&m)) {
    if (c->stop) done_ = true;
    return {};
  }
  if (group_of_.empty()) {  // DDS may deliver a command or a neighbour before the grouping
    early_.push_back(m);
    return {};
  }
  std::vector<Message> out;
  if (const auto* c = std::get_if<Command>(&m)) {
    if (c->agent >= 0) {  // to one robot agent (lock step)
      if (c->agent != agent_ || clock_ != Clock::kLockstep) return {};
      if (c->step == 0)  // the probe of that path (connect())
        lock_.probed_hosts.insert(c->host);
      else
        on_my_command(*c);
    } else {
      const auto mine = group_goals_.find(c->group);
      if (mine == group_goals_.end()) return {};
      const GroupGoals& gg = mine->second;
      const auto [host, added] = host_of_.try_emplace(c->group, c->host);
      if (!added && host->second != c->host)
        throw std::runtime_error(fmt::format("group {} has two group agents, {} and {}", c->group,
                                             host->second, c->host));
      if (c->step == 0) {  // lock step: the probe of its group agent, before step 1 (connect())
        if (clock_ == Clock::kLockstep) {
          lock_.probed.insert(c->group);
          // A direct group (`groups` names it): its commands come on the host's topic to this
          // agent, which this agent reads from now on; else on the group's.
          if (!c->groups.empty() && lock_.hosts.insert(c->host).second)
            out.push_back(Interest{{}, {c->host}, agent_});
        }
      } else {
        if (c->goal_index.size() != gg.slots.size())
          throw std::runtime_error("malformed Command message: one goal per robot of the group");
        for (int j : c->goal_index)
          if (j < 0 || static_cast<std::size_t>(j) >= book_.goals(c->group).size())
            throw std::runtime_error("malformed Command message: no such goal");
        on_command(*c);
      }
    }
  } else if (const auto* s = std::get_if<States>(&m)) {
    if (s->cell < 0 || s->agent == agent_) return {};  // copies for others; my own
    check_states(*s, n_);
    on_neighbours(*s);
  } else if (const auto* v = std::get_if<Verdict>(&m)) {
    if (v->robots.size() != v->states.size() || v->robots.size() != v->goals.size())
      throw std::runtime_error("malformed Verdict message");
    // Verdict{0}, while connecting only: a copy that comes later would never be taken out.
    if (clock_ == Clock::kLockstep && v->step >= step_ - 1 && (v->step > 0 || !lock_.connected))
      lock_.verdicts.emplace(v->step, *v);
    if (clock_ == Clock::kRealtime && v->step > live_.mode_step) {  // judged; stall breaking
      live_.mode_step = v->step;
      live_.mode = v->next;
    }
  }
  if (clock_ != Clock::kLockstep) return out;
  for (auto& o : connect()) out.push_back(std::move(o));
  for (auto& o : try_step()) out.push_back(std::move(o));
  return out;
}

std::vector<Message> RobotAgent::on_grouping(const GroupingMsg& g) {
  if (!group_of_.empty()) return {};
  if (g.group_of.size() != n_ || g.starts.size() != n_ || g.goals.size() != n_ ||
      (clock_ == Clock::kLockstep && g.agent_of.size() != n_))
    throw std::runtime_error("malformed Grouping message");
  if (clock_ == Clock::kLockstep)
    for (int id : robots_)
      if (const int a = g.agent_of[static_cast<std::size_t>(id)]; a != agent_)
        throw std::runtime_error(fmt::format(
            "the grouping gives robot {} to robot agent {}, but robot agent {} hosts it", id, a,
            agent_));
  for (std::size_t j = 0; j < robots_.size(); ++j) {
    const auto id = static_cast<std::size_t>(robots_[j]);
    live_.goals[j] = g.goals[id];  // realtime: the plan's goals until the first command
    group_of_.push_back(g.group_of[id]);
    group_goals_[group_of_.back()];  // one entry per group of my robots
  }
  for (std::size_t i = 0; i < n_; ++i) {
    const auto mine = group_goals_.find(g.group_of[i]);
    if (mine == group_goals_.end()) continue;
    GroupGoals& gg = mine->second;
    const auto it = slot_.find(static_cast<int>(i));
    gg.slots.push_back(it == slot_.end() ? -1 : static_cast<int>(it->second));
    if (it != slot_.end()) gg.mine.push_back(static_cast<int>(it->second));
  }
  book_ = GoalBook(g.group_of, g.goals);
  // Step 1 starts from the starts, which the grouping gives for every robot.
  for (const auto& p : g.starts) before_.push_back(MovingDisk{p, Vec2::Zero()});
  before_goals_ = g.goals;  // as in sim: the plan's goal stands for the one held before step 1
  params_ = ControllerParams::from(scenario_, g.group_of, g.starts, g.goals);
  known_.resize(n_);
  for (std::size_t i = 0; i < n_; ++i) known_[i] = static_cast<int>(i);
  std::vector<Message> out;
  const bool realtime = clock_ == Clock::kRealtime;
  if (cells_.count() > 1 || realtime) {
    interest_ = cells_of_interest();
    out.push_back(Interest{interest_});
  }
  if (realtime) {  // every robot in the cells it reads is at its start after step 0
    live_.origin = std::chrono::steady_clock::now() +
                   std::chrono::nanoseconds(g.start_ns > 0 ? g.start_ns - wall_ns() : 0);
    live_.heard.resize(n_);
    live_.latest.assign(n_, -1);
    live_.gone.assign(n_, -1);
    live_.steps.assign(n_, -1);
    read_interest();
    for (std::size_t i = 0; i < n_; ++i)
      if (live_.reading[static_cast<std::size_t>(cells_.cell_of(g.starts[i]))])
        hear(static_cast<int>(i), Heard{0, before_[i], g.starts[i], 0});
  }
  for (const auto& m : std::exchange(early_, {}))
    for (auto& o : handle(m)) out.push_back(std::move(o));
  if (clock_ == Clock::kLockstep)
    for (auto& m : try_step()) out.push_back(std::move(m));
  return out;
}

// Lock step, before step 1: once every group of my robots has sent its probe (Command{0},
// naming the group agent that hosts it) and the coordinator its Verdict{0}, my robots' starts
// go to each cell as States{0}; once every neighbour's have come (the counts are in
// Verdict{0}), to each group agent. A group agent sends its plan once it has every robot's,
// and the coordinator gives the go with every plan and every robot's. Every path a step uses
// has then carried a sample (only cells that robots enter later are found during the steps),
// so discovery, which a lost datagram delays by a second with Fast DDS, is over before the
// steps begin (docs/distributed.md, "Connecting").
std::vector<Message> RobotAgent::connect() {
  if (lock_.connected || group_of_.empty() || lock_.probed.size() < group_goals_.size()) return {};
  for (int h : lock_.hosts)  // and each of their agents' on its path to this one
    if (!lock_.probed_hosts.count(h)) return {};
  const auto v0 = lock_.verdicts.find(0);
  if (v0 == lock_.verdicts.end()) return {};
  std::vector<Message> out;
  if (!lock_.cells_sent) {
    lock_.cells_sent = true;
    std::vector<MovingDisk> starts;
    Points goals;
    for (int id : robots_) {
      starts.push_back(before_[static_cast<std::size_t>(id)]);
      goals.push_back(before_goals_[static_cast<std::size_t>(id)]);
    }
    for (auto& m : copies(0, starts, goals, {}))
      (std::get<States>(m).cell >= 0 ? out : lock_.group_copies).push_back(std::move(m));
  }
  if (!heard_every_neighbour(0, v0->second)) return out;
  lock_.connected = true;
  lock_.verdicts.erase(v0);
  for (auto& m : std::exchange(lock_.group_copies, {})) out.push_back(std::move(m));
  return out;
}

void RobotAgent::on_command(const Command& c) {
  const GroupGoals& gg = group_goals_.at(c.group);
  const Points& goals_of_group = book_.goals(c.group);
  auto take = [&](Points& goals) {
    for (std::size_t j = 0; j < gg.slots.size(); ++j)
      if (gg.slots[j] >= 0)
        goals[static_cast<std::size_t>(gg.slots[j])] =
            goals_of_group[static_cast<std::size_t>(c.goal_index[j])];
  };
  if (clock_ == Clock::kRealtime) {  // the newest only: a twin's copy may arrive out of order
    int& newest = live_.command_step[c.group];
    if (c.step <= newest) return;
    newest = c.step;
    return take(live_.goals);
  }
  if (c.step < step_) return;
  if (Points* goals = pending_goals(c.step, c.group)) take(*goals);
}

// Lock step: the goals of my robots for `step` that `group`'s command fills in, or null if it
// came before (a twin's copy).
Points* RobotAgent::pending_goals(int step, int group) {
  if (!lock_.seen_commands.first(step, group)) return nullptr;
  PendingCommands& p = lock_.commands[step];
  if (p.groups_heard++ == 0) p.goals = starts_;
  return &p.goals;
}

// Lock step: the goals of my robots of the groups a group agent commands at once.
void RobotAgent::on_my_command(const Command& c) {
  std::size_t count = 0;
  for (std::size_t k = 0; k < c.groups.size(); ++k) {
    const auto mine = group_goals_.find(c.groups[k]);
    const auto host = host_of_.find(c.groups[k]);
    if (mine == group_goals_.end() || host == host_of_.end() || host->second != c.host ||
        (k > 0 && c.groups[k] <= c.groups[k - 1]))
      throw std::runtime_error(
          fmt::format("malformed Command message: group agent {} sends goals for group {}", c.host,
                      c.groups[k]));
    count += mine->second.mine.size();
  }
  if (c.goal_index.size() != count)
    throw std::runtime_error("malformed Command message: one goal per robot of its groups");
  if (c.step < step_) return;
  std::size_t at = 0;
  for (int g : c.groups) {
    const Points& goals_of_group = book_.goals(g);
    Points* goals = pending_goals(c.step, g);
    for (int slot : group_goals_.at(g).mine) {
      const int j = c.goal_index[at++];
      if (j < 0 || static_cast<std::size_t>(j) >= goals_of_group.size())
        throw std::runtime_error("malformed Command message: no such goal");
      if (goals)
        (*goals)[static_cast<std::size_t>(slot)] = goals_of_group[static_cast<std::size_t>(j)];
    }
  }
}

void RobotAgent::on_neighbours(const States& s) {
  if (s.cell >= cells_.count()) throw std::runtime_error("States names an unknown cell");
  if (clock_ == Clock::kRealtime) return take_latest(s);
  if (s.step < step_ - 1 || !lock_.seen_cells.first(s.step, s.agent * cells_.count() + s.cell))
    return;
  lock_.neighbours.add(s.step, s.robots, s.states, book_.goals_of(s));
  auto& heard = lock_.heard[s.step];
  heard.resize(static_cast<std::size_t>(cells_.count()), 0);
  heard[static_cast<std::size_t>(s.cell)] += static_cast<int>(s.robots.size());
}

std::vector<int> RobotAgent::cells_of_interest() const {
  std::vector<char> near;
  // Realtime: a robot entering a newly read cell is heard once its reader is matched; within
  // kMatchS two robots close at most 2 V_p kMatchS.
  constexpr double kMatchS = 0.5;
  const double reach = step_reach(params_) +
                       (clock_ == Clock::kRealtime ? 2 * params_.orca.max_speed * kMatchS : 0.0);
  for (int id : robots_)
    cells_.cells_near(before_[static_cast<std::size_t>(id)].position, reach, near);
  std::vector<int> cells;
  for (std::size_t c = 0; c < near.size(); ++c)
    if (near[c]) cells.push_back(static_cast<int>(c));
  return cells;
}

std::vector<Message> RobotAgent::step_mine(const Points& goals, StepMode mode) {
  const bool realtime = clock_ == Clock::kRealtime;
  const RobotStepInput in{before_, before_goals_, known_, mode, realtime ? &live_.steps : nullptr};
  const std::vector<MovingDisk> after =
      step_robots(robots_, goals, step_, in, scenario_, params_, pool_.get());
  // Realtime: a robot that leaves a cell is sent there once more, so that its readers know
  // it has gone (and forget it) rather than keep it as a robot gone silent.
  std::vector<int> left(robots_.size(), -1);
  if (realtime)
    for (std::size_t j = 0; j < robots_.size(); ++j) {
      const int was = cells_.cell_of(before_[static_cast<std::size_t>(robots_[j])].position);
      if (was != cells_.cell_of(after[j].position)) left[j] = was;
    }
  for (std::size_t j = 0; j < robots_.size(); ++j) {
    before_[static_cast<std::size_t>(robots_[j])] = after[j];
    before_goals_[static_cast<std::size_t>(robots_[j])] = goals[j];
  }
  std::vector<Message> out = copies(step_, after, goals, left);
  if (cells_.count() > 1 || realtime) {
    if (auto interest = cells_of_interest(); interest != interest_) {
      interest_ = std::move(interest);
      out.push_back(Interest{interest_});
      if (realtime) read_interest();
    }
  }
  ++step_;
  return out;
}

std::vector<Message> RobotAgent::copies(int step, const std::vector<MovingDisk>& after,
                                        const Points& goals, const std::vector<int>& left) {
  // One copy per group agent of my robots' groups (it and the coordinator read it), one per
  // cell (the robot agents near it), each filled in one pass over my robots. A group whose
  // agent is not known yet (realtime, before its first command) is addressed by its own id.
  const bool realtime = clock_ == Clock::kRealtime;
  std::map<int, States> by_group, by_cell;
  // Each goal's index once per robot (all its copies name it), tried first at last step's.
  goal_hint_.resize(robots_.size(), -1);
  for (std::size_t j = 0; j < robots_.size(); ++j)
    goal_hint_[j] = book_.index_of(robots_[j], goals[j], goal_hint_[j]);
  auto add = [&](States& s, std::size_t j) {
    s.robots.push_back(robots_[j]);
    s.states.push_back(after[j]);
    s.goals.push_back(goals[j]);
    s.goal_index.push_back(goal_hint_[j]);
  };
  const bool cells = cells_.count() > 1 || realtime;
  if (cells) mine_per_cell_.assign(static_cast<std::size_t>(cells_.count()), 0);
  const std::int64_t now = wall_ns();
  for (std::size_t j = 0; j < robots_.size(); ++j) {
    const auto host = host_of_.find(group_of_[j]);
    const int g = host == host_of_.end() ? group_of_[j] : host->second;
    add(by_group.try_emplace(g, States{step, agent_, {}, {}, {}, g, -1, now}).first->second, j);
    if (!cells) continue;
    const int c = cells_.cell_of(after[j].position);
    ++mine_per_cell_[static_cast<std::size_t>(c)];
    add(by_cell.try_emplace(c, States{step, agent_, {}, {}, {}, -1, c, now}).first->second, j);
    if (!left.empty() && left[j] >= 0)
      add(by_cell.try_emplace(left[j], States{step, agent_, {}, {}, {}, -1, left[j], now})
              .first->second,
          j);
  }
  std::vector<Message> out;
  for (auto& [g, s] : by_group) GoalBook::keep_one(s), out.push_back(std::move(s));
  for (auto& [c, s] : by_cell) GoalBook::keep_one(s), out.push_back(std::move(s));
  return out;
}

std::string RobotAgent::waiting_for() const {
  if (group_of_.empty()) return "the grouping";
  if (clock_ == Clock::kLockstep && !lock_.connected)
    return fmt::format("connecting: probes of {} of {} group(s) and of {} of {} group agent(s){}",
                       lock_.probed.size(), group_goals_.size(), lock_.probed_hosts.size(),
                       lock_.hosts.size(),
                       lock_.verdicts.count(0) ? "" : ", the verdict on step 0");
  const auto it = lock_.commands.find(step_);
  std::string what =
      fmt::format("step {}: commands of {} of {} group(s)", step_,
                  it == lock_.commands.end() ? 0 : it->second.groups_heard, group_goals_.size());
  if (step_ > 1 && !lock_.verdicts.count(step_ - 1))
    what += fmt::format(", the verdict on step {}", step_ - 1);
  return what;
}

// ---------------------------------------------------------------------------- lock step

bool RobotAgent::heard_every_neighbour(int step, const Verdict& v) const {
  if (cells_.count() == 1) return true;  // the verdict carries every state
  if (v.cell_counts.size() != static_cast<std::size_t>(cells_.count()))
    throw std::runtime_error("malformed Verdict message: cell counts");
  const auto it = lock_.heard.find(step);
  for (int c : interest_) {
    const auto k = static_cast<std::size_t>(c);
    const int heard = it == lock_.heard.end() ? 0 : it->second[k];
    if (heard < v.cell_counts[k] - mine_per_cell_[k]) return false;
  }
  return true;
}

// Step k once every group of my robots has sent Command{k} and, after step 1, the verdict on
// step k-1 and every neighbour's state after it are in.
std::vector<Message> RobotAgent::try_step() {
  std::vector<Message> out;
  while (!done_) {
    const auto cmd = lock_.commands.find(step_);
    if (cmd == lock_.commands.end() || cmd->second.groups_heard < group_goals_.size()) break;
    StepMode mode;
    if (step_ > 1) {
      const auto v = lock_.verdicts.find(step_ - 1);
      if (v == lock_.verdicts.end()) break;
      if (v->second.last) {  // the coordinator stops the run
        done_ = true;
        break;
      }
      if (!heard_every_neighbour(step_ - 1, v->second)) break;
      mode = v->second.next;
      // The neighbours: every robot after step k-1, or those of my cells, and mine, exact.
      if (cells_.count() == 1) {
        const Verdict& all = v->second;
        for (std::size_t i = 0; i < all.robots.size(); ++i) {
          before_[static_cast<std::size_t>(all.robots[i])] = all.states[i];
          before_goals_[static_cast<std::size_t>(all.robots[i])] = all.goals[i];
        }
        known_ = all.robots;
      } else {
        known_ = robots_;
        lock_.neighbours.take(step_ - 1, before_, before_goals_, &known_);
      }
      lock_.verdicts.erase(v);
    }
    const Points goals = std::move(cmd->second.goals);
    lock_.commands.erase(cmd);
    lock_.seen_commands.forget_before(step_ + 1);
    lock_.neighbours.forget_before(step_);
    lock_.heard.erase(lock_.heard.begin(), lock_.heard.lower_bound(step_));
    lock_.seen_cells.forget_before(step_);
    for (auto& m : step_mine(goals, mode)) out.push_back(std::move(m));
  }
  return out;
}

// ---------------------------------------------------------------------------- realtime

std::chrono::microseconds RobotAgent::tick_period() const {
  return realtime_period(scenario_.controller.dt, clock_);
}

void RobotAgent::read_interest() {
  live_.reading.assign(static_cast<std::size_t>(cells_.count()), 0);
  for (int c : interest_) live_.reading[static_cast<std::size_t>(c)] = 1;
}

void RobotAgent::hear(int robot, const Heard& h) {
  auto& ring = live_.heard[static_cast<std::size_t>(robot)];
  if (ring.empty()) ring.resize(kHistory);
  Heard& slot = ring[static_cast<std::size_t>(h.step % kHistory)];
  if (slot.step < h.step) slot = h;
  int& latest = live_.latest[static_cast<std::size_t>(robot)];
  latest = std::max(latest, h.step);
}

void RobotAgent::take_latest(const States& s) {
  if (live_.latest.empty()) return;
  const Points goals = book_.goals_of(s);
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const auto id = static_cast<std::size_t>(s.robots[i]);
    if (slot_.count(s.robots[i]) || s.step <= live_.latest[id] - kHistory) continue;
    // A state from before it left (a twin's copy may arrive after the newer one): not a ghost.
    if (s.step <= live_.gone[id]) continue;
    // Its newest state is in a cell this agent does not read: it has gone, and will be heard
    // again when it comes back into one.
    if (s.step >= live_.latest[id] &&
        !live_.reading[static_cast<std::size_t>(cells_.cell_of(s.states[i].position))]) {
      live_.latest[id] = -1;
      live_.gone[id] = s.step;
      live_.heard[id].clear();
      continue;
    }
    hear(s.robots[i], Heard{s.step, s.states[i], goals[i], s.time_ns});
  }
}

// Each robot heard, at the state that bounds its path at step k best: after k - 1 (exact),
// else the least uncertain one heard (orca.hpp bound_stale).
void RobotAgent::prepare_realtime_step(std::int64_t now_ns) {
  const int k = step_;
  known_ = robots_;
  for (int id : robots_) live_.steps[static_cast<std::size_t>(id)] = k - 1;
  for (std::size_t i = 0; i < n_; ++i) {
    if (live_.latest[i] < 0 || slot_.count(static_cast<int>(i))) continue;
    const Heard& newest = live_.heard[i][static_cast<std::size_t>(live_.latest[i] % kHistory)];
    if (!live_.reading[static_cast<std::size_t>(cells_.cell_of(newest.state.position))]) {
      live_.latest[i] = -1;  // in a cell no longer read: farther than a step's reach
      live_.heard[i].clear();
      continue;
    }
    const Heard* best = nullptr;
    double least = 0;
    for (const Heard& h : live_.heard[i]) {
      if (h.step < 0) continue;
      if (h.step == k - 1) {
        best = &h;
        break;
      }
      const double u = bound_stale(h.state, k - 1 - h.step, params_.orca).uncertainty;
      if (!best || u < least) best = &h, least = u;
    }
    if (!best) continue;
    known_.push_back(static_cast<int>(i));
    before_[i] = best->state;
    before_goals_[i] = best->goal;
    live_.steps[i] = best->step;
    // The age of the newest state heard of it.
    live_.age.steps.add(k - 1 - live_.latest[i]);
    if (newest.time_ns > 0) live_.age.ms.add(ms_between(newest.time_ns, now_ns));
  }
  std::sort(known_.begin(), known_.end());
}

// The steps due by now (one a tick, a few more when behind the wall clock), each on what it
// has heard: its own robots exact, the others as prepare_realtime_step bounds them.
std::vector<Message> RobotAgent::tick() {
  if (done_ || group_of_.empty()) return {};
  const auto now = std::chrono::steady_clock::now();
  const auto dt = std::chrono::duration<double>(scenario_.controller.dt);
  // Steps due: step 1 at the origin, step k at origin + (k - 1) dt (a quarter-step early
  // counts: ticks come every dt, a little late).
  const int due = 1 + static_cast<int>(std::floor((now - *live_.origin) / dt + 0.25));
  std::vector<Message> out;
  for (int taken = 0;
       taken < kCatchUp && step_ <= due && step_ <= live_.mode_step + kAhead && !done_; ++taken) {
    live_.age.behind.add(due - step_);
    prepare_realtime_step(wall_ns());
    for (auto& m : step_mine(live_.goals, live_.mode)) out.push_back(std::move(m));
  }
  return out;
}

}  // namespace swarmform::agents
