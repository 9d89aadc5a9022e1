// No contact under any valid controller settings: small crowded scenes with random radius,
// speed, acceleration, time step, horizons, neighbour distance and count and safety margin,
// stepped by the controller (robot_step, as sim and the agents do). Checked over the whole of
// every step (the closest approach of two straight moves), not only at its end.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "swarmform/controller.hpp"
#include "swarmform/rng.hpp"
#include "swarmform/scenario.hpp"
#include "swarmform/step.hpp"

using namespace swarmform;

namespace {

struct Scene {
  ControllerParams params;
  std::vector<MovingDisk> robots;
  Points goals;
  std::vector<Disk> obstacles;
};

// The least distance between a + t u and b + t w for t in [0, 1].
double closest_approach(const Vec2& a, const Vec2& u, const Vec2& b, const Vec2& w) {
  const Vec2 d = b - a, rel = w - u;
  const double rr = rel.squaredNorm();
  const double t = rr > 0 ? std::clamp(-d.dot(rel) / rr, 0.0, 1.0) : 0.0;
  return (d + t * rel).norm();
}

Scene random_scene(Rng& rng) {
  Scene s;
  auto& c = s.params;
  const double r = rng.uniform(0.2, 1.5);
  c.robot_radius = r;
  c.orca.contact_radius = r;
  c.orca.radius = r * (1 + (rng.uniform01() < 0.3 ? 0.0 : rng.uniform(0, 0.5)));
  c.orca.max_speed = rng.uniform(0.3, 3);
  c.orca.max_accel = std::exp(rng.uniform(std::log(0.2), std::log(1000.0)));
  c.orca.dt = rng.uniform(0.02, 0.5);
  c.orca.time_horizon = rng.uniform(0.05, 10);
  c.orca.obstacle_time_horizon = rng.uniform(0.05, 10);
  c.orca.neighbor_dist = r * rng.uniform(0.5, 20);  // at times shorter than a braking reach
  c.orca.max_neighbors = 1 + static_cast<int>(rng.below(20));
  const double v = c.orca.max_speed;
  c.gain_distance = std::max(v * c.orca.dt, v * v / c.orca.max_accel);
  c.goal_tolerance = 0.05 * r;
  // A jittered 4 x 4 grid, robots almost touching, each going to a random other robot's start
  // mirrored: every path crosses the crowd.
  const double spacing = 2 * r * rng.uniform(1.01, 1.6);
  for (int i = 0; i < 16; ++i) {
    const Vec2 p(spacing * (i % 4) + rng.uniform(-0.004, 0.004) * r,
                 spacing * (i / 4) + rng.uniform(-0.004, 0.004) * r);
    s.robots.push_back({p, Vec2::Zero()});
  }
  std::vector<int> order(16);
  for (int i = 0; i < 16; ++i) order[static_cast<std::size_t>(i)] = i;
  for (std::size_t i = 15; i > 0; --i) std::swap(order[i], order[rng.below(i + 1)]);
  const double mid = 1.5 * spacing;
  for (int k : order) {
    const Vec2 p = s.robots[static_cast<std::size_t>(k)].position;
    s.goals.push_back(Vec2(2 * mid - p.x(), 2 * mid - p.y()));
  }
  // Sometimes an obstacle beside the crowd, which the mirrored paths pass.
  if (rng.uniform01() < 0.5)
    s.obstacles.push_back({Vec2(-spacing * rng.uniform(1.2, 2), mid), rng.uniform(0.2, 2) * r});
  return s;
}

}  // namespace

TEST(NoContact, RandomValidSettingsNeverTouch) {
  Rng rng(1201);
  int scenes = 0, moved = 0;
  for (; scenes < 200; ++scenes) {
    Scene s = random_scene(rng);
    const auto& p = s.params;
    const double r = p.robot_radius;
    const std::size_t n = s.robots.size();
    double travelled = 0;
    for (int step = 1; step <= 150; ++step) {
      const NeighborGrid grid(s.robots, std::max(p.orca.neighbor_dist, 2 * r));
      std::vector<MovingDisk> next(n);
      for (std::size_t i = 0; i < n; ++i) {
        Vec2 pref = preferred_velocity(s.robots[i].position, s.goals[i], s.obstacles, p);
        if (rng.uniform01() < 0.2)  // now and then a wild wish, as stall breaking makes
          pref = p.orca.max_speed * Vec2(rng.uniform(-1, 1), rng.uniform(-1, 1));
        next[i] = robot_step(i, step, s.robots, grid, s.obstacles, pref, p);
        ASSERT_LE(next[i].velocity.norm(), p.orca.max_speed * (1 + 1e-12));
        ASSERT_LE((next[i].velocity - s.robots[i].velocity).norm(),
                  p.orca.max_accel * p.orca.dt * (1 + 1e-12));
      }
      for (std::size_t i = 0; i < n; ++i) {
        const Vec2 move = next[i].position - s.robots[i].position;
        travelled += move.norm();
        for (std::size_t j = i + 1; j < n; ++j) {
          const double d = closest_approach(s.robots[i].position, move, s.robots[j].position,
                                            next[j].position - s.robots[j].position);
          ASSERT_GE(d, 2 * r) << "scene " << scenes << " step " << step << ": robots " << i
                              << " and " << j << " came within " << d << " (2r = " << 2 * r
                              << "), V_p " << p.orca.max_speed << " a " << p.orca.max_accel
                              << " dt " << p.orca.dt << " neighbours " << p.orca.max_neighbors
                              << " within " << p.orca.neighbor_dist;
        }
        for (const Disk& o : s.obstacles) {
          const double d = closest_approach(s.robots[i].position, move, o.center, Vec2::Zero());
          ASSERT_GE(d, r + o.radius) << "scene " << scenes << " step " << step << ": robot " << i
                                     << " entered the obstacle";
        }
      }
      s.robots.swap(next);
    }
    moved += travelled > 16 * r;  // the scene is not frozen: the check means something
  }
  EXPECT_EQ(scenes, 200);
  EXPECT_GT(moved, 180);
}

