// The coordinator of a distributed run: waits for every robot's Hello, groups them, judges
// and records every step as `swarmform sim` does, tells the robot agents the verdict (and how
// many robots each cell holds), and stops the run when the formation is complete or the step
// limit is reached.
#pragma once

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "swarmform/agents/agent.hpp"
#include "swarmform/agents/goal_book.hpp"
#include "swarmform/cells.hpp"
#include "swarmform/sim.hpp"
#include "swarmform/step.hpp"

namespace swarmform::agents {

class StepRecorder;  // src/step_recorder.hpp

struct CoordinatorOptions {
  TrajectoryOptions trajectory;  // which steps' states it keeps for trajectory.csv
};

class Coordinator : public Agent {
 public:
  Coordinator(const Scenario& scenario, std::uint64_t seed, Method method, Clock clock,
              CoordinatorOptions options = {});
  ~Coordinator() override;
  std::vector<Message> handle(const Message& m) override;
  std::string waiting_for() const override;
  int last_step() const override { return step_ > 0 ? step_ - 1 : 0; }
  std::optional<int> pacing_step() const override { return step_; }
  std::string progress() const override;
  const DataAge* data_age() const override { return &age_; }

  // After done(): the plan and the run, as `swarmform sim` reports them.
  const Plan& plan() const { return plan_; }
  const SimResult& result() const;    // waits for the steps' bookkeeping
  int step() const { return step_; }  // the step it waits for; 0 before the grouping
  // When the steps began: everything before is discovery, grouping and planning.
  std::optional<std::chrono::steady_clock::time_point> started_at() const { return started_at_; }
  // When the last step was judged: the steps are over (the end's handshake follows).
  std::optional<std::chrono::steady_clock::time_point> stopped_at() const { return stopped_at_; }
  int at_goal_count() const { return verdict_.at_goal_count; }

 private:
  std::vector<Message> on_hello(const Hello& hello);
  std::vector<Message> on_plan(const PlanMsg& plan);
  // Lock step: the go (Control, step 1, no stop) once every group agent's plan and every
  // robot's States{0} are in; realtime: the start once every plan is in.
  std::vector<Message> maybe_start();
  // After step_: judge it, tell the robot agents, record it, and stop the run or go on.
  std::vector<Message> finish_step(const std::vector<MovingDisk>& after, const Points& goals);
  Verdict verdict_message(const std::vector<MovingDisk>& after, const Points& goals) const;

  const Scenario& scenario_;
  std::uint64_t seed_;
  Method method_;
  Clock clock_;
  CoordinatorOptions options_;
  std::size_t n_;
  // Before the run: who is here.
  Points starts_;
  std::vector<char> present_;
  std::size_t present_count_ = 0;
  std::map<int, std::vector<int>> agents_;  // robot agent -> its robots
  GoalBook book_;                           // every group's goals, once the plan is made
  // The run.
  Plan plan_;
  std::map<int, PlanMsg> plans_;  // group agents that reported their plan
  std::size_t connected_ = 0;     // lock step: robots whose States{0} came in
  std::int64_t start_ns_ = 0;     // realtime: when step 1 is due (wall_ns())
  int step_ = 0;
  std::optional<std::chrono::steady_clock::time_point> started_at_, stopped_at_;
  std::optional<StepJudge> judge_;
  CellGrid cells_;
  std::vector<int> everyone_;        // 0..n-1: a single-cell verdict names every robot
  StepJudge::Verdict verdict_;       // on the last step
  std::vector<MovingDisk> current_;  // every robot after the last step
  SimResult result_;
  // Records every step into result_ off the critical path; after result_, so it ends first.
  std::unique_ptr<StepRecorder> recorder_;

  // Each step's States gathered until complete, then judged and recorded, in step order.
  // Realtime runs too: each robot agent steps on its own, and a step is every robot after
  // its own step k, exactly as the robot agents took it.
  struct Lockstep {
    StepStates states;
    SeenOnce seen;
    std::map<int, std::size_t> heard;  // robot agent -> its robots heard of step_
    std::vector<MovingDisk> after;     // the step being judged, by robot id
    Points goals;
    std::map<int, std::int64_t> taken_ns;  // realtime: by step, when its first state was taken
  } lock_;
  DataAge age_;         // realtime: from a step's first state being taken to its judgement
  StepMode mode_sent_;  // realtime: the stall breaking last sent
};

}  // namespace swarmform::agents
