#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <tuple>

#include "swarmform/orca.hpp"
#include "swarmform/rng.hpp"

using namespace swarmform;

namespace {

// Brute force: the lens point nearest to v, by a fine polar grid over the smaller disk.
Vec2 brute_project(const VelocityLens& lens, const Vec2& v) {
  Vec2 best = lens.center_b;
  double best_d = std::numeric_limits<double>::infinity();
  const bool b_smaller = lens.radius_b <= lens.radius_a;
  const Vec2 c = b_smaller ? lens.center_b : lens.center_a;
  const double r = b_smaller ? lens.radius_b : lens.radius_a;
  for (int i = 0; i <= 400; ++i)
    for (int k = 0; k < 720; ++k) {
      const double a = 2 * M_PI * k / 720;
      const Vec2 p = c + r * (i / 400.0) * Vec2(std::cos(a), std::sin(a));
      if (!lens.contains(p, 1e-12)) continue;
      const double d = (p - v).norm();
      if (d < best_d) best_d = d, best = p;
    }
  return best;
}

OrcaParams params() {
  OrcaParams p;
  p.radius = 0.5;
  p.max_speed = 2;
  p.max_accel = 4;
  p.dt = 0.05;
  p.time_horizon = 1;
  p.obstacle_time_horizon = 1;
  return p;
}

}  // namespace

TEST(VelocityLens, ProjectionMatchesBruteForce) {
  Rng rng(31);
  for (int trial = 0; trial < 40; ++trial) {
    VelocityLens lens{Vec2::Zero(), 2.0, Vec2(rng.uniform(-2, 2), rng.uniform(-2, 2)),
                      rng.uniform(0.05, 3)};
    if (lens.center_b.norm() > 2)
      lens.center_b *= 1.9 / lens.center_b.norm();  // v inside the speed disk
    const Vec2 v(rng.uniform(-5, 5), rng.uniform(-5, 5));
    const Vec2 got = lens.project(v);
    EXPECT_TRUE(lens.contains(got, 1e-12));
    const Vec2 expect = brute_project(lens, v);
    EXPECT_LE((got - v).norm(), (expect - v).norm() + 1e-9) << trial;
    EXPECT_NEAR((got - v).norm(), (expect - v).norm(), 0.02) << trial;
  }
}

// contains() compares squares first; its answer must be the plain norm test's, bit for bit,
// most of all on the boundary, where the programs put their answers.
TEST(VelocityLens, ContainsIsThePlainNormTestOnAndNearTheBoundary) {
  Rng rng(7);
  int on_boundary = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const VelocityLens lens{
        Vec2(rng.uniform(-1, 1), rng.uniform(-1, 1)), std::exp(rng.uniform(-30, 5)),
        Vec2(rng.uniform(-1, 1), rng.uniform(-1, 1)), std::exp(rng.uniform(-30, 5))};
    const Vec2& c = trial % 2 ? lens.center_a : lens.center_b;
    const double r = trial % 2 ? lens.radius_a : lens.radius_b;
    const double angle = rng.uniform(0, 6.283185307179586);
    Vec2 v = c + r * Vec2(std::cos(angle), std::sin(angle));
    for (int k = static_cast<int>(rng.below(8)); k > 0; --k)  // a few ulps either way
      v.x() = std::nextafter(v.x(), rng.below(2) ? 1e300 : -1e300);
    const double tol = trial % 3 == 0 ? 0.0 : (trial % 3 == 1 ? 1e-12 : 1e-9);
    const bool plain = (v - lens.center_a).norm() <= lens.radius_a + tol &&
                       (v - lens.center_b).norm() <= lens.radius_b + tol;
    ASSERT_EQ(lens.contains(v, tol), plain) << trial;
    on_boundary += (v - c).norm() == r + tol;
  }
  EXPECT_GT(on_boundary, 100);  // the exact ties were tried, not only near misses
}

TEST(Orca, AloneTakesTheNearestAllowedVelocity) {
  const OrcaParams p = params();
  std::vector<MovingDisk> robots{{Vec2(0, 0), Vec2(1, 0)}};
  // Wants to reverse: only a*dt = 0.2 of change is allowed.
  const Vec2 v = orca_velocity(0, robots, {}, {}, Vec2(-2, 0), p);
  EXPECT_NEAR(v.x(), 0.8, 1e-12);
  EXPECT_NEAR(v.y(), 0, 1e-12);
  // Wants more than V_p: capped at the speed disk.
  robots[0].velocity = Vec2(1.95, 0);
  const Vec2 w = orca_velocity(0, robots, {}, {}, Vec2(5, 0), p);
  EXPECT_NEAR(w.norm(), 2, 1e-12);
}

TEST(Orca, LimitsHoldOnRandomCrowds) {
  const OrcaParams p = params();
  Rng rng(32);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<MovingDisk> robots;
    while (robots.size() < 12) {
      const Vec2 q(rng.uniform(0, 6), rng.uniform(0, 6));
      bool ok = true;
      for (const auto& r : robots) ok = ok && (r.position - q).norm() >= 1.0;
      if (!ok) continue;
      Vec2 v(rng.uniform(-2, 2), rng.uniform(-2, 2));
      if (v.norm() > 2) v *= 2 / v.norm();
      robots.push_back({q, v});
    }
    std::vector<Disk> obstacles{{Vec2(3, -2), 1.0}};
    std::vector<int> neighbors;
    for (int j = 1; j < 12; ++j) neighbors.push_back(j);
    const Vec2 pref(rng.uniform(-3, 3), rng.uniform(-3, 3));
    const Vec2 v = orca_velocity(0, robots, neighbors, obstacles, pref, p);
    EXPECT_LE(v.norm(), p.max_speed + 1e-12);
    EXPECT_LE((v - robots[0].velocity).norm(), p.max_accel * p.dt + 1e-12);
  }
}

