#include "swarmform/controller.hpp"

#include <algorithm>

namespace swarmform {

ControllerParams ControllerParams::from(const Scenario& s) {
  ControllerParams c;
  const auto& k = s.controller;
  c.robot_radius = s.robots.radius;
  c.orca.radius = s.robots.radius * (1 + k.safety_margin);
  c.orca.contact_radius = s.robots.radius;
  c.orca.max_speed = s.robots.max_speed;
  c.orca.max_accel = s.robots.max_accel;
  c.orca.dt = k.dt;
  c.orca.time_horizon = k.time_horizon;
  c.orca.obstacle_time_horizon = k.obstacle_time_horizon;
  c.orca.neighbor_dist = k.neighbor_dist > 0 ? k.neighbor_dist
                                             : 2 * s.robots.max_speed * k.time_horizon + 4 * s.robots.radius;
  c.orca.max_neighbors = k.max_neighbors;
  // K_c >= V_p tau (the paper), and >= V_p^2 / a so that slowing down near the goal needs no
  // more than the acceleration limit.
  const double v = s.robots.max_speed;
  c.gain_distance = std::max({k.gain_distance, v * k.dt, v * v / s.robots.max_accel});
  c.goal_tolerance = k.goal_tolerance;
  c.reassign = k.reassign;
  return c;
}

Vec2 preferred_velocity(const Vec2& position, const Vec2& goal, const ControllerParams& params) {
  const Vec2 to_goal = goal - position;
  const double dist = to_goal.norm();
  if (dist == 0) return Vec2::Zero();
  return params.orca.max_speed * std::min(1.0, dist / params.gain_distance) * (to_goal / dist);
}

GroupCommand group_step(const Points& positions, const Points& goals, const Assignment* warm,
                        const ControllerParams& params) {
  GroupCommand cmd;
  const auto n = static_cast<Eigen::Index>(positions.size());
  if (params.reassign || !warm) {
    CostMatrix cost(n, n);
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < n; ++j)
        // Equivalent to the pseudo-cost -p.q (see pattern.cpp) and better conditioned.
        cost(i, j) = (positions[static_cast<std::size_t>(i)] - goals[static_cast<std::size_t>(j)]).squaredNorm();
    cmd.assignment = warm ? solve_assignment(cost, *warm) : solve_assignment(cost);
  } else {
    cmd.assignment = *warm;
  }
  cmd.goal_of_robot = cmd.assignment.row_to_col;
  cmd.preferred.reserve(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i)
    cmd.preferred.push_back(preferred_velocity(
        positions[i], goals[static_cast<std::size_t>(cmd.goal_of_robot[i])], params));
  return cmd;
}

MovingDisk robot_step(std::size_t self, const std::vector<MovingDisk>& robots,
                      const NeighborGrid& grid, const std::vector<Disk>& obstacles,
                      const Vec2& preferred, const ControllerParams& params) {
  const auto neighbors = grid.near(self, params.orca.neighbor_dist, params.orca.max_neighbors);
  MovingDisk next;
  next.velocity = orca_velocity(self, robots, neighbors, obstacles, preferred, params.orca);
  next.position = robots[self].position + next.velocity * params.orca.dt;
  return next;
}

}  // namespace swarmform
