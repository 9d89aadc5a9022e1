// The controller's departures for dense shapes (docs/method.md 6.2, 6.3d): synchronized arrival
// and the settling radius, against values worked out by hand.
#include <gtest/gtest.h>

#include "swarmform/controller.hpp"
#include "swarmform/scenario.hpp"

using namespace swarmform;

namespace {

Scenario two_groups() {
  Scenario s;
  s.robots.radius = 0.25;
  s.robots.max_speed = 2;
  s.robots.max_accel = 4;
  s.controller.safety_margin = 0.2;
  s.controller.synchronized_arrival = true;
  return s;
}

}  // namespace

TEST(Controller, ArrivalTimesAreEachGroupsLongestDistanceAtFullSpeed) {
  Scenario s = two_groups();
  // Group 0: distances 3 and 4; group 1: distance 10.
  const std::vector<int> group_of = {0, 1, 0};
  const Points starts = {Vec2(0, 0), Vec2(0, 0), Vec2(1, 1)};
  const Points goals = {Vec2(3, 0), Vec2(6, 8), Vec2(1, 5)};
  const auto t = arrival_times(s, group_of, starts, goals);
  ASSERT_EQ(t.size(), 3u);
  const double ramp = 2.0 / (2 * 4.0);  // V_p / 2a
  EXPECT_DOUBLE_EQ(t[0], 4 / 2.0 + ramp);
  EXPECT_DOUBLE_EQ(t[2], 4 / 2.0 + ramp);
  EXPECT_DOUBLE_EQ(t[1], 10 / 2.0 + ramp);
  // Off unless asked for (the default).
  s.controller.synchronized_arrival = Scenario().controller.synchronized_arrival;
  EXPECT_TRUE(arrival_times(s, group_of, starts, goals).empty());
}

TEST(Controller, PacedRobotsMoveInProportionAndArriveTogether) {
  ControllerParams p;
  p.orca.max_speed = 2;
  p.gain_distance = 0.5;
  // 4 s left: a robot 6 away goes 1.5 (6 / 4), one 2 away 0.5; both arrive in 4 s.
  const Vec2 far = preferred_velocity(Vec2(0, 0), Vec2(6, 0), {}, p, 4);
  const Vec2 near = preferred_velocity(Vec2(0, 0), Vec2(0, 2), {}, p, 4);
  EXPECT_NEAR(far.x(), 1.5, 1e-12);
  EXPECT_NEAR(near.y(), 0.5, 1e-12);
  // Behind its time (20 away with 4 s left): full speed. No time left: the paper's law.
  EXPECT_NEAR(preferred_velocity(Vec2(0, 0), Vec2(20, 0), {}, p, 4).norm(), 2, 1e-12);
  EXPECT_NEAR(preferred_velocity(Vec2(0, 0), Vec2(0.25, 0), {}, p, -3).norm(), 1, 1e-12);
  EXPECT_NEAR(preferred_velocity(Vec2(0, 0), Vec2(0.25, 0), {}, p, 0).norm(), 1, 1e-12);
}

TEST(Controller, SettlingRadiusShrinksToTheTrueRadiusAtTheGoal) {
  const Scenario s = two_groups();
  const ControllerParams p = ControllerParams::from(s);
  // r = 0.25, margin 0.2: 0.25 at the goal, 0.3 from 2 r = 0.5 away on, linear between.
  EXPECT_DOUBLE_EQ(avoidance_radius(0, p), 0.25);
  EXPECT_NEAR(avoidance_radius(0.125, p), 0.25 + 0.05 / 4, 1e-15);
  EXPECT_DOUBLE_EQ(avoidance_radius(0.5, p), 0.3);
  EXPECT_DOUBLE_EQ(avoidance_radius(7, p), 0.3);
}