TEST(Orca, TwoRobotsChoosingReciprocallyDoNotCollideWithinTheHorizon) {
  // ORCA's guarantee: if both pick velocities in their half-planes, they stay apart for the
  // time horizon. Checked on random pairs with room to manoeuvre (large acceleration limit).
  OrcaParams p = params();
  p.max_accel = 1000;
  Rng rng(33);
  int checked = 0;
  for (int trial = 0; trial < 500; ++trial) {
    std::vector<MovingDisk> robots{
        {Vec2(0, 0), Vec2(rng.uniform(-1.4, 1.4), rng.uniform(-1.4, 1.4))},
        {Vec2(rng.uniform(1.2, 4), rng.uniform(-2, 2)),
         Vec2(rng.uniform(-1.4, 1.4), rng.uniform(-1.4, 1.4))}};
    if ((robots[1].position - robots[0].position).norm() < 1.05) continue;
    const Vec2 va =
        orca_velocity(0, robots, {1}, {}, Vec2(rng.uniform(-2, 2), rng.uniform(-2, 2)), p);
    const Vec2 vb =
        orca_velocity(1, robots, {0}, {}, Vec2(rng.uniform(-2, 2), rng.uniform(-2, 2)), p);
    double least = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= 100; ++k) {
      const double t = p.time_horizon * k / 100;
      least =
          std::min(least, ((robots[1].position + vb * t) - (robots[0].position + va * t)).norm());
    }
    EXPECT_GE(least, 2 * p.radius - 1e-6) << trial;
    ++checked;
  }
  EXPECT_GT(checked, 300);
}

TEST(NeighborGrid, FindsTheNearestNearestFirst) {
  Rng rng(34);
  std::vector<MovingDisk> robots;
  for (int i = 0; i < 300; ++i)
    robots.push_back({Vec2(rng.uniform(0, 50), rng.uniform(0, 50)), Vec2::Zero()});
  const NeighborGrid grid(robots, 5.0);
  for (std::size_t self = 0; self < robots.size(); self += 17) {
    const auto got = grid.near(self, 8.0, 6);
    // Brute force: the 6 nearest within 8, nearest first, ties by index.
    std::vector<std::pair<double, int>> all;
    for (std::size_t j = 0; j < robots.size(); ++j) {
      if (j == self) continue;
      const double d = (robots[j].position - robots[self].position).squaredNorm();
      if (d <= 64) all.emplace_back(d, static_cast<int>(j));
    }
    std::sort(all.begin(), all.end());
    if (all.size() > 6) all.resize(6);
    std::vector<int> expect;
    for (const auto& a : all) expect.push_back(a.second);
    EXPECT_EQ(got, expect);
  }
}

TEST(NeighborGrid, MatchesBruteForceOnClustersSubsetsAndTies) {
  // A dense cluster, a sparse ring and a lattice (equal distances) together; grids over all
  // robots and over a subset (a robot agent's view, queried for robots outside it), with and
  // without a keep range beyond the count.
  Rng rng(35);
  std::vector<MovingDisk> robots;
  for (int i = 0; i < 200; ++i)
    robots.push_back({Vec2(rng.uniform(0, 12), rng.uniform(0, 12)), Vec2::Zero()});
  for (int i = 0; i < 100; ++i) {
    const double a = 2 * M_PI * i / 100;
    robots.push_back({Vec2(200 * std::cos(a), 200 * std::sin(a)), Vec2::Zero()});
  }
  for (int i = 0; i < 100; ++i)
    robots.push_back({Vec2(60 + 2.0 * (i % 10), 2.0 * (i / 10)), Vec2::Zero()});
  std::vector<int> subset;
  for (int i = 0; i < static_cast<int>(robots.size()); i += 3) subset.push_back(i);
  auto brute = [&](const std::vector<int>& pool, std::size_t self, double range, int count,
                   double keep) {
    std::vector<std::pair<double, int>> all;
    for (int j : pool) {
      if (static_cast<std::size_t>(j) == self) continue;
      const double d =
          (robots[static_cast<std::size_t>(j)].position - robots[self].position).squaredNorm();
      if (d <= std::max(range, keep) * std::max(range, keep)) all.emplace_back(d, j);
    }
    std::sort(all.begin(), all.end());
    std::vector<int> expect;
    for (std::size_t k = 0; k < all.size(); ++k)
      if (static_cast<int>(k) < count || all[k].first <= keep * keep)
        expect.push_back(all[k].second);
    return expect;  // nearest first, ties by index
  };
  std::vector<int> everyone(robots.size());
  for (std::size_t i = 0; i < robots.size(); ++i) everyone[i] = static_cast<int>(i);
  for (double cell : {0.7, 3.0, 15.0}) {
    const NeighborGrid all_grid(robots, cell), part_grid(robots, subset, cell);
    for (std::size_t self = 0; self < robots.size(); self += 7) {
      for (const auto& [range, count, keep] : std::vector<std::tuple<double, int, double>>{
               {8, 6, 0}, {15, 10, 4}, {9, 0, 9}, {30, 3, 2.5}}) {
        EXPECT_EQ(all_grid.near(self, range, count, keep),
                  brute(everyone, self, range, count, keep))
            << "cell " << cell << " robot " << self;
        EXPECT_EQ(part_grid.near(self, range, count, keep), brute(subset, self, range, count, keep))
            << "subset, cell " << cell << " robot " << self;
      }
    }
  }
}
