// The three roles of a distributed run as message-driven state machines, with no DDS in them:
// the executables in coordinator/, group_agent/ and robot_agent/ feed them from the DDS bus,
// the tests from a MemoryBus. They call the same pure functions as the reference simulator,
// in the same order, so a lock-step run reproduces `swarmform sim` exactly.
#pragma once

#include <chrono>
#include <climits>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>

#include "swarmform/agents/messages.hpp"
#include "swarmform/controller.hpp"
#include "swarmform/planner.hpp"
#include "swarmform/sim.hpp"

namespace swarmform::agents {

// Which (step, sender) samples were handled: DDS may deliver a sample twice (a reader that
// matches late gets the writer's history), and each must count once.
class SeenOnce {
 public:
  bool first(int step, int sender) { return seen_.insert({step, sender}).second; }
  bool has(int step, int sender) const { return seen_.count({step, sender}) > 0; }
  void forget_before(int step) { seen_.erase(seen_.begin(), seen_.lower_bound({step, INT_MIN})); }

 private:
  std::set<std::pair<int, int>> seen_;
};

// Lock step: every step waits for all its inputs, and the run equals `swarmform sim`.
// Realtime: robot agents move every dt of wall time with the latest data they have, as real
// robots would, and the coordinator samples the swarm every dt.
enum class Clock { kLockstep, kRealtime };

// The States of each step as they come in from the robot agents, gathered by robot id.
class StepStates {
 public:
  explicit StepStates(std::size_t robots) : n_(robots) {}
  void add(const States& s);
  void put(int step, std::vector<MovingDisk> states, Points goals);  // a whole step at once
  bool complete(int step) const;
  std::size_t count(int step) const;
  // Takes a complete step out: every robot's state after it, and the goal each headed for.
  std::pair<std::vector<MovingDisk>, Points> take(int step);

 private:
  struct Step {
    std::vector<MovingDisk> states;
    Points goals;
    std::size_t count = 0;
  };
  std::size_t n_;
  std::map<int, Step> steps_;
};

// Every agent: hand it what arrived, collect what it says.
class Agent {
 public:
  virtual ~Agent() = default;
  virtual std::vector<Message> handle(const Message& m) = 0;
  virtual std::vector<Message> start() { return {}; }
  // What it waits for now, for messages about a stuck run.
  virtual std::string waiting_for() const { return ""; }
  // The last step it finished, for its heartbeat.
  virtual int last_step() const { return 0; }
  // The realtime clock: tick() is due every tick_period() of wall time (zero: never).
  virtual std::chrono::microseconds tick_period() const { return std::chrono::microseconds(0); }
  virtual std::vector<Message> tick() { return {}; }
  bool done() const { return done_; }

 protected:
  bool done_ = false;
};

// What happens after a step, judged the same way by the coordinator and every group agent
// (the same functions on the same data, so they agree without asking each other).
class StepJudge {
 public:
  StepJudge(const Scenario& scenario, const ControllerParams& params)
      : scenario_(scenario), params_(params) {}
  struct Verdict {
    bool formed = false, limit = false;  // every robot at its goal; the step limit reached
    int at_goal_count = 0;
    double remaining = 0;
    std::vector<char> at_goal;
    bool breaking = false;  // for the next step: break the stall
    int stalls = 0;
    std::vector<char> near_unfinished;  // for the next step, when breaking
  };
  // After `step`: every robot's state and the goal it headed for during the step.
  Verdict judge(int step, const std::vector<MovingDisk>& states, const Points& goals);

 private:
  const Scenario& scenario_;
  ControllerParams params_;
  StallMonitor stall_;
};

class Coordinator : public Agent {
 public:
  Coordinator(const Scenario& scenario, std::uint64_t seed, Method method,
              bool record_trajectory = true, Clock clock = Clock::kLockstep);
  std::vector<Message> handle(const Message& m) override;
  std::chrono::microseconds tick_period() const override;
  std::vector<Message> tick() override;
  // After done(): the plan and the run, as `swarmform sim` reports them.
  const Plan& plan() const { return plan_; }
  const SimResult& result() const { return result_; }
  int step() const { return step_; }  // the step it waits for; 0 before the grouping
  int last_step() const override { return step_ > 0 ? step_ - 1 : 0; }
  // When the steps began: everything before is discovery, grouping and planning.
  std::optional<std::chrono::steady_clock::time_point> started_at() const { return started_at_; }
  int at_goal_count() const;
  // What it is waiting for, e.g. "a Hello from 2 robot(s): 3, 7" or "step 4: robot agent 5".
  std::string waiting_for() const override;

