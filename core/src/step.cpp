#include "swarmform/step.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "swarmform/parallel.hpp"

namespace swarmform {

StepJudge::Verdict StepJudge::judge(int step, const std::vector<MovingDisk>& states,
                                    const Points& goals) {
  const double tolerance = scenario_.controller.goal_tolerance;
  Verdict v;
  double remaining = 0;  // total distance beyond the tolerance, for the stall detector
  for (std::size_t i = 0; i < states.size(); ++i) {
    const double off = (states[i].position - goals[i]).norm();
    if (off <= tolerance) ++v.at_goal_count;
    remaining += std::max(0.0, off - tolerance);
  }
  v.next.stalls = stall_.stalls;
  if (v.at_goal_count == static_cast<int>(states.size())) {
    v.formed = true;  // a formed step is not judged for stalls
    return v;
  }
  stall_.update(step, remaining, scenario_.controller.stall_steps, scenario_.robots.max_speed,
                scenario_.controller.dt);
  v.next.stalls = stall_.stalls;
  if (step >= scenario_.controller.max_steps) {
    v.limit = true;
    v.reason =
        fmt::format("step limit {} reached with {} of {} robots at their goals ({} stalls)",
                    scenario_.controller.max_steps, v.at_goal_count, states.size(), v.next.stalls);
    return v;
  }
  v.next.breaking = stall_.breaking(step + 1);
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

std::vector<int> GroupController::assign(const std::vector<MovingDisk>& before) {
  Points positions;
  positions.reserve(group_.robots.size());
  for (int id : group_.robots) positions.push_back(before[static_cast<std::size_t>(id)].position);
  GroupCommand cmd = group_step(positions, group_.goals, have_warm_ ? &warm_ : nullptr, params_);
  warm_ = std::move(cmd.assignment);
  have_warm_ = true;
  return cmd.goal_of_robot;
}

Points GroupController::step(const std::vector<MovingDisk>& before) {
  Points goals;
  goals.reserve(group_.robots.size());
  for (int g : assign(before)) goals.push_back(group_.goals[static_cast<std::size_t>(g)]);
  return goals;
}

double step_reach(const ControllerParams& params) {
  return std::max(params.orca.neighbor_dist, contact_reach(params.orca));
}

std::vector<MovingDisk> step_robots(const std::vector<int>& ids, const Points& goals, int step,
                                    const RobotStepInput& in, const Scenario& scenario,
                                    const ControllerParams& params, ThreadPool* pool) {
  // Realtime: the robots heard at another step than k-1 as estimates with an uncertainty.
  thread_local std::vector<MovingDisk> estimates;
  thread_local std::vector<double> uncertainty;
  double largest = 0;
  if (in.steps) {
    estimates = in.before;
    uncertainty.assign(in.before.size(), -1);
    for (int id : in.known) {
      const auto i = static_cast<std::size_t>(id);
      const int lag = step - 1 - (*in.steps)[i];
      if (lag == 0) continue;
      const StaleBound b = bound_stale(in.before[i], lag, params.orca);
      estimates[i] = b.estimate;
      uncertainty[i] = b.uncertainty;
      largest = std::max(largest, b.uncertainty);
    }
  }
  const std::vector<MovingDisk>& robots = in.steps ? estimates : in.before;
  const StaleView view{uncertainty, largest};
  const NeighborGrid grid(robots, in.known, params.orca.neighbor_dist);
  ControllerParams p = params;
  p.steer_around = !in.mode.breaking;  // a stall may come from steering itself
  auto at_goal = [&](std::size_t id) {
    return (in.before[id].position - in.before_goals[id]).norm() <= p.goal_tolerance;
  };
  // Each known robot's avoidance radius, from the goal it held in the last step.
  // The caller's thread's, kept across steps; named through this reference, since the pool's
  // threads would see their own instances of a thread_local.
  thread_local std::vector<double> avoidance_memory;
  std::vector<double>& avoidance = avoidance_memory;
  avoidance.assign(in.before.size(), 0.0);
  for (int id : in.known) {
    const auto i = static_cast<std::size_t>(id);
    avoidance[i] = avoidance_radius((in.before[i].position - in.before_goals[i]).norm(), p);
  }
  const double time = (step - 1) * p.orca.dt;  // of the states before this step
  std::vector<MovingDisk> after(ids.size());
  auto one = [&](std::size_t j) {
    const auto id = static_cast<std::size_t>(ids[j]);
    const double time_left = p.arrival ? (*p.arrival)[id] - time : 0;
    Vec2 pref =
        preferred_velocity(in.before[id].position, goals[j], scenario.obstacles, p, time_left);
    if (in.mode.breaking) pref = break_symmetry(id, pref, at_goal(id), in.mode.stalls);
    after[j] = robot_step(id, step, robots, grid, scenario.obstacles, pref, p,
                          in.steps ? &view : nullptr, &avoidance);
  };
  if (pool)
    pool->parallel_for(ids.size(), one);
  else
    for (std::size_t j = 0; j < ids.size(); ++j) one(j);
  return after;
}

}  // namespace swarmform
