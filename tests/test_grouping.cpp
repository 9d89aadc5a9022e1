#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "swarmform/assignment.hpp"
#include "swarmform/grouping.hpp"
#include "swarmform/rng.hpp"

using namespace swarmform;

namespace {

Points random_points(Rng& rng, int n, double size = 10) {
  Points p;
  for (int i = 0; i < n; ++i) p.emplace_back(rng.uniform(0, size), rng.uniform(0, size));
  return p;
}

double transport_cost(const Points& p, const Points& c, const std::vector<int>& group) {
  double sum = 0;
  for (std::size_t i = 0; i < p.size(); ++i) sum += (p[i] - c[group[i]]).squaredNorm();
  return sum;
}

// Every labelling with the right sizes.
double brute_force_transport(const Points& p, const Points& c, const std::vector<int>& sizes) {
  double best = std::numeric_limits<double>::infinity();
  std::vector<int> group(p.size()), load(sizes.size(), 0);
  std::function<void(std::size_t)> rec = [&](std::size_t i) {
    if (i == p.size()) {
      best = std::min(best, transport_cost(p, c, group));
      return;
    }
    for (std::size_t g = 0; g < sizes.size(); ++g) {
      if (load[g] == sizes[g]) continue;
      ++load[g];
      group[i] = static_cast<int>(g);
      rec(i + 1);
      --load[g];
    }
  };
  rec(0);
  return best;
}

std::vector<int> random_sizes(Rng& rng, int n, int k) {
  std::vector<int> sizes(k, 1);
  for (int i = k; i < n; ++i) ++sizes[rng.below(k)];
  return sizes;
}

void expect_sizes(const std::vector<int>& group, const std::vector<int>& sizes) {
  std::vector<int> load(sizes.size(), 0);
  for (int g : group) {
    ASSERT_GE(g, 0);
    ASSERT_LT(g, static_cast<int>(sizes.size()));
    ++load[g];
  }
  EXPECT_EQ(load, sizes);
}

// A case small enough for brute force: 2 to 8 points in 1 to 4 groups.
struct SmallCase {
  int n, k;
  Points p, c;
  std::vector<int> sizes;
};
SmallCase small_case(Rng& rng) {
  const int n = 2 + static_cast<int>(rng.below(7));
  const int k = 1 + static_cast<int>(rng.below(std::min(n, 4)));
  Points p = random_points(rng, n);
  Points c = random_points(rng, k);
  return {n, k, std::move(p), std::move(c), random_sizes(rng, n, k)};
}

// The transportation problem as an assignment problem, each centroid repeated once per place
// of its group: an independent exact solver.
double replicated_assignment_cost(const Points& p, const Points& c, const std::vector<int>& sizes) {
  const auto n = static_cast<Eigen::Index>(p.size());
  CostMatrix cost(n, n);
  Eigen::Index col = 0;
  for (std::size_t g = 0; g < c.size(); ++g)
    for (int s = 0; s < sizes[g]; ++s, ++col)
      for (Eigen::Index i = 0; i < n; ++i)
        cost(i, col) = (p[static_cast<std::size_t>(i)] - c[g]).squaredNorm();
  return solve_assignment(cost).cost;
}

// A cold solve, then a warm one from its grouping and prices once the centroids have moved (as
// in K-means): each must cost what the replicated assignment costs.
void expect_exact_cold_then_warm(const Points& p, Points c, const std::vector<int>& sizes, Rng& rng,
                                 int trial) {
  std::vector<double> prices;
  const auto cold = transport_assign(p, c, sizes, &prices);
  expect_sizes(cold, sizes);
  const double expected_cold = replicated_assignment_cost(p, c, sizes);
  EXPECT_NEAR(transport_cost(p, c, cold), expected_cold, 1e-9 * expected_cold) << trial;
  for (auto& x : c) x += Vec2(rng.uniform(-5, 5), rng.uniform(-5, 5));  // centroids move
  const auto warm = transport_assign(p, c, sizes, &prices, &cold);
  expect_sizes(warm, sizes);
  const double expected_warm = replicated_assignment_cost(p, c, sizes);
  EXPECT_NEAR(transport_cost(p, c, warm), expected_warm, 1e-9 * expected_warm) << trial;
}

}  // namespace

TEST(Transport, EqualsBruteForceOnSmallCases) {
  Rng rng(21);
  for (int trial = 0; trial < 300; ++trial) {
    const auto [n, k, p, c, sizes] = small_case(rng);
    const auto group = transport_assign(p, c, sizes);
    expect_sizes(group, sizes);
    EXPECT_NEAR(transport_cost(p, c, group), brute_force_transport(p, c, sizes), 1e-9) << trial;
  }
}