 private:
  std::vector<Message> finish_step();
  std::vector<Message> judge(const std::vector<MovingDisk>& next, const Points& goals);
  const Scenario& scenario_;
  std::uint64_t seed_;
  Method method_;
  bool record_;
  Clock clock_;
  ControllerParams params_;
  std::size_t n_;
  Points starts_;
  std::vector<char> present_;
  std::map<int, std::vector<int>> agents_;  // robot agent -> its robots
  std::size_t present_count_ = 0;
  bool grouped_ = false;
  Plan plan_;
  std::map<int, PlanMsg> plans_;
  int step_ = 0;
  std::optional<std::chrono::steady_clock::time_point> started_at_;
  StepStates states_;
  SeenOnce seen_states_;
  std::vector<MovingDisk> current_;
  std::optional<StepJudge> judge_;
  SimResult result_;
  std::vector<char> at_goal_;
  std::map<int, int> latest_step_;  // realtime: robot agent -> its latest step
  std::vector<MovingDisk> latest_;  // realtime: the latest state of every robot
  Points latest_goals_;
};

class GroupAgent : public Agent {
 public:
  GroupAgent(const Scenario& scenario, std::uint64_t seed, Method method, int group,
             Clock clock = Clock::kLockstep);
  std::vector<Message> handle(const Message& m) override;
  std::string waiting_for() const override;
  int last_step() const override { return next_ > 0 ? next_ - 1 : 0; }
  std::chrono::microseconds tick_period() const override;
  std::vector<Message> tick() override;

 private:
  // Command{k} from every robot after step k-1.
  Command command(int k, const std::vector<MovingDisk>& before, const StepJudge::Verdict* verdict);
  std::vector<Message> try_step();
  const Scenario& scenario_;
  std::uint64_t seed_;
  Method method_;
  int group_;
  Clock clock_;
  ControllerParams params_;
  std::size_t n_;
  std::optional<PlannedGroup> mine_;
  std::optional<StepJudge> judge_;
  int next_ = 1;  // the next step to command
  StepStates states_;
  SeenOnce seen_states_;
  Assignment warm_;
  bool have_warm_ = false;
  std::map<int, int> latest_step_;  // realtime: robot agent -> its latest step
  std::vector<MovingDisk> latest_;
};

class RobotAgent : public Agent {
 public:
  RobotAgent(const Scenario& scenario, int agent, std::vector<int> robots, Points starts,
             Clock clock = Clock::kLockstep);
  std::vector<Message> start() override;
  std::vector<Message> handle(const Message& m) override;
  std::string waiting_for() const override;
  int last_step() const override { return step_ - 1; }
  std::chrono::microseconds tick_period() const override;
  std::vector<Message> tick() override;

 private:
  std::vector<Message> try_step();
  const Scenario& scenario_;
  int agent_;
  std::vector<int> robots_;
  Points starts_;
  Clock clock_;
  ControllerParams params_;
  std::size_t n_;
  std::set<int> groups_;                           // of my robots, once the grouping is in
  int step_ = 1;                                   // the next step to compute
  std::map<int, std::vector<MovingDisk>> before_;  // by step k: every robot after step k-1
  std::map<int, std::vector<Vec2>> preferred_;     // by step, my robots
  std::map<int, Points> goal_;                     // by step, my robots
  std::map<int, std::size_t> commands_count_;      // by step: groups heard
  SeenOnce seen_commands_;
  std::vector<MovingDisk> mine_;        // realtime: my robots, exact
  std::vector<Vec2> latest_preferred_;  // realtime
  Points latest_goal_;                  // realtime
  std::optional<std::vector<MovingDisk>> latest_;
  int latest_step_ = 0;
};

// An in-process bus: every message reaches every other endpoint, in publish order.
class MemoryHub {
 public:
  std::unique_ptr<Bus> endpoint();

 private:
  friend class MemoryEndpoint;
  std::vector<std::deque<Message>*> inboxes_;
};

// All roles in one process over a MemoryHub, robots hosted `robots_per_agent` to an agent:
// the distributed protocol without the network, for tests.
struct InProcessRun {
  Plan plan;
  SimResult result;
};
InProcessRun run_in_process(const Scenario& scenario, std::uint64_t seed, Method method,
                            int robots_per_agent);

}  // namespace swarmform::agents
