#include "swarmform/sim.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <limits>

#include "parallel.hpp"
#include "swarmform/error.hpp"

namespace swarmform {

namespace {

double clearance(const Points& positions, const std::vector<Disk>& obstacles, double r) {
  double least = std::numeric_limits<double>::infinity();
  for (const Vec2& p : positions)
    for (const Disk& o : obstacles) least = std::min(least, (p - o.center).norm() - r - o.radius);
  return least;
}

}  // namespace

void begin_run(SimResult& res, const Scenario& scenario, const Plan& plan, bool record_trajectory) {
  const std::size_t n = plan.starts.size();
  res.group_of.assign(n, 0);
  for (const auto& g : plan.groups)
    for (int id : g.robots) res.group_of[static_cast<std::size_t>(id)] = g.id;
  res.distance.assign(n, 0);
  res.goal = plan.goal_of_robot();
  res.min_robot_distance = min_pairwise_distance(plan.starts);
  res.min_obstacle_clearance = clearance(plan.starts, scenario.obstacles, scenario.robots.radius);
  if (record_trajectory) {
    std::vector<MovingDisk> start(n);
    for (std::size_t i = 0; i < n; ++i) start[i].position = plan.starts[i];
    res.trajectory.push_back(std::move(start));
  }
}

StepTally record_step(SimResult& res, const Scenario& scenario, const std::vector<MovingDisk>& before,
                      const std::vector<MovingDisk>& after, std::vector<char>& at_goal, int step,
                      bool record_trajectory) {
  const double dt = scenario.controller.dt, tolerance = scenario.controller.goal_tolerance;
  StepTally tally;
  Points positions(after.size());
  at_goal.resize(after.size());
  for (std::size_t i = 0; i < after.size(); ++i) {
    res.distance[i] += (after[i].position - before[i].position).norm();
    res.max_speed = std::max(res.max_speed, after[i].velocity.norm());
    res.max_accel = std::max(res.max_accel, (after[i].velocity - before[i].velocity).norm() / dt);
    positions[i] = after[i].position;
    const double off = (after[i].position - res.goal[i]).norm();
    at_goal[i] = off <= tolerance;
    if (at_goal[i]) ++tally.at_goal;
    tally.remaining += std::max(0.0, off - tolerance);
  }
  res.min_robot_distance = std::min(res.min_robot_distance, min_pairwise_distance(positions));
  res.min_obstacle_clearance =
      std::min(res.min_obstacle_clearance, clearance(positions, scenario.obstacles, scenario.robots.radius));
  if (record_trajectory) res.trajectory.push_back(after);
  res.steps = step;
  return tally;
}

void end_run(SimResult& res, const std::vector<MovingDisk>& final_state, double dt) {
  res.total_distance = 0;
  res.final_position.clear();
  for (std::size_t i = 0; i < final_state.size(); ++i) {
    res.total_distance += res.distance[i];
    res.final_position.push_back(final_state[i].position);
  }
  res.sim_time_s = res.steps * dt;
}

SimResult simulate(const Scenario& scenario, const Plan& plan, const SimOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const ControllerParams params = ControllerParams::from(scenario);
  const std::size_t n = plan.starts.size();
  const double dt = scenario.controller.dt;
  SimResult res;
  begin_run(res, scenario, plan, options.record_trajectory);
  std::vector<MovingDisk> state(n);
  for (std::size_t i = 0; i < n; ++i) state[i].position = plan.starts[i];

  // Each group starts from the plan's optimal assignment: robots[i] -> goals[i].
  std::vector<Assignment> warm(plan.groups.size());
  std::vector<char> have_warm(plan.groups.size(), !params.reassign);  // not vector<bool>: written in parallel
  for (std::size_t g = 0; g < plan.groups.size(); ++g)
    for (std::size_t i = 0; i < plan.groups[g].robots.size(); ++i)
      warm[g].row_to_col.push_back(static_cast<int>(i));

  const int threads = options.threads > 0 ? options.threads
                      : n >= 256 ? static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))
                                 : 1;
  ThreadPool pool(threads);
  std::vector<Vec2> preferred(n, Vec2::Zero());
  std::vector<MovingDisk> next(n);
  StallMonitor stall;
  std::vector<char> at_goal(n, 0);  // after the last step

  for (int step = 1; step <= scenario.controller.max_steps; ++step) {
    // Algorithm 2, lines 2-3, per group: re-assign on p(k-1), preferred velocities (19).
    ControllerParams step_params = params;
    step_params.steer_around = !stall.breaking(step);  // a stall may come from steering itself
    pool.parallel_for(plan.groups.size(), [&](std::size_t g) {
      const auto& group = plan.groups[g];
      Points positions;
      for (int id : group.robots) positions.push_back(state[static_cast<std::size_t>(id)].position);
      GroupCommand cmd = group_step(positions, group.goals, have_warm[g] ? &warm[g] : nullptr,
                                    scenario.obstacles, step_params);
      for (std::size_t i = 0; i < group.robots.size(); ++i) {
        const auto id = static_cast<std::size_t>(group.robots[i]);
        res.goal[id] = group.goals[static_cast<std::size_t>(cmd.goal_of_robot[i])];
        preferred[id] = cmd.preferred[i];
      }
      warm[g] = std::move(cmd.assignment);
      have_warm[g] = true;
    });
    if (stall.breaking(step)) {
      // Who is at its goal is judged as the last step ended (positions and goals of step k-1):
      // what a coordinator of a distributed run knows when it announces the next step.
      const std::vector<char> near_unfinished = parked_near_unfinished(state, at_goal, params);
      for (std::size_t i = 0; i < n; ++i)
        preferred[i] =
            break_symmetry(i, preferred[i], at_goal[i], near_unfinished[i], res.stalls, scenario.robots.max_speed);
    }
    // Lines 4-5, per robot: ORCA against neighbours of any group and obstacles, then (24).
    const NeighborGrid grid(state, params.orca.neighbor_dist);
    pool.parallel_for(n, [&](std::size_t i) {
      next[i] = robot_step(i, step, state, grid, scenario.obstacles, preferred[i], params);
    });

    const StepTally tally = record_step(res, scenario, state, next, at_goal, step, options.record_trajectory);
    state.swap(next);
    const int at_goal_count = tally.at_goal;
    const double remaining = tally.remaining;
    if (options.progress && step % options.progress_every == 0) options.progress(step, at_goal_count);
    if (at_goal_count == static_cast<int>(n)) {
      res.formed = true;
      break;
    }
    if (stall.update(step, remaining, scenario.controller.stall_steps, scenario.robots.max_speed, dt)) res.stalls = stall.stalls;
    if (step == scenario.controller.max_steps)
      res.reason = fmt::format("step limit {} reached with {} of {} robots at their goals ({} stalls)",
                               scenario.controller.max_steps, at_goal_count, n, res.stalls);
  }
  end_run(res, state, dt);
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

