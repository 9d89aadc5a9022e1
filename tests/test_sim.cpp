#include <gtest/gtest.h>

#include <cmath>

#include "swarmform/sim.hpp"
#include "swarmform/trials.hpp"

using namespace swarmform;

namespace {

Scenario scenario(const std::string& name) {
  return load_scenario(std::string(SWARMFORM_SOURCE_DIR) + "/scenarios/" + name);
}

// Every invariant of a run, recomputed from the trajectory by brute force.
void check_run(const Scenario& s, const SimResult& res) {
  const double r = s.robots.radius, dt = s.controller.dt, tol = 1e-9;
  ASSERT_EQ(static_cast<int>(res.trajectory.size()), res.steps + 1);
  double total = 0, least_gap = std::numeric_limits<double>::infinity();
  std::size_t contacts = 0;
  for (std::size_t k = 0; k < res.trajectory.size(); ++k) {
    const auto& now = res.trajectory[k];
    for (std::size_t i = 0; i < now.size(); ++i) {
      for (std::size_t j = i + 1; j < now.size(); ++j) {
        const double d = (now[i].position - now[j].position).norm();
        least_gap = std::min(least_gap, d);
        contacts += k > 0 && d < 2 * r;
      }
      for (const Disk& o : s.obstacles)
        ASSERT_GE((now[i].position - o.center).norm(), r + o.radius - tol)
            << "robot " << i << " in an obstacle, step " << k;
      ASSERT_LE(now[i].velocity.norm(), s.robots.max_speed + tol)
          << "speed, robot " << i << " step " << k;
      if (k == 0) continue;
      const auto& before = res.trajectory[k - 1][i];
      ASSERT_LE((now[i].velocity - before.velocity).norm(), s.robots.max_accel * dt + tol)
          << "acceleration, robot " << i << " step " << k;
      ASSERT_LT((now[i].position - (before.position + now[i].velocity * dt)).norm(), 1e-9)
          << "p(k) = p(k-1) + v(k) tau, robot " << i << " step " << k;
      total += (now[i].position - before.position).norm();
    }
  }
  EXPECT_GE(least_gap, 2 * r - tol) << "two robots overlapped";
  EXPECT_EQ(contacts, res.contacts);
  if (std::isfinite(least_gap)) {
    EXPECT_NEAR(least_gap, res.min_robot_distance, 1e-9);
  }
  EXPECT_NEAR(total, res.total_distance, 1e-9 * std::max(1.0, total));
  double by_robot = 0;
  for (double d : res.distance) by_robot += d;
  EXPECT_NEAR(by_robot, res.total_distance, 1e-9 * std::max(1.0, total));
  if (res.formed) {
    for (std::size_t i = 0; i < res.goal.size(); ++i)
      EXPECT_LE((res.trajectory.back()[i].position - res.goal[i]).norm(),
                s.controller.goal_tolerance + tol)
          << "robot " << i << " reported formed away from its goal";
  }
}

SimResult run(const Scenario& s, std::uint64_t seed, Method m, int threads = 0) {
  SimOptions o;
  o.threads = threads;
  return simulate(s, make_plan(s, seed, m), o);
}

}  // namespace

TEST(Sim, ZzuBothMethodsFormWithEveryInvariant) {
  const Scenario s = scenario("zzu.yaml");
  for (std::uint64_t seed : {1, 2, 3}) {
    for (Method m : {Method::kGrouped, Method::kWhole}) {
      SCOPED_TRACE(seed);
      const SimResult res = run(s, seed, m);
      EXPECT_TRUE(res.formed) << res.reason;
      check_run(s, res);
    }
  }
}

TEST(Sim, TwoRobotsHeadOn) {
  const Scenario s = scenario("tests/headon.yaml");
  const SimResult res = run(s, 1, Method::kGrouped);
  EXPECT_TRUE(res.formed) << res.reason;
  check_run(s, res);
  // Each swaps places: the goal is the other's start.
  EXPECT_LT((res.final_position[0] - Vec2(18, 5)).norm(), 0.06);
  EXPECT_LT((res.final_position[1] - Vec2(2, 5)).norm(), 0.06);
  EXPECT_LT(res.sim_time_s, 16.0);  // 16 units at 2 units/s is 8 s; the dodge costs a little
}

TEST(Sim, FourWayCrossing) {
  const Scenario s = scenario("tests/crossing4.yaml");
  const SimResult res = run(s, 1, Method::kGrouped);
  EXPECT_TRUE(res.formed) << res.reason;
  check_run(s, res);
}

TEST(Sim, GoalStraightBehindAnObstacle) {
  const Scenario s = scenario("tests/behind_obstacle.yaml");
  const SimResult res = run(s, 1, Method::kGrouped);
  EXPECT_TRUE(res.formed) << res.reason;
  check_run(s, res);
  EXPECT_LT(res.sim_time_s, 16.0);  // it goes round, and does not wait for a stall
}

