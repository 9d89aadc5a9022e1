#include "swarmform/controller.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "swarmform/rng.hpp"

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
  c.orca.neighbor_dist = k.neighbor_dist > 0
                             ? k.neighbor_dist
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

ControllerParams ControllerParams::from(const Scenario& s, const std::vector<int>& group_of,
                                        const Points& starts, const Points& goals) {
  ControllerParams c = from(s);
  auto times = arrival_times(s, group_of, starts, goals);
  if (!times.empty()) c.arrival = std::make_shared<const std::vector<double>>(std::move(times));
  return c;
}

std::vector<double> arrival_times(const Scenario& s, const std::vector<int>& group_of,
                                  const Points& starts, const Points& goals) {
  if (!s.controller.synchronized_arrival) return {};
  std::vector<double> farthest;  // by group
  for (std::size_t i = 0; i < group_of.size(); ++i) {
    const auto g = static_cast<std::size_t>(group_of[i]);
    if (g >= farthest.size()) farthest.resize(g + 1, 0);
    farthest[g] = std::max(farthest[g], (goals[i] - starts[i]).norm());
  }
  const double v = s.robots.max_speed;
  std::vector<double> times(group_of.size());
  for (std::size_t i = 0; i < group_of.size(); ++i)
    times[i] = farthest[static_cast<std::size_t>(group_of[i])] / v + v / (2 * s.robots.max_accel);
  return times;
}

double avoidance_radius(double distance_to_goal, const ControllerParams& params) {
  const double r = params.robot_radius, full = params.orca.radius;
  return r + (full - r) * std::min(1.0, distance_to_goal / (kSettlingRadii * r));
}

namespace {

// The unit direction from `p` to `goal` (`to_goal` = goal - p, `dist` its length), or past
// the first obstacle in the way.
Vec2 heading(const Vec2& p, const Vec2& goal, const Vec2& to_goal, double dist,
             const std::vector<Disk>& obstacles, double clearance, double lookahead) {
  const double length_sq = to_goal.squaredNorm();
  const Vec2 straight = to_goal / dist;
  const Disk* first = nullptr;
  double first_t = 2;
  for (const Disk& o : obstacles) {
    const double reach = o.radius + clearance;
    if ((o.center - p).dot(to_goal) <= 0)
      continue;  // behind: moving to the goal moves away from it
    const double t = std::clamp((o.center - p).dot(to_goal) / length_sq, 0.0, 1.0);
    if ((p + t * to_goal - o.center).norm() >= reach) continue;
    if ((o.center - p).norm() - reach > lookahead) continue;  // far yet: the paper's straight line
    if ((goal - o.center).norm() < reach) continue;  // the goal hugs this obstacle: go straight
    if (t < first_t) first_t = t, first = &o;
  }
  if (!first) return straight;
  const Vec2 to_center = first->center - p;
  const double d = to_center.norm();
  const double reach = first->radius + clearance;
  const Vec2 u = to_center / d;
  // Inside the clearance ring: slide along the obstacle; outside: the tangent direction.
  const double beta = d > reach ? std::asin(reach / d) : std::numbers::pi / 2;
  auto turned = [&](double angle) {
    return Vec2(std::cos(angle) * u.x() - std::sin(angle) * u.y(),
                std::sin(angle) * u.x() + std::cos(angle) * u.y());
  };
  const Vec2 left = turned(beta), right = turned(-beta);
  return left.dot(straight) >= right.dot(straight) ? left : right;
}

}  // namespace

Vec2 preferred_velocity(const Vec2& position, const Vec2& goal, const std::vector<Disk>& obstacles,
                        const ControllerParams& params, double time_left) {
  const Vec2 to_goal = goal - position;
  const double dist = to_goal.norm();
  if (dist == 0) return Vec2::Zero();
  const double clearance = params.orca.radius;
  const bool steer = params.steer_around && !obstacles.empty();  // else nothing to steer past
  const Vec2 direction =
      steer ? heading(position, goal, to_goal, dist, obstacles, clearance,
                      2 * params.orca.max_speed * params.orca.obstacle_time_horizon)
            : Vec2(to_goal / dist);
  const double gain = std::max(params.gain_distance, params.orca.max_speed * time_left);
  return params.orca.max_speed * std::min(1.0, dist / gain) * direction;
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
        cost(i, j) = (positions[static_cast<std::size_t>(i)] - goals[static_cast<std::size_t>(j)])
                         .squaredNorm();
    cmd.assignment = warm ? solve_assignment(cost, *warm) : solve_assignment(cost);
  } else {
    cmd.assignment = *warm;
  }
  cmd.goal_of_robot = cmd.assignment.row_to_col;
  return cmd;
}