TEST(Transport, EqualsAssignmentOnReplicatedCentroids) {
  // The transportation problem is an assignment problem once each centroid is repeated as many
  // times as its group has places: an independent exact check at sizes brute force cannot reach.
  Rng rng(22);
  for (int trial = 0; trial < 12; ++trial) {
    const int n = 50 + static_cast<int>(rng.below(250));
    const int k = 2 + static_cast<int>(rng.below(6));
    const Points p = random_points(rng, n, 45);
    const Points c = random_points(rng, k, 45);
    const auto sizes = random_sizes(rng, n, k);
    const double expected = replicated_assignment_cost(p, c, sizes);
    const auto group = transport_assign(p, c, sizes);
    expect_sizes(group, sizes);
    EXPECT_NEAR(transport_cost(p, c, group), expected, 1e-9 * expected);
  }
}

TEST(Transport, SeededPricesGiveTheSameOptimum) {
  // Any starting prices are valid (no residual edge exists yet): the optimum must not change.
  Rng rng(26);
  for (int trial = 0; trial < 100; ++trial) {
    const auto [n, k, p, c, sizes] = small_case(rng);
    std::vector<double> prices(k);
    for (auto& x : prices) x = rng.uniform(-50, 50);
    const auto group = transport_assign(p, c, sizes, &prices);
    expect_sizes(group, sizes);
    EXPECT_NEAR(transport_cost(p, c, group), brute_force_transport(p, c, sizes), 1e-9) << trial;
    // The returned prices certify the result: each point sits in a cheapest group under them.
    for (int i = 0; i < n; ++i)
      for (int h = 0; h < k; ++h)
        EXPECT_LE((p[i] - c[group[i]]).squaredNorm() + prices[group[i]],
                  (p[i] - c[h]).squaredNorm() + prices[h] + 1e-9);
  }
}

TEST(Transport, WarmStartGivesTheSameOptimum) {
  // Any feasible grouping under any prices: the robots kept must not stop the optimum.
  Rng rng(27);
  for (int trial = 0; trial < 200; ++trial) {
    const auto [n, k, p, c, sizes] = small_case(rng);
    std::vector<int> warm;
    for (int g = 0; g < k; ++g) warm.insert(warm.end(), sizes[g], g);
    for (int i = n - 1; i > 0; --i) std::swap(warm[i], warm[rng.below(i + 1)]);
    std::vector<double> prices(k);
    for (auto& x : prices) x = trial % 2 ? rng.uniform(-50, 50) : 0;
    const auto group = transport_assign(p, c, sizes, &prices, &warm);
    expect_sizes(group, sizes);
    EXPECT_NEAR(transport_cost(p, c, group), brute_force_transport(p, c, sizes), 1e-9) << trial;
  }
}

TEST(Transport, WarmStartsAgreeWithTheAssignmentOnReplicatedCentroids) {
  // Sizes brute force cannot reach: a warm solve from a K-means-like previous grouping and its
  // prices (the centroids then move) costs what the assignment problem with each centroid
  // repeated once per place costs, an independent exact solver.
  Rng rng(28);
  for (int trial = 0; trial < 6; ++trial) {
    const int n = 300 + static_cast<int>(rng.below(300)), k = 3 + static_cast<int>(rng.below(10));
    const Points p = random_points(rng, n, 100);
    Points c = random_points(rng, k, 100);
    expect_exact_cold_then_warm(p, c, random_sizes(rng, n, k), rng, trial);
  }
}

TEST(Transport, LargeGroupsStayExactColdAndWarm) {
  // 400 robots a group or more: the transport keeps each pair's 8 cheapest moves and a floor
  // (grouping.cpp). Cold, warm, and on a grid where many moves cost the same, it must cost what
  // the replicated assignment costs.
  Rng rng(29);
  for (int trial = 0; trial < 4; ++trial) {
    const int k = 2, n = 400 * k + static_cast<int>(rng.below(60));
    Points p = random_points(rng, n, 100);
    if (trial >= 2)  // integer points and centroids: ties everywhere
      for (auto& x : p) x = Vec2(std::round(x.x() / 10), std::round(x.y() / 10));
    Points c = random_points(rng, k, trial >= 2 ? 10 : 100);
    if (trial >= 2)
      for (auto& x : c) x = Vec2(std::round(x.x()), std::round(x.y()));
    std::vector<int> sizes(k, n / k);
    sizes[0] += n % k;
    expect_exact_cold_then_warm(p, c, sizes, rng, trial);
  }
}

TEST(Transport, LargeGroupsAreCertifiedByTheirPrices) {
  // More and larger groups than an assignment check can afford, with robots churning between
  // them (centroids that move far between a cold and a warm solve): the prices returned must
  // certify the grouping, each robot in a cheapest group under them, which makes it optimal.
  Rng rng(30);
  for (int trial = 0; trial < 10; ++trial) {
    const int k = 2 + trial % 5, n = 400 * k + static_cast<int>(rng.below(100));
    Points p = random_points(rng, n, 100);
    Points c = random_points(rng, k, 100);
    if (trial % 2) {  // integer points and centroids: ties everywhere
      for (auto& x : p) x = Vec2(std::round(x.x() / 10), std::round(x.y() / 10));
      for (auto& x : c) x = Vec2(std::round(x.x() / 10), std::round(x.y() / 10));
    }
    const auto sizes = random_sizes(rng, n, k);
    std::vector<double> prices;
    auto group = transport_assign(p, c, sizes, &prices);
    for (int round = 0; round < 3; ++round) {
      expect_sizes(group, sizes);
      for (int i = 0; i < n; ++i)
        for (int h = 0; h < k; ++h)
          ASSERT_LE((p[i] - c[group[i]]).squaredNorm() + prices[group[i]],
                    (p[i] - c[h]).squaredNorm() + prices[h] + 1e-7)
              << "trial " << trial << " round " << round << " robot " << i;
      for (auto& x : c) x += Vec2(rng.uniform(-30, 30), rng.uniform(-30, 30));
      if (trial % 2)
        for (auto& x : c) x = Vec2(std::round(x.x()), std::round(x.y()));
      const auto previous = group;
      group = transport_assign(p, c, sizes, &prices, &previous);
    }
  }
}

