#include "swarmform/sim.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>

#include "swarmform/error.hpp"
#include "swarmform/parallel.hpp"
#include "swarmform/step.hpp"

namespace swarmform {

namespace {

// The least surface gap to an obstacle; counts the robots inside one into `inside`.
double clearance(const Points& positions, const std::vector<Disk>& obstacles, double r,
                 std::size_t* inside = nullptr) {
  double least = std::numeric_limits<double>::infinity();
  for (const Vec2& p : positions)
    for (const Disk& o : obstacles) {
      const double gap = (p - o.center).norm() - r - o.radius;
      least = std::min(least, gap);
      if (inside && gap < 0) ++*inside;
    }
  return least;
}

// Keeps `state` after `step` if the policy says so; in the automatic mode, halves what is kept
// (every other kept step) and doubles the stride whenever the budget is exceeded.
void keep(SimResult& res, int step, const std::vector<MovingDisk>& state) {
  if (!res.trajectory_options.record || step % res.trajectory_every != 0) return;
  res.trajectory.push_back(state);
  res.trajectory_steps.push_back(step);
  if (res.trajectory_options.every > 0) return;
  while (res.trajectory.size() * state.size() > res.trajectory_options.auto_states &&
         res.trajectory.size() > 2) {
    res.trajectory_every *= 2;
    std::size_t kept = 0;
    for (std::size_t f = 0; f < res.trajectory.size(); ++f)
      if (res.trajectory_steps[f] % res.trajectory_every == 0) {
        if (kept != f) res.trajectory[kept] = std::move(res.trajectory[f]);  // never onto itself
        res.trajectory_steps[kept++] = res.trajectory_steps[f];
      }
    res.trajectory.resize(kept);
    res.trajectory_steps.resize(kept);
  }
}

}  // namespace

std::string trajectory_every_problem(int every) {
  return every < 0 ? fmt::format("{}: must be 1 or more (0: chosen by size)", every) : "";
}

void begin_run(SimResult& res, const Scenario& scenario, const Plan& plan,
               const TrajectoryOptions& trajectory) {
  const std::size_t n = plan.starts.size();
  res.group_of = plan.group_of_robot();
  res.distance.assign(n, 0);
  res.goal = plan.goal_of_robot();
  res.min_robot_distance = min_pairwise_distance(plan.starts);
  res.contacts = res.penetrations = 0;
  res.first_contact_step = res.first_penetration_step = 0;
  res.min_obstacle_clearance = clearance(plan.starts, scenario.obstacles, scenario.robots.radius);
  res.trajectory_options = trajectory;
  res.trajectory_every = std::max(1, trajectory.every);
  res.trajectory.clear();
  res.trajectory_steps.clear();
  std::vector<MovingDisk> start(n);
  for (std::size_t i = 0; i < n; ++i) start[i].position = plan.starts[i];
  keep(res, 0, start);
}

void record_step(SimResult& res, const Scenario& scenario, const std::vector<MovingDisk>& before,
                 const std::vector<MovingDisk>& after, const Points& goals, int step) {
  const double dt = scenario.controller.dt;
  Points positions(after.size());
  for (std::size_t i = 0; i < after.size(); ++i) {
    res.distance[i] += (after[i].position - before[i].position).norm();
    res.max_speed = std::max(res.max_speed, after[i].velocity.norm());
    res.max_accel = std::max(res.max_accel, (after[i].velocity - before[i].velocity).norm() / dt);
    positions[i] = after[i].position;
  }
  res.goal = goals;
  const PairSpacing spacing = pair_spacing(positions, 2 * scenario.robots.radius);
  res.min_robot_distance = std::min(res.min_robot_distance, spacing.least);
  res.contacts += spacing.closer;
  if (spacing.closer > 0 && res.first_contact_step == 0) {
    res.first_contact_step = step;
    res.first_contact_pairs = spacing.closer;
    res.first_contact_distance = spacing.least;
  }
  const std::size_t inside = res.penetrations;
  res.min_obstacle_clearance =
      std::min(res.min_obstacle_clearance,
               clearance(positions, scenario.obstacles, scenario.robots.radius, &res.penetrations));
  if (res.penetrations > inside && res.first_penetration_step == 0)
    res.first_penetration_step = step;
  keep(res, step, after);
  res.steps = step;
}

std::string contact_failure(const Scenario& scenario, const SimResult& res) {
  if (scenario.controller.allow_contacts) return "";
  if (res.first_contact_step > 0)
    return res.first_contact_pairs == 1
               ? fmt::format(
                     "2 robots came within {:.4g} of each other at step {} (2r = {:.4g}; "
                     "{} contacts in all)",
                     res.first_contact_distance, res.first_contact_step, 2 * scenario.robots.radius,
                     res.contacts)
               : fmt::format(
                     "{} pairs of robots came closer than 2r = {:.4g} at step {} (the "
                     "closest within {:.4g}; {} contacts in all)",
                     res.first_contact_pairs, 2 * scenario.robots.radius, res.first_contact_step,
                     res.first_contact_distance, res.contacts);
  if (res.first_penetration_step > 0)
    return fmt::format("a robot entered an obstacle at step {} ({} robot-steps inside in all)",
                       res.first_penetration_step, res.penetrations);
  return "";
}

void end_run(SimResult& res, const std::vector<MovingDisk>& final_state,
             const StepJudge::Verdict& last, double dt) {
  res.formed = last.formed;
  res.reason = last.reason;
  res.stalls = last.next.stalls;
  res.total_distance = 0;
  res.final_position.clear();
  for (std::size_t i = 0; i < final_state.size(); ++i) {
    res.total_distance += res.distance[i];
    res.final_position.push_back(final_state[i].position);
  }
  res.sim_time_s = res.steps * dt;
  // The end is always in the trajectory.
  if (res.trajectory_options.record &&
      (res.trajectory_steps.empty() || res.trajectory_steps.back() != res.steps)) {
    res.trajectory.push_back(final_state);
    res.trajectory_steps.push_back(res.steps);
  }
}

SimResult simulate(const Scenario& scenario, const Plan& plan, const SimOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const ControllerParams params =
      ControllerParams::from(scenario, plan.group_of_robot(), plan.starts, plan.goal_of_robot());
  const std::size_t n = plan.starts.size();
  SimResult res;
  begin_run(res, scenario, plan, options.trajectory);
  std::vector<MovingDisk> state(n);
  for (std::size_t i = 0; i < n; ++i) state[i].position = plan.starts[i];

  std::vector<GroupController> groups;
  for (const auto& g : plan.groups) groups.emplace_back(g, params);
  std::vector<int> everyone(n);
  for (std::size_t i = 0; i < n; ++i) everyone[i] = static_cast<int>(i);
  const int threads = options.threads > 0 ? options.threads
                      : n >= 256
                          ? static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))
                          : 1;
  ThreadPool pool(threads);
  Points goals = res.goal, last_goals = res.goal;
  StepJudge judge(scenario);
  StepJudge::Verdict verdict;  // on the last step; none before step 1

  for (int step = 1; step <= scenario.controller.max_steps; ++step) {
    // Algorithm 2, line 2, per group: re-assign on p(k-1).
    pool.parallel_for(groups.size(), [&](std::size_t g) {
      const Points mine = groups[g].step(state);
      const auto& robots = groups[g].group().robots;
      for (std::size_t i = 0; i < robots.size(); ++i)
        goals[static_cast<std::size_t>(robots[i])] = mine[i];
    });
    // Lines 3-5, per robot: preferred velocity (19), ORCA against neighbours of any group and
    // obstacles, then (24).
    const RobotStepInput in{state, last_goals, everyone, verdict.next};
    std::vector<MovingDisk> next = step_robots(everyone, goals, step, in, scenario, params, &pool);
    record_step(res, scenario, state, next, goals, step);
    verdict = judge.judge(step, next, goals);
    state.swap(next);
    last_goals = goals;
    if (options.progress && step % options.progress_every == 0)
      options.progress(step, verdict.at_goal_count);
    if (verdict.formed || verdict.limit) break;
  }
  end_run(res, state, verdict, scenario.controller.dt);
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
  j["min_robot_distance"] = std::isfinite(res.min_robot_distance)
                                ? nlohmann::json(res.min_robot_distance)
                                : nlohmann::json();
  j["min_obstacle_clearance"] = std::isfinite(res.min_obstacle_clearance)
                                    ? nlohmann::json(res.min_obstacle_clearance)
                                    : nlohmann::json();
  j["contacts"] = res.contacts;
  j["obstacle_penetrations"] = res.penetrations;
  if (res.first_contact_step > 0) j["first_contact_step"] = res.first_contact_step;
  if (res.first_penetration_step > 0) j["first_penetration_step"] = res.first_penetration_step;
  if (auto why = contact_failure(scenario, res); !why.empty()) j["failure"] = why;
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
  std::ofstream out(path);
  if (!out) throw InputError(path, "--out", "cannot write the file");
  out << "step,time,robot,group,x,y,vx,vy\n";
  fmt::memory_buffer buffer;  // a frame at a time: one write per frame, not per row
  for (std::size_t frame = 0; frame < res.trajectory.size(); ++frame) {
    const int k = res.trajectory_steps[frame];
    buffer.clear();
    for (std::size_t i = 0; i < res.trajectory[frame].size(); ++i) {
      const auto& s = res.trajectory[frame][i];
      fmt::format_to(std::back_inserter(buffer),
                     "{},{:.6g},{},{},{:.17g},{:.17g},{:.17g},{:.17g}\n", k, k * dt, i,
                     res.group_of[i], s.position.x(), s.position.y(), s.velocity.x(),
                     s.velocity.y());
    }
    out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
  }
  if (!out) throw InputError(path, "--out", "cannot write the file");
}

}  // namespace swarmform
