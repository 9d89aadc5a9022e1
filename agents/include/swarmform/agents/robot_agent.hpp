// A robot agent of a distributed run: hosts one robot or many, says where they start, and
// moves them every step (core/step.hpp) on the goals their groups send, with ORCA against
// every neighbour. It hears only its neighbours: robot agents send each other their robots'
// states by cell (cells.hpp), and the coordinator's verdict says how many robots each cell
// holds, so that the lock step knows when it has heard them all.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <set>
#include <unordered_map>
#include <vector>

#include "swarmform/agents/agent.hpp"
#include "swarmform/agents/goal_book.hpp"
#include "swarmform/cells.hpp"
#include "swarmform/step.hpp"

namespace swarmform {
class ThreadPool;
}

namespace swarmform::agents {

class RobotAgent : public Agent {
 public:
  // With `threads` > 1 its robots are stepped in parallel; the steps are the same with any
  // count.
  RobotAgent(const Scenario& scenario, int agent, std::vector<int> robots, Points starts,
             Clock clock, int threads = 1);
  ~RobotAgent() override;
  std::vector<Message> start() override;
  std::vector<Message> handle(const Message& m) override;
  std::string waiting_for() const override;
  int last_step() const override { return step_ - 1; }
  std::chrono::microseconds tick_period() const override;
  std::optional<std::chrono::steady_clock::time_point> tick_origin() const override {
    return live_.origin;
  }
  std::vector<Message> tick() override;
  const DataAge* data_age() const override { return &live_.age; }

 private:
  std::vector<Message> on_grouping(const GroupingMsg& g);
  void on_command(const Command& c);     // on a group's topic
  void on_my_command(const Command& c);  // to this agent, for some of its groups (lock step)
  void on_neighbours(const States& s);
  // Step step_ of my robots from before_ (valid for known_) and the goals of my robots;
  // returns what it sends: its states to the coordinator, to its groups and to its cells.
  std::vector<Message> step_mine(const Points& goals, StepMode mode);
  // The cells within a step's reach of my robots, in before_ (realtime: and the distance two
  // robots close while a new cell's reader is matched).
  std::vector<int> cells_of_interest() const;

  const Scenario& scenario_;
  int agent_;
  std::vector<int> robots_;
  std::unordered_map<int, std::size_t> slot_;  // robot id -> index into robots_
  Points starts_;
  Clock clock_;
  ControllerParams params_;
  std::size_t n_;
  CellGrid cells_;
  std::vector<int> group_of_;   // of my robots, once the grouping is in
  std::map<int, int> host_of_;  // group -> the group agent hosting it, from its commands
  // Each of my robots' groups, from the grouping: the slot in robots_ of each of its robots in
  // ascending id order (-1: not mine). Its goals, which a command indexes, are book_'s.
  struct GroupGoals {
    std::vector<int> slots;
    std::vector<int> mine;  // the slots of my robots of it, in ascending id order
  };
  std::map<int, GroupGoals> group_goals_;
  GoalBook book_;               // every group's goals: States name them by index
  std::vector<int> goal_hint_;  // by robot of mine: its goal's index at the last step (or -1)
  std::unique_ptr<ThreadPool> pool_;
  int step_ = 1;  // the next step to compute
  // Every robot's state after step_ - 1 and the goal it headed for, by robot id: valid for
  // my robots and the neighbours in known_.
  std::vector<MovingDisk> before_;
  Points before_goals_;
  std::vector<int> known_;
  std::vector<int> interest_;       // cells, as last told to the bus
  std::vector<int> mine_per_cell_;  // my robots in each cell, after step_ - 1
  std::vector<Message> early_;      // what came before the grouping, handled after it

  // Lock step: step k waits for Command{k} of every group of my robots and, from step 2 on,
  // for the verdict on step k-1 and every neighbour's state after it. Before step 1 it
  // connects (connect()).
  struct PendingCommands {
    Points goals;  // my robots
    std::size_t groups_heard = 0;
  };
  struct Lockstep {
    std::map<int, PendingCommands> commands;
    SeenOnce seen_commands;
    std::map<int, Verdict> verdicts;
    StepStates neighbours;
    std::map<int, std::vector<int>> heard;  // by step: robots heard per cell
    SeenOnce seen_cells;                    // (step, agent * cells + cell)
    std::set<int> probed;                   // groups whose Command{0} came in
    std::set<int> hosts;                    // their group agents
    std::set<int> probed_hosts;             // whose Command{0} to this agent came in
    bool cells_sent = false;                // my States{0} went to the cells
    std::vector<Message> group_copies;      // and wait for the neighbours' to go to the groups
    bool connected = false;                 // they went
  } lock_;
  std::vector<Message> connect();
  Points* pending_goals(int step, int group);
  std::vector<Message> try_step();
  // My robots' States copies after `step` (their states `after` and goals, by slot): one per
  // group agent of their groups, and one per cell; `left`: realtime, each one's cell before.
  std::vector<Message> copies(int step, const std::vector<MovingDisk>& after, const Points& goals,
                              const std::vector<int>& left);
  bool heard_every_neighbour(int step, const Verdict& v) const;

  // Realtime: each step when its wall time comes (catching up a few steps a tick when late),
  // on the states it has heard of other robots, each at the step that bounds it best
  // (docs/method.md 6.3c): a few recent states of every robot in the cells it reads.
  struct Heard {
    int step = -1;
    MovingDisk state;
    Vec2 goal{0, 0};
    std::int64_t time_ns = 0;
  };
  static constexpr int kHistory = 8;  // states kept per robot
  static constexpr int kCatchUp = 3;  // steps at most per tick when behind the wall clock
  // Steps at most past the coordinator's last judged step it heard of: further, and the
  // coordinator could lose this agent's samples, which the topics keep 64 deep.
  static constexpr int kAhead = 40;
  struct Realtime {
    std::vector<std::vector<Heard>> heard;  // by robot id: by step % kHistory, or empty
    std::vector<int> latest;                // by robot id: its latest step heard, -1 none
    std::vector<int> gone;                  // by robot id: the step it was heard leaving, or -1
    std::vector<int> steps;                 // by robot id: the step of its state in before_
    std::vector<char> reading;              // by cell: among interest_
    Points goals;
    std::map<int, int> command_step;  // by group: the step of the command in goals
    std::optional<std::chrono::steady_clock::time_point> origin;  // when step 1 was due
    StepMode mode;      // the stall breaking, as the coordinator last said
    int mode_step = 0;  // the step it last judged
    DataAge age;
  } live_;
  void read_interest();  // live_.reading from interest_
  void hear(int robot, const Heard& h);
  void take_latest(const States& s);
  // before_, known_ and live_.steps for step step_ from what was heard.
  void prepare_realtime_step(std::int64_t now_ns);
};

}  // namespace swarmform::agents