TEST(Transport, RejectsSizesThatDoNotAddUp) {
  EXPECT_THROW(transport_assign({{0, 0}, {1, 1}}, {{0, 0}}, {1}), std::invalid_argument);
}

TEST(Grouping, IsAFixedPointWithConsistentCentroids) {
  Rng rng(23);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 20 + static_cast<int>(rng.below(200));
    const int k = 1 + static_cast<int>(rng.below(6));
    const Points p = random_points(rng, n, 45);
    const auto sizes = random_sizes(rng, n, k);
    const Grouping g = group_robots(p, sizes, {static_cast<std::uint64_t>(trial), 4, 200});
    expect_sizes(g.group_of, sizes);
    // Centroids are the means of their groups, and the objective is their squared error (2).
    Points mean(k, Vec2::Zero());
    for (int i = 0; i < n; ++i) mean[g.group_of[i]] += p[i] / sizes[g.group_of[i]];
    double objective = 0;
    for (int i = 0; i < n; ++i) objective += (p[i] - mean[g.group_of[i]]).squaredNorm();
    for (int j = 0; j < k; ++j) EXPECT_LT((mean[j] - g.centroids[j]).norm(), 1e-9);
    EXPECT_NEAR(objective, g.objective, 1e-9 * objective);
    // Fixed point: the exact assignment step against these centroids cannot do better.
    const auto again = transport_assign(p, g.centroids, sizes);
    EXPECT_NEAR(transport_cost(p, g.centroids, again), g.objective, 1e-9 * g.objective);
  }
}

TEST(Grouping, WellSeparatedClustersAreFound) {
  Rng rng(24);
  Points p;
  const Points centres{{5, 5}, {40, 5}, {22, 40}};
  const std::vector<int> sizes{11, 11, 10};
  for (int g = 0; g < 3; ++g)
    for (int i = 0; i < sizes[g]; ++i)
      p.push_back(centres[g] + Vec2(rng.uniform(-2, 2), rng.uniform(-2, 2)));
  const Grouping g = group_robots(p, sizes, {1, 8, 200});
  // Equal-size groups 0 and 1 read left to right; group 2 (10 robots) is the top cluster.
  for (int i = 0; i < 11; ++i) EXPECT_EQ(g.group_of[i], 0);
  for (int i = 11; i < 22; ++i) EXPECT_EQ(g.group_of[i], 1);
  for (int i = 22; i < 32; ++i) EXPECT_EQ(g.group_of[i], 2);
}

TEST(Grouping, DeterministicAndRestartsNeverHurt) {
  Rng rng(25);
  const Points p = random_points(rng, 300, 45);
  const std::vector<int> sizes{100, 80, 70, 50};
  const Grouping a = group_robots(p, sizes, {7, 6, 200});
  const Grouping b = group_robots(p, sizes, {7, 6, 200});
  EXPECT_EQ(a.group_of, b.group_of);
  EXPECT_EQ(a.objective, b.objective);
  const Grouping one = group_robots(p, sizes, {7, 1, 200});
  EXPECT_LE(a.objective, one.objective);  // restart 0 is the same in both, so more can only help
}

TEST(Grouping, TheThreadCountDoesNotChangeTheResult) {
  Rng rng(29);
  const Points p = random_points(rng, 1500, 200);
  const std::vector<int> sizes(15, 100);
  const Grouping one = group_robots(p, sizes, {3, 5, 200, 1});
  for (int threads : {2, 3, 5}) {
    const Grouping many = group_robots(p, sizes, {3, 5, 200, threads});
    EXPECT_EQ(many.group_of, one.group_of) << threads;
    EXPECT_EQ(many.objective, one.objective) << threads;
    EXPECT_EQ(many.restart, one.restart) << threads;
  }
}

TEST(Grouping, RestartsBySizeShrinkOnlyForVeryLargeSwarms) {
  EXPECT_EQ(grouping_restarts_for(32, 4), 8);
  EXPECT_EQ(grouping_restarts_for(600, 10), 8);
  EXPECT_EQ(grouping_restarts_for(5000, 50), 8);
  EXPECT_EQ(grouping_restarts_for(16000, 16), 7);
  EXPECT_EQ(grouping_restarts_for(10000, 100), 2);
  EXPECT_EQ(grouping_restarts_for(100000, 100), 2);
}