TEST(Sim, AntipodalSwapOfOneHundredRobots) {
  const Scenario s = scenario("circle100.yaml");
  const SimResult res = run(s, 1, Method::kGrouped);
  EXPECT_TRUE(res.formed) << res.reason;
  check_run(s, res);
  for (std::size_t i = 0; i < 100; ++i)  // no re-assignment: robot i ends opposite its start
    EXPECT_LT((res.final_position[i] - (Vec2(86, 86) - res.trajectory[0][i].position)).norm(),
              0.06);
}

TEST(Sim, Rvo2CircleSettingsFormWithoutContact) {
  // RVO2's own Circle example and settings (no safety margin, dt 0.25, horizons 10, 10
  // neighbours): RVO2 and the plain ORCA let robots overlap in the crowd at the centre.
  const Scenario s = scenario("rvo2_circle250.yaml");
  const SimResult res = run(s, 1, Method::kGrouped);
  EXPECT_TRUE(res.formed) << res.reason;
  check_run(s, res);
  EXPECT_EQ(res.contacts, 0u);
}

// The straight-line bounds of a plan: the longest start-to-goal distance over V_p (the ideal
// makespan) and the sum of the distances (the ideal total distance).
struct Straight {
  double makespan = 0, distance = 0;
};
Straight straight(const Scenario& s, const Plan& plan) {
  Straight b;
  const Points goals = plan.goal_of_robot();
  for (std::size_t i = 0; i < goals.size(); ++i) {
    const double d = (goals[i] - plan.starts[i]).norm();
    b.makespan = std::max(b.makespan, d / s.robots.max_speed);
    b.distance += d;
  }
  return b;
}

TEST(Sim, Uncc600FormsWithinItsTargets) {
  // The paper's 600-robot benchmark: filled letters with goals exactly one avoidance diameter
  // apart, which jammed until robots settled with their true radius and groups were paced to
  // arrive together (docs/method.md 6.2, 6.3d).
  const Scenario s = scenario("uncc600.yaml");
  const Plan plan = make_plan(s, 1, Method::kGrouped);
  const SimResult res = simulate(s, plan);
  EXPECT_TRUE(res.formed) << res.reason;
  check_run(s, res);
  EXPECT_EQ(res.contacts, 0u);
  const Straight b = straight(s, plan);
  EXPECT_NEAR(b.makespan, 8.0, 0.05);
  EXPECT_NEAR(b.distance, 2288, 1);
  EXPECT_LE(res.sim_time_s, 1.5 * b.makespan);
  EXPECT_LE(res.total_distance, 1.2 * b.distance);
}

TEST(Sim, DenseSquareAndDiscForm) {
  // Our own dense benchmark (scenarios/dense_*.yaml): a filled square of 400 and a filled disc
  // of 293 goals 2r (1 + margin) apart, placed fixed beyond a block of starts packed 0.6 apart.
  // The target is a makespan of at most 2 x the straight-line bound: the disc meets it
  // (1.85 x); the square misses it (2.08 x, docs/results.md), so its bound here only guards
  // against a regression.
  for (const auto& [name, ratio] :
       {std::pair{"dense_disc.yaml", 2.0}, {"dense_square.yaml", 2.2}}) {
    SCOPED_TRACE(name);
    const Scenario s = scenario(name);
    const Plan plan = make_plan(s, 1, Method::kGrouped);
    const SimResult res = simulate(s, plan);
    EXPECT_TRUE(res.formed) << res.reason;
    check_run(s, res);
    EXPECT_EQ(res.contacts, 0u);
    EXPECT_LE(res.sim_time_s, 2 * straight(s, plan).makespan);
  }
}

TEST(Sim, StepLimitIsReportedNotFormed) {
  const Scenario s = scenario("tests/stuck.yaml");
  const SimResult res = run(s, 1, Method::kGrouped);
  EXPECT_FALSE(res.formed);
  EXPECT_NE(res.reason.find("step limit 10 reached"), std::string::npos) << res.reason;
  EXPECT_EQ(res.steps, 10);
}

// A run in which robots touched is a failure that says where, unless the scenario allows it.
// The controller never lets robots touch, so the bookkeeping is fed touching states by hand.
TEST(Sim, AContactIsAFailureNamingTheStepAndTheDistance) {
  Scenario s = scenario("tests/crossing4.yaml");  // radius 0.5
  const Plan plan = make_plan(s, 1, Method::kGrouped);
  SimResult res;
  begin_run(res, s, plan, TrajectoryOptions{});
  std::vector<MovingDisk> before(4), after(4);
  for (std::size_t i = 0; i < 4; ++i) before[i].position = after[i].position = plan.starts[i];
  const Points goals = plan.goal_of_robot();
  record_step(res, s, before, after, goals, 1);
  EXPECT_EQ(contact_failure(s, res), "");
  after[1].position = after[0].position + Vec2(0.3, 0.4);  // 0.5 apart, 2r = 1
  record_step(res, s, before, after, goals, 2);
  after[1].position = after[0].position + Vec2(-1.2, 0);  // apart again
  record_step(res, s, after, after, goals, 3);
  EXPECT_EQ(res.contacts, 1u);
  EXPECT_EQ(contact_failure(s, res),
            "2 robots came within 0.5 of each other at step 2 (2r = 1; 1 contacts in all)");
  after[2].position = after[0].position + Vec2(0, 0.9);
  after[3].position = after[0].position + Vec2(0.9, 0);
  record_step(res, s, after, after, goals, 4);
  EXPECT_EQ(res.first_contact_step, 2);
  s.controller.allow_contacts = true;
  EXPECT_EQ(contact_failure(s, res), "");
  // Three pairs at once.
  SimResult three;
  begin_run(three, s, plan, TrajectoryOptions{});
  record_step(three, s, before, after, goals, 1);
  s.controller.allow_contacts = false;
  EXPECT_EQ(contact_failure(s, three),
            "2 pairs of robots came closer than 2r = 1 at step 1 (the closest within 0.9; 2 "
            "contacts in all)");
}