// A realtime run: four "processes" of four robots each step when they like (one may run up to
// five steps ahead of the slowest) on what they have heard of the others: each other robot's
// state after a random one of its last four steps, at times one from the future of the
// stepping robot. The robots of one process step together on the same states. Checked on
// the step-indexed trajectory, over the whole of every step.
TEST(NoContact, RobotsSteppingOnStaleOrEarlyStatesNeverTouch) {
  Rng rng(1515);
  int moved = 0, braked = 0;
  const int scenes = 120, steps = 150;
  for (int scene = 0; scene < scenes; ++scene) {
    Scene s = random_scene(rng);
    const auto& p = s.params;
    const double r = p.robot_radius;
    const std::size_t n = s.robots.size();
    Scenario scenario;
    scenario.obstacles = s.obstacles;
    std::vector<std::vector<MovingDisk>> hist(n, std::vector<MovingDisk>{});
    for (std::size_t i = 0; i < n; ++i) hist[i].push_back(s.robots[i]);
    std::vector<int> done(4, 0);  // steps each process has taken
    std::vector<int> known(n);
    for (std::size_t i = 0; i < n; ++i) known[i] = static_cast<int>(i);
    while (*std::min_element(done.begin(), done.end()) < steps) {
      const int slowest = *std::min_element(done.begin(), done.end());
      const auto a = static_cast<std::size_t>(rng.below(4));
      if (done[a] >= steps || done[a] >= slowest + 5) continue;
      const int k = done[a] + 1;
      std::vector<MovingDisk> before(n);
      std::vector<int> at(n);
      Points before_goals(n), goals;
      std::vector<int> ids;
      for (std::size_t i = 0; i < n; ++i) {
        const int latest = static_cast<int>(hist[i].size()) - 1;
        at[i] = i / 4 == a ? k - 1 : std::max(0, latest - static_cast<int>(rng.below(4)));
        before[i] = hist[i][static_cast<std::size_t>(at[i])];
        before_goals[i] = s.goals[i];
        if (i / 4 == a) {
          ids.push_back(static_cast<int>(i));
          goals.push_back(rng.uniform01() < 0.2 ? Vec2(before[i].position +
                                                       Vec2(rng.uniform(-5, 5), rng.uniform(-5, 5)))
                                                : s.goals[i]);
        }
      }
      const RobotStepInput in{before, before_goals, known, StepMode{}, &at};
      const auto after = step_robots(ids, goals, k, in, scenario, p);
      for (std::size_t j = 0; j < ids.size(); ++j) {
        const auto i = static_cast<std::size_t>(ids[j]);
        ASSERT_LE(after[j].velocity.norm(), p.orca.max_speed * (1 + 1e-12));
        ASSERT_LE((after[j].velocity - before[i].velocity).norm(),
                  p.orca.max_accel * p.orca.dt * (1 + 1e-12));
        braked += after[j].velocity.norm() < before[i].velocity.norm() - 1e-12;
        hist[i].push_back(after[j]);
      }
      done[a] = k;
    }
    double travelled = 0;
    for (std::size_t k = 1; k <= static_cast<std::size_t>(steps); ++k)
      for (std::size_t i = 0; i < n; ++i) {
        const Vec2 move = hist[i][k].position - hist[i][k - 1].position;
        travelled += move.norm();
        for (std::size_t j = i + 1; j < n; ++j) {
          const double d = closest_approach(hist[i][k - 1].position, move, hist[j][k - 1].position,
                                            hist[j][k].position - hist[j][k - 1].position);
          ASSERT_GE(d, 2 * r) << "scene " << scene << " step " << k << ": robots " << i << " and "
                              << j << " came within " << d << " (2r = " << 2 * r << ")";
        }
        for (const Disk& o : s.obstacles)
          ASSERT_GE(closest_approach(hist[i][k - 1].position, move, o.center, Vec2::Zero()),
                    r + o.radius)
              << "scene " << scene << " step " << k << ": robot " << i << " entered the obstacle";
      }
    moved += travelled > 16 * r;
  }
  EXPECT_GT(moved, scenes * 8 / 10);
  EXPECT_GT(braked, 0);
}

TEST(NoContact, TheBrakingReachCoversWhatTwoRobotsCanCloseInAStep) {
  // contact_reach: 2r plus both robots' reach at full speed (one step, then braking). Brute
  // force the braking of a robot at full speed step by step.
  OrcaParams p;
  p.radius = p.contact_radius = 0.5;
  for (double accel : {0.3, 4.0, 1000.0}) {
    p.max_accel = accel;
    double speed = p.max_speed, covered = speed * p.dt;
    while (speed > 0) {
      speed = std::max(0.0, speed - accel * p.dt);
      covered += speed * p.dt;
    }
    EXPECT_NEAR(contact_reach(p), 2 * 0.5 + 2 * covered, 1e-9) << accel;
  }
}
