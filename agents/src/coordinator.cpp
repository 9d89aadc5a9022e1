#include "swarmform/agents/coordinator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "step_recorder.hpp"

namespace swarmform::agents {

Coordinator::Coordinator(const Scenario& scenario, std::uint64_t seed, Method method, Clock clock,
                         CoordinatorOptions options)
    : scenario_(scenario),
      seed_(seed),
      method_(method),
      clock_(clock),
      options_(options),
      n_(static_cast<std::size_t>(scenario.robots.count)),
      starts_(n_, Vec2::Zero()),
      present_(n_, 0),
      cells_(scenario, step_reach(ControllerParams::from(scenario))) {}

Coordinator::~Coordinator() = default;

const SimResult& Coordinator::result() const {
  if (recorder_) recorder_->finish();
  return result_;
}

std::vector<Message> Coordinator::handle(const Message& m) {
  if (const auto* hello = std::get_if<Hello>(&m)) return on_hello(*hello);
  if (const auto* plan = std::get_if<PlanMsg>(&m)) return on_plan(*plan);
  const auto* s = std::get_if<States>(&m);
  // The group agents' copies (`group` names the group agent): together they hold every robot
  // once; cells are for the robot agents.
  if (!s || s->group < 0 || s->cell >= 0) return {};
  if (step_ == 0 || done_) return {};
  check_states(*s, n_);
  const int sender = s->agent * static_cast<int>(plan_.groups.size()) + s->group;
  if (s->step == 0) {  // lock step: connecting (RobotAgent::connect)
    if (clock_ != Clock::kLockstep || started_at_ || !lock_.seen.first(0, sender)) return {};
    connected_ += s->robots.size();
    return maybe_start();
  }
  if (s->step < step_ || !lock_.seen.first(s->step, sender)) return {};
  lock_.states.add(s->step, s->robots, s->states, book_.goals_of(*s));
  if (clock_ == Clock::kRealtime && s->time_ns > 0) {
    auto [it, fresh] = lock_.taken_ns.try_emplace(s->step, s->time_ns);
    if (!fresh) it->second = std::min(it->second, s->time_ns);
  }
  if (s->step == step_) lock_.heard[s->agent] += s->robots.size();
  if (!started_at_) started_at_ = std::chrono::steady_clock::now();  // realtime: a plan is late
  std::vector<Message> out;
  while (!done_ && lock_.states.count(step_) >= n_) {
    lock_.states.take(step_, lock_.after, lock_.goals);
    lock_.seen.forget_before(step_ + 1);
    if (const auto t = lock_.taken_ns.find(step_); t != lock_.taken_ns.end()) {
      age_.add_wall(t->second, wall_ns(), scenario_.controller.dt);
      lock_.taken_ns.erase(lock_.taken_ns.begin(), std::next(t));
    }
    lock_.heard.clear();  // the next step's states come only after its verdict
    for (auto& msg : finish_step(lock_.after, lock_.goals)) out.push_back(std::move(msg));
  }
  return out;
}

// Everyone is here: group (the paper's Section III) and tell everyone; the group agents plan
// and start the steps.
std::vector<Message> Coordinator::on_hello(const Hello& hello) {
  if (hello.robots.size() != hello.starts.size())
    throw std::runtime_error("malformed Hello message");
  agents_[hello.agent] = hello.robots;
  for (std::size_t i = 0; i < hello.robots.size(); ++i) {
    const auto id = static_cast<std::size_t>(hello.robots[i]);
    if (id >= n_)
      throw std::runtime_error(fmt::format("robot agent {} hosts robot {}, but the scenario has {}",
                                           hello.agent, id, n_));
    if (!present_[id]) ++present_count_;
    present_[id] = 1;
    starts_[id] = hello.starts[i];
  }
  if (present_count_ < n_ || step_ > 0) return {};
  plan_ = make_plan(scenario_, starts_, seed_, method_);
  book_ = GoalBook(plan_.group_of_robot(), plan_.goal_of_robot());
  begin_run(result_, scenario_, plan_, options_.trajectory);
  current_.assign(n_, MovingDisk{});
  for (std::size_t i = 0; i < n_; ++i) current_[i].position = starts_[i];
  lock_.after = current_;
  lock_.goals = result_.goal;
  recorder_ = std::make_unique<StepRecorder>(result_, scenario_, current_);
  judge_.emplace(scenario_);
  for (std::size_t i = 0; i < n_; ++i) everyone_.push_back(static_cast<int>(i));
  step_ = 1;
  // Realtime: step 1 a little later, when every process has the grouping.
  constexpr std::int64_t kStartDelayNs = 300'000'000;
  const std::int64_t start = clock_ == Clock::kRealtime ? wall_ns() + kStartDelayNs : 0;
  std::vector<int> agent_of(n_, -1);
  for (const auto& [agent, robots] : agents_)
    for (int id : robots) agent_of[static_cast<std::size_t>(id)] = agent;
  std::vector<Message> out{GroupingMsg{plan_.group_of_robot(), starts_, plan_.goal_of_robot(),
                                       start, std::move(agent_of)}};
  // Lock step: samples of step 0 on the verdict's and the control's paths, which the robot
  // agents and the group agents wait for to connect (RobotAgent::connect).
  // With cells, Verdict{0} counts the robots of each at the start, as every verdict does.
  if (clock_ == Clock::kLockstep) {
    Verdict v0{0, false, {}, {}, {}, {}, {}, wall_ns()};
    if (cells_.count() > 1) {
      v0.cell_counts.assign(static_cast<std::size_t>(cells_.count()), 0);
      for (const auto& p : starts_) ++v0.cell_counts[static_cast<std::size_t>(cells_.cell_of(p))];
    }
    out.push_back(std::move(v0));
    out.push_back(Control{0, false, false, ""});
  }
  start_ns_ = start;
  return out;
}

std::vector<Message> Coordinator::on_plan(const PlanMsg& plan) {
  if (step_ == 0) return {};  // not from this run: nobody can plan before the grouping
  if (plan.group < 0 || static_cast<std::size_t>(plan.group) >= plan_.groups.size())
    throw std::runtime_error(fmt::format("a plan from group agent {}, but this run has {} group(s)",
                                         plan.group, plan_.groups.size()));
  if (plan.goals != plan_.groups[static_cast<std::size_t>(plan.group)].goals)
    throw std::runtime_error(
        fmt::format("group agent {} planned other goals than the coordinator", plan.group));
  plans_[plan.group] = plan;
  return maybe_start();
}

std::vector<Message> Coordinator::maybe_start() {
  if (started_at_ || plans_.size() < plan_.groups.size()) return {};
  if (clock_ == Clock::kLockstep && connected_ < n_) return {};
  // Every path a step uses has carried a sample: the steps begin (in the lock step when the
  // group agents hear so). Realtime: at the time the grouping named for step 1.
  started_at_ = std::chrono::steady_clock::now();
  if (clock_ == Clock::kLockstep) return {Control{1, false, false, ""}};
  *started_at_ += std::chrono::nanoseconds(std::max<std::int64_t>(0, start_ns_ - wall_ns()));
  return {};
}

std::vector<Message> Coordinator::finish_step(const std::vector<MovingDisk>& after,
                                              const Points& goals) {
  verdict_ = judge_->judge(step_, after, goals);
  std::vector<Message> out;
  // Lock step: the robot agents wait for it. Realtime: nobody does; it is sent when the stall
  // breaking starts or ends, which the robot agents then apply from their next step, and
  // every kProgressEvery steps, so that no robot agent runs so far ahead of the judgement
  // that the samples it waits for fall out of the topics' history (RobotAgent::kAhead).
  constexpr int kProgressEvery = 16;
  if (clock_ == Clock::kLockstep) {
    out.push_back(verdict_message(after, goals));
  } else if (verdict_.next.breaking != mode_sent_.breaking ||
             verdict_.next.stalls != mode_sent_.stalls || step_ % kProgressEvery == 0) {
    mode_sent_ = verdict_.next;
    Verdict v;
    v.step = step_;
    v.next = mode_sent_;
    out.push_back(v);
  }
  recorder_->push(after, goals, step_);
  current_ = after;
  if (!verdict_.formed && !verdict_.limit) {
    ++step_;
    return out;
  }
  done_ = true;
  recorder_->finish();
  stopped_at_ = std::chrono::steady_clock::now();  // with the bookkeeping, as `sim` counts it
  end_run(result_, current_, verdict_, scenario_.controller.dt);
  Control stop;
  stop.step = step_ + 1;
  stop.stop = true;
  stop.formed = verdict_.formed;
  out.push_back(stop);
  return out;
}

Verdict Coordinator::verdict_message(const std::vector<MovingDisk>& after,
                                     const Points& goals) const {
  Verdict v;
  v.step = step_;
  v.time_ns = wall_ns();
  v.last = verdict_.formed || verdict_.limit;
  v.next = verdict_.next;
  if (cells_.count() == 1) {
    v.states = after;
    v.goals = goals;
    v.robots = everyone_;
  } else {
    v.cell_counts.assign(static_cast<std::size_t>(cells_.count()), 0);
    for (const auto& r : after)
      ++v.cell_counts[static_cast<std::size_t>(cells_.cell_of(r.position))];
  }
  return v;
}

std::string Coordinator::waiting_for() const {
  if (step_ == 0) {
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
  if (clock_ == Clock::kLockstep && !started_at_ && connected_ < n_)
    missing = fmt::format("connecting: no States{{0}} yet of {} of {} robots", n_ - connected_, n_);
  for (const auto& [agent, robots] : agents_) {
    if (clock_ == Clock::kLockstep && !started_at_) break;  // none before step 1
    const auto it = lock_.heard.find(agent);
    if (it == lock_.heard.end() || it->second < robots.size())
      missing += fmt::format("{}robot agent {}", missing.empty() ? "" : ", ", agent);
  }
  for (std::size_t g = 0; g < plan_.groups.size(); ++g)
    if (!plans_.count(static_cast<int>(g)))
      missing += fmt::format("{}the plan of group {}", missing.empty() ? "" : ", ", g);
  return fmt::format("step {}: {}", step_, missing.empty() ? "nothing" : missing);
}

std::string Coordinator::progress() const {
  if (step_ == 0) return fmt::format("coordinator: waiting for {}", waiting_for());
  return fmt::format("coordinator: step {:>6}  {:>5}/{} robots at their goals", step_,
                     verdict_.at_goal_count, n_);
}

}  // namespace swarmform::agents