TEST(Sim, DeterministicAcrossRunsAndThreadCounts) {
  const Scenario s = scenario("zzu.yaml");
  const SimResult a = run(s, 7, Method::kGrouped, 1), b = run(s, 7, Method::kGrouped, 2),
                  c = run(s, 7, Method::kGrouped, 1);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t k = 0; k < a.trajectory.size(); ++k)
    for (std::size_t i = 0; i < a.trajectory[k].size(); ++i) {
      ASSERT_EQ(a.trajectory[k][i].position, b.trajectory[k][i].position);
      ASSERT_EQ(a.trajectory[k][i].position, c.trajectory[k][i].position);
    }
}

TEST(Sim, FiftyZzuTrialsPerMethodFormWithoutViolations) {
  const Scenario s = scenario("zzu.yaml");
  const auto records = run_trials(s, 1, 50, {Method::kGrouped, Method::kWhole}, 2);
  double grouped = 0, whole = 0;
  for (const auto& t : records) {
    EXPECT_TRUE(t.formed) << "seed " << t.seed << " " << to_string(t.method) << ": " << t.reason;
    EXPECT_EQ(t.violations, 0) << "seed " << t.seed << " " << to_string(t.method);
    (t.method == Method::kGrouped ? grouped : whole) += t.total_distance;
  }
  EXPECT_LT(grouped, 0.6 * whole);  // the paper's headline: grouping shortens the paths
}

TEST(Sim, TrajectoryKeepsEveryKthStepAndTheLast) {
  const Scenario s = scenario("zzu.yaml");
  const Plan plan = make_plan(s, 1, Method::kGrouped);
  const SimResult full = simulate(s, plan);
  SimOptions o;
  o.trajectory.every = 7;  // the test needs a last step off the grid
  while (full.steps % o.trajectory.every == 0) ++o.trajectory.every;
  const SimResult thin = simulate(s, plan, o);
  std::vector<int> want;
  for (int k = 0; k <= full.steps; k += o.trajectory.every) want.push_back(k);
  want.push_back(full.steps);
  EXPECT_EQ(thin.trajectory_steps, want);
  EXPECT_EQ(thin.trajectory_every, o.trajectory.every);
  for (std::size_t f = 0; f < want.size(); ++f)
    for (std::size_t i = 0; i < plan.starts.size(); ++i)
      ASSERT_EQ(thin.trajectory[f][i].position,
                full.trajectory[static_cast<std::size_t>(want[f])][i].position);
  // What is kept changes no figure of the run.
  EXPECT_EQ(thin.steps, full.steps);
  EXPECT_EQ(thin.total_distance, full.total_distance);
  EXPECT_EQ(thin.min_robot_distance, full.min_robot_distance);
  EXPECT_EQ(thin.max_accel, full.max_accel);
}

TEST(Sim, AutomaticTrajectoryStaysWithinItsBudget) {
  const Scenario s = scenario("zzu.yaml");
  const Plan plan = make_plan(s, 1, Method::kGrouped);
  const SimResult full = simulate(s, plan);
  const std::size_t n = plan.starts.size();
  for (std::size_t frames : {4, 10, 33, 1000}) {
    SCOPED_TRACE(testing::Message() << "a budget of " << frames << " frames");
    SimOptions o;
    o.trajectory.auto_states = frames * n;
    const SimResult r = simulate(s, plan, o);
    const int every = r.trajectory_every;
    EXPECT_EQ(every & (every - 1), 0) << every << " is not a power of two";
    // Within the budget (one more for the last step), and at least half of it used.
    EXPECT_LE(r.trajectory.size(), frames + 1);
    if (static_cast<std::size_t>(full.steps + 1) > frames) {
      EXPECT_GE(2 * r.trajectory.size(), frames);
    } else {
      EXPECT_EQ(every, 1);
    }
    for (std::size_t f = 0; f < r.trajectory.size(); ++f) {
      const int k = r.trajectory_steps[f];
      EXPECT_TRUE(k % every == 0 || (f + 1 == r.trajectory.size() && k == full.steps)) << k;
      if (f > 0) {
        EXPECT_GT(k, r.trajectory_steps[f - 1]);
      }
      for (std::size_t i = 0; i < n; ++i)
        ASSERT_EQ(r.trajectory[f][i].position,
                  full.trajectory[static_cast<std::size_t>(k)][i].position);
    }
    EXPECT_EQ(r.trajectory_steps.back(), full.steps);
  }
}
