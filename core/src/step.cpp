#include "swarmform/step.hpp"

#include <fmt/format.h>

#include "parallel.hpp"

namespace swarmform {

StepJudge::Verdict StepJudge::judge(int step, const std::vector<MovingDisk>& states,
                                    const Points& goals) {
  const double tolerance = scenario_.controller.goal_tolerance;
  Verdict v;
  v.at_goal.resize(states.size());
  double remaining = 0;  // total distance beyond the tolerance, for the stall detector
  for (std::size_t i = 0; i < states.size(); ++i) {
    const double off = (states[i].position - goals[i]).norm();
    v.at_goal[i] = off <= tolerance;
    if (v.at_goal[i]) ++v.at_goal_count;
    remaining += std::max(0.0, off - tolerance);
  }
  v.stalls = stall_.stalls;
  if (v.at_goal_count == static_cast<int>(states.size())) {
    v.formed = true;  // a formed step is not judged for stalls
    return v;
  }
  stall_.update(step, remaining, scenario_.controller.stall_steps, scenario_.robots.max_speed,
                scenario_.controller.dt);
  v.stalls = stall_.stalls;
  if (step >= scenario_.controller.max_steps) {
    v.limit = true;
    v.reason =
        fmt::format("step limit {} reached with {} of {} robots at their goals ({} stalls)",
                    scenario_.controller.max_steps, v.at_goal_count, states.size(), v.stalls);
    return v;
  }
  v.breaking = stall_.breaking(step + 1);
  if (v.breaking) v.near_unfinished = parked_near_unfinished(states, v.at_goal, params_);
  return v;
}

GroupController::GroupController(PlannedGroup group, const ControllerParams& params)
    : group_(std::move(group)), params_(params) {
  if (!params_.reassign) {  // keep the plan's assignment: robots[i] -> goals[i]
    for (std::size_t i = 0; i < group_.robots.size(); ++i)
      warm_.row_to_col.push_back(static_cast<int>(i));
    have_warm_ = true;
  }
}

GroupController::Step GroupController::step(const std::vector<MovingDisk>& before,
                                            const StepJudge::Verdict* v, const Scenario& scenario) {
  Points positions;
  positions.reserve(group_.robots.size());
  for (int id : group_.robots) positions.push_back(before[static_cast<std::size_t>(id)].position);
  const bool breaking = v && v->breaking;
  ControllerParams p = params_;
  p.steer_around = !breaking;  // a stall may come from steering itself
  GroupCommand cmd =
      group_step(positions, group_.goals, have_warm_ ? &warm_ : nullptr, scenario.obstacles, p);
  warm_ = std::move(cmd.assignment);
  have_warm_ = true;
  Step out;
  out.preferred.reserve(group_.robots.size());
  out.goals.reserve(group_.robots.size());
  for (std::size_t i = 0; i < group_.robots.size(); ++i) {
    const auto id = static_cast<std::size_t>(group_.robots[i]);
    Vec2 pref = cmd.preferred[i];
    if (breaking)
      pref = break_symmetry(id, pref, v->at_goal[id], v->near_unfinished[id], v->stalls,
                            scenario.robots.max_speed);
    out.preferred.push_back(pref);
    out.goals.push_back(group_.goals[static_cast<std::size_t>(cmd.goal_of_robot[i])]);
  }
  return out;
}

std::vector<MovingDisk> step_robots(const std::vector<int>& ids, int step,
                                    const std::vector<MovingDisk>& before, const Points& preferred,
                                    const std::vector<Disk>& obstacles,
                                    const ControllerParams& params, ThreadPool* pool) {
  const NeighborGrid grid(before, params.orca.neighbor_dist);
  std::vector<MovingDisk> after(ids.size());
  auto one = [&](std::size_t j) {
    after[j] = robot_step(static_cast<std::size_t>(ids[j]), step, before, grid, obstacles,
                          preferred[j], params);
  };
  if (pool)
    pool->parallel_for(ids.size(), one);
  else
    for (std::size_t j = 0; j < ids.size(); ++j) one(j);
  return after;
}

}  // namespace swarmform