nlohmann::json report_json(const Scenario& scenario, const Plan& plan, const SimResult& res) {
  nlohmann::json j = to_json(plan);
  j["workspace"] = {{"min", {scenario.workspace.min.x(), scenario.workspace.min.y()}},
                    {"max", {scenario.workspace.max.x(), scenario.workspace.max.y()}}};
  j["radius"] = scenario.robots.radius;
  j["dt"] = scenario.controller.dt;
  j["goal_tolerance"] = scenario.controller.goal_tolerance;
  auto obstacles = nlohmann::json::array();
  for (const auto& o : scenario.obstacles)
    obstacles.push_back({{"center", {o.center.x(), o.center.y()}}, {"radius", o.radius}});
  j["obstacles"] = std::move(obstacles);
  j["formed"] = res.formed;
  if (!res.formed) j["reason"] = res.reason;
  j["steps"] = res.steps;
  j["sim_time_s"] = res.sim_time_s;
  j["wall_time_s"] = res.wall_time_s;
  j["total_distance"] = res.total_distance;
  j["min_robot_distance"] =
      std::isfinite(res.min_robot_distance) ? nlohmann::json(res.min_robot_distance) : nlohmann::json();
  j["min_obstacle_clearance"] =
      std::isfinite(res.min_obstacle_clearance) ? nlohmann::json(res.min_obstacle_clearance) : nlohmann::json();
  j["max_speed"] = res.max_speed;
  j["max_accel"] = res.max_accel;
  j["stalls"] = res.stalls;
  auto robots = nlohmann::json::array();
  for (std::size_t i = 0; i < res.goal.size(); ++i) {
    robots.push_back({{"id", i},
                      {"group", res.group_of[i]},
                      {"start", {plan.starts[i].x(), plan.starts[i].y()}},
                      {"goal", {res.goal[i].x(), res.goal[i].y()}},
                      {"final", {res.final_position[i].x(), res.final_position[i].y()}},
                      {"distance", res.distance[i]}});
  }
  j["robots"] = std::move(robots);
  return j;
}

void write_trajectory_csv(const std::string& path, const SimResult& res, double dt) {
  std::ofstream f(path);
  if (!f) throw InputError(path, "--out", "cannot write the file");
  f << "step,time,robot,group,x,y,vx,vy\n";
  std::string line;
  for (std::size_t k = 0; k < res.trajectory.size(); ++k) {
    for (std::size_t i = 0; i < res.trajectory[k].size(); ++i) {
      const auto& s = res.trajectory[k][i];
      line = fmt::format("{},{:.6g},{},{},{:.17g},{:.17g},{:.17g},{:.17g}\n", k, k * dt, i, res.group_of[i],
                         s.position.x(), s.position.y(), s.velocity.x(), s.velocity.y());
      f << line;
    }
  }
  if (!f) throw InputError(path, "--out", "cannot write the file");
}

}  // namespace swarmform
