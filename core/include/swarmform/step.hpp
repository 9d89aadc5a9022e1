// One step of the iterative controller (the paper's Algorithm 2) in the pieces that the
// reference simulator and the distributed agents share, so the method lives in one place:
//   group part   GroupController::step  (assignment, preferred velocities, stall breaking)
//   robot part   step_robots            (ORCA against every neighbour, kinematics)
//   judgement    StepJudge::judge       (formed, step limit, stall)
// `simulate()` is a loop over exactly these; the agents call the same ones on the same data.
#pragma once

#include <string>
#include <vector>

#include "swarmform/controller.hpp"
#include "swarmform/planner.hpp"

namespace swarmform {

class ThreadPool;  // core/src/parallel.hpp

// What happens after a step. The simulator, the coordinator and every group agent each judge
// with their own StepJudge on the same data, so they agree without asking each other.
class StepJudge {
 public:
  StepJudge(const Scenario& scenario, const ControllerParams& params)
      : scenario_(scenario), params_(params) {}
  struct Verdict {
    bool formed = false;  // every robot at its goal
    bool limit = false;   // the step limit reached unformed; `reason` says so
    std::string reason;
    int at_goal_count = 0;
    std::vector<char> at_goal;          // per robot
    int stalls = 0;                     // stalls declared so far
    bool breaking = false;              // break the stall during the next step
    std::vector<char> near_unfinished;  // for the next step, when breaking
  };
  // After `step`: every robot's state and the goal it headed for during the step.
  Verdict judge(int step, const std::vector<MovingDisk>& states, const Points& goals);

 private:
  const Scenario& scenario_;
  ControllerParams params_;
  StallMonitor stall_;
};

// One group's part of every step. Keeps the last assignment to warm-start the next.
class GroupController {
 public:
  GroupController(PlannedGroup group, const ControllerParams& params);
  const PlannedGroup& group() const { return group_; }

  // Per robot of the group (in the order of group().robots).
  struct Step {
    Points preferred;
    Points goals;
  };
  // Step k from every robot's state after step k-1 (by robot id) and the verdict on step k-1
  // (nullptr for step 1, and in realtime runs, which do not break stalls).
  Step step(const std::vector<MovingDisk>& before, const StepJudge::Verdict* verdict,
            const Scenario& scenario);

 private:
  PlannedGroup group_;
  ControllerParams params_;
  Assignment warm_;
  bool have_warm_ = false;
};

// The robot part of step k for the robots `ids` (preferred[j] is ids[j]'s): each one's
// collision-free velocity against its neighbours of any group in `before` and the obstacles,
// and its new state. With a pool the robots are stepped in parallel; the result is the same.
std::vector<MovingDisk> step_robots(const std::vector<int>& ids, int step,
                                    const std::vector<MovingDisk>& before, const Points& preferred,
                                    const std::vector<Disk>& obstacles,
                                    const ControllerParams& params, ThreadPool* pool = nullptr);

}  // namespace swarmform
