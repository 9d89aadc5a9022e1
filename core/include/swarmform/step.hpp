// One step of the iterative controller (the paper's Algorithm 2) in the pieces that the
// reference simulator and the distributed agents share, so the method lives in one place:
//   group part   GroupController::step  (the assignment: a goal for each robot of a group)
//   robot part   step_robots            (preferred velocity (19), stall breaking, ORCA against
//                                        every neighbour, kinematics)
//   judgement    StepJudge::judge       (formed, step limit, stall)
// `simulate()` is a loop over exactly these; the agents call the same ones on the same data.
#pragma once

#include <string>
#include <vector>

#include "swarmform/controller.hpp"
#include "swarmform/planner.hpp"

namespace swarmform {

class ThreadPool;  // parallel.hpp

// What the robot part of step k takes from the verdict on step k-1.
struct StepMode {
  bool breaking = false;  // break a stall: no tangent steering, symmetry breaking
  int stalls = 0;         // stalls declared so far (seeds the symmetry breaking)
};

// What happens after a step: judged once per run (the simulator, or the coordinator of a
// distributed run, which has every robot's state anyway).
class StepJudge {
 public:
  StepJudge(const Scenario& scenario) : scenario_(scenario) {}
  struct Verdict {
    bool formed = false;  // every robot at its goal
    bool limit = false;   // the step limit reached unformed; `reason` says so
    std::string reason;
    int at_goal_count = 0;
    StepMode next;  // for the next step
  };
  // After `step`: every robot's state and the goal it headed for during the step.
  Verdict judge(int step, const std::vector<MovingDisk>& states, const Points& goals);

 private:
  const Scenario& scenario_;
  StallMonitor stall_;
};

// One group's part of every step. Keeps the last assignment to warm-start the next.
class GroupController {
 public:
  GroupController(PlannedGroup group, const ControllerParams& params);
  const PlannedGroup& group() const { return group_; }
  // The goal of each robot of the group (in the order of group().robots) for step k, from
  // every robot's state after step k-1 (by robot id; only the group's robots are read).
  Points step(const std::vector<MovingDisk>& before);
  // The same as indices into group().goals.
  std::vector<int> assign(const std::vector<MovingDisk>& before);

 private:
  PlannedGroup group_;
  ControllerParams params_;
  Assignment warm_;
  bool have_warm_ = false;
};

// How far a robot's step looks: every robot within this distance of a robot must be known to
// step it exactly (ORCA's neighbours and every robot within contact_reach()).
double step_reach(const ControllerParams& params);

// The robot part of step k for the robots `ids`, goals[j] being ids[j]'s goal: its preferred
// velocity (19), bent by the stall breaking of `mode`; its collision-free velocity (23)
// against its neighbours of any group and the obstacles; its new state (24).
// `before` and `before_goals` (by robot id) hold each robot's state after step k-1 and the goal
// it headed for then; only the robots in `known` are read, which must include every robot
// within step_reach() of one of `ids`. With a pool the robots are stepped in parallel; the
// result is the same.
// A realtime run steps on what it has heard: `steps` (by robot id) then gives the step each
// known robot's state is after; those not after k-1 are taken as StaleBounds (orca.hpp), which
// keeps every two robots apart whatever step each acts on (docs/method.md 6.3c). `ids` must be
// after k-1.
struct RobotStepInput {
  const std::vector<MovingDisk>& before;
  const Points& before_goals;
  const std::vector<int>& known;
  StepMode mode;
  const std::vector<int>* steps = nullptr;
};
std::vector<MovingDisk> step_robots(const std::vector<int>& ids, const Points& goals, int step,
                                    const RobotStepInput& in, const Scenario& scenario,
                                    const ControllerParams& params, ThreadPool* pool = nullptr);

}  // namespace swarmform