Vec2 nudge(const Vec2& preferred, std::size_t robot, int step, double max_speed) {
  Rng rng((static_cast<std::uint64_t>(robot) << 32) ^ static_cast<std::uint64_t>(step) ^ 0x5eedULL);
  const double angle = rng.uniform(0, 2 * std::numbers::pi);
  return preferred + 1e-4 * max_speed * Vec2(std::cos(angle), std::sin(angle));
}

bool obstructed(const Vec2& velocity, const Vec2& preferred, const Vec2& chosen,
                const OrcaParams& p) {
  const double wanted = preferred.norm();
  if (wanted <= 0.1 * p.max_speed) return false;  // arriving: slow is right
  // The projection lies in the lens, so its dot with `preferred` is at most |preferred| times
  // the lens's reach from the origin: most robots pass that test without the projection.
  const double reach = std::min(p.max_speed, velocity.norm() + p.max_accel * p.dt);
  if (chosen.dot(preferred) >= 0.5 * wanted * reach * (1 + 1e-12) + 1e-300) return false;
  const VelocityLens lens{Vec2::Zero(), p.max_speed, velocity, p.max_accel * p.dt};
  return chosen.dot(preferred) < 0.5 * lens.project(preferred).dot(preferred);
}

Vec2 keep_right(const Vec2& v) {
  const double c = std::cos(std::numbers::pi / 4), s = -std::sin(std::numbers::pi / 4);
  return Vec2(c * v.x() - s * v.y(), s * v.x() + c * v.y());
}

MovingDisk robot_step(std::size_t self, int step, const std::vector<MovingDisk>& robots,
                      const NeighborGrid& grid, const std::vector<Disk>& obstacles,
                      const Vec2& preferred, const ControllerParams& params, const StaleView* stale,
                      const std::vector<double>* avoidance) {
  thread_local std::vector<int> neighbors;
  grid.near(self, params.orca.neighbor_dist, params.orca.max_neighbors,
            contact_reach(params.orca) + (stale ? stale->largest : 0), &neighbors);
  MovingDisk next;
  const Vec2 want = nudge(preferred, self, step, params.orca.max_speed);
  thread_local OrcaProgram program;
  program.build(self, robots, neighbors, obstacles, params.orca,
                stale ? &stale->uncertainty : nullptr, avoidance);
  next.velocity = program.solve(want);
  if (obstructed(robots[self].velocity, want, next.velocity, params.orca))
    next.velocity = program.solve(keep_right(want));
  next.position = robots[self].position + next.velocity * params.orca.dt;
  return next;
}

bool StallMonitor::update(int step, double remaining, int stall_steps, double max_speed,
                          double dt) {
  const double window_gain = 0.25 * max_speed * dt * stall_steps;
  if (remaining < best_remaining * 0.95 || remaining < best_remaining - window_gain) {
    best_remaining = remaining;
    last_progress = step;
    return false;
  }
  if (step - last_progress >= stall_steps && step > breaking_until) {
    ++stalls;
    breaking_until = step + stall_steps / 2;
    last_progress = step;
    return true;
  }
  return false;
}

Vec2 break_symmetry(std::size_t robot, const Vec2& preferred, bool at_goal, int stalls) {
  if (at_goal) return preferred;
  Rng rng((static_cast<std::uint64_t>(stalls) << 32) ^ robot);
  const double angle = rng.uniform(-1, 1) * std::numbers::pi / 3;
  const double scale = rng.uniform(-0.5, 1.0);
  const double c = std::cos(angle), s = std::sin(angle);
  return scale * Vec2(c * preferred.x() - s * preferred.y(), s * preferred.x() + c * preferred.y());
}

}  // namespace swarmform
