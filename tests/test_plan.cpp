#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "swarmform/planner.hpp"

using namespace swarmform;

namespace {

std::string scenario_path(const std::string& name) {
  return std::string(SWARMFORM_SOURCE_DIR) + "/scenarios/" + name;
}

// Every constraint of the problem, checked on the plan's numbers alone.
void check_plan(const Scenario& s, const Plan& plan) {
  const double r = s.robots.radius;
  const double tol = 1e-7;
  ASSERT_EQ(static_cast<int>(plan.starts.size()), s.robots.count);
  std::set<int> seen;
  for (const auto& g : plan.groups) {
    ASSERT_EQ(g.robots.size(), g.goals.size());
    ASSERT_EQ(g.robots.size(), g.pattern_points.size());
    if (plan.method == Method::kGrouped) {
      EXPECT_EQ(g.pattern, g.id);
      EXPECT_EQ(g.robots.size(), s.patterns[static_cast<std::size_t>(g.pattern)].points.size());
    }
    EXPECT_TRUE(std::is_sorted(g.robots.begin(), g.robots.end()));
    for (int id : g.robots) EXPECT_TRUE(seen.insert(id).second) << "robot " << id << " twice";
    // goals = alpha * S + offset as a permutation of the pattern points.
    std::vector<char> used(g.pattern_points.size(), 0);
    double cost = 0;
    for (std::size_t i = 0; i < g.goals.size(); ++i) {
      const Vec2 s_point = (g.goals[i] - g.offset) / g.alpha;
      std::size_t best = 0;
      for (std::size_t j = 1; j < g.pattern_points.size(); ++j)
        if ((g.pattern_points[j] - s_point).norm() < (g.pattern_points[best] - s_point).norm())
          best = j;
      EXPECT_LT((g.pattern_points[best] - s_point).norm() * g.alpha, 1e-7);
      EXPECT_FALSE(used[best]);
      used[best] = 1;
      const Vec2& q = g.goals[i];
      cost += (q - plan.starts[static_cast<std::size_t>(g.robots[i])]).squaredNorm();
      EXPECT_GE(q.x(), s.workspace.min.x() + r - tol);
      EXPECT_LE(q.x(), s.workspace.max.x() - r + tol);
      EXPECT_GE(q.y(), s.workspace.min.y() + r - tol);
      EXPECT_LE(q.y(), s.workspace.max.y() - r + tol);
      for (const auto& o : s.obstacles) EXPECT_GE((q - o.center).norm(), r + o.radius - tol);
    }
    EXPECT_NEAR(cost, g.cost, 1e-7 * std::max(1.0, cost));
    EXPECT_TRUE(g.proven_optimal);
  }
  EXPECT_EQ(static_cast<int>(seen.size()), s.robots.count);
  // No two goals of any groups closer than 2r.
  EXPECT_GE(min_pairwise_distance(plan.goal_of_robot()), 2 * r - tol);
}

}  // namespace

TEST(Plan, ZzuSatisfiesEveryConstraintOverSeeds) {
  const Scenario s = load_scenario(scenario_path("zzu.yaml"));
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    SCOPED_TRACE(seed);
    check_plan(s, make_plan(s, seed, Method::kGrouped));
  }
}

TEST(Plan, ZzuWholeSatisfiesEveryConstraint) {
  const Scenario s = load_scenario(scenario_path("zzu.yaml"));
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    SCOPED_TRACE(seed);
    const Plan whole = make_plan(s, seed, Method::kWhole);
    ASSERT_EQ(whole.groups.size(), 1u);
    check_plan(s, whole);
    // The same starts, and the grouping method costs less than the rigid whole pattern.
    const Plan grouped = make_plan(s, seed, Method::kGrouped);
    EXPECT_EQ(grouped.starts, whole.starts);
    EXPECT_LT(grouped.total_cost(), whole.total_cost());
  }
}

TEST(Plan, Uncc600BothMethods) {
  const Scenario s = load_scenario(scenario_path("uncc600.yaml"));
  check_plan(s, make_plan(s, 1, Method::kGrouped));
  check_plan(s, make_plan(s, 1, Method::kWhole));
}

TEST(Plan, CollidingGroupsAreSeparated) {
  const Scenario s = load_scenario(scenario_path("tests/collide.yaml"));
  const Plan plan = make_plan(s, 1, Method::kGrouped);
  EXPECT_EQ(plan.layout, LayoutRule::kSeparated);
  check_plan(s, plan);
  const Box a = bounding_box(plan.groups[0].goals), b = bounding_box(plan.groups[1].goals);
  const double gap = std::max(
      {b.min.x() - a.max.x(), a.min.x() - b.max.x(), b.min.y() - a.max.y(), a.min.y() - b.max.y()});
  EXPECT_GE(gap, 4 * s.robots.radius - 1e-7);  // the default letter gap
}

TEST(Plan, DeterministicForSeed) {
  const Scenario s = load_scenario(scenario_path("zzu.yaml"));
  auto strip = [](nlohmann::json j) {
    j.erase("grouping_time_s");
    j.erase("pattern_time_s");
    return j;
  };
  EXPECT_EQ(strip(to_json(make_plan(s, 4, Method::kGrouped))),
            strip(to_json(make_plan(s, 4, Method::kGrouped))));
  EXPECT_NE(strip(to_json(make_plan(s, 4, Method::kGrouped))),
            strip(to_json(make_plan(s, 5, Method::kGrouped))));
}

TEST(Plan, WholeLayoutIsLeftToRightAtUnitHeight) {
  const Scenario s = load_scenario(scenario_path("zzu.yaml"));
  std::vector<int> which;
  const Points all = whole_layout(s.patterns, &which);
  ASSERT_EQ(all.size(), 32u);
  double prev_max = -1e9;
  for (int k = 0; k < 3; ++k) {
    Points part;
    for (std::size_t i = 0; i < all.size(); ++i)
      if (which[i] == k) part.push_back(all[i]);
    const Box b = bounding_box(part);
    EXPECT_NEAR(b.size().y(), 1.0, 1e-12);
    EXPECT_NEAR(b.min.y(), 0.0, 1e-12);
    EXPECT_GT(b.min.x(), prev_max);
    prev_max = b.max.x();
  }
}
