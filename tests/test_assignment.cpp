// Tests of the LAPJV solver: optimality against brute force for small n, the dual certificate
// (which proves optimality) for large n, degenerate inputs, and the warm start.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

#include "swarmform/assignment.hpp"
#include "swarmform/geometry.hpp"
#include "swarmform/rng.hpp"

namespace swarmform {
namespace {

// Own conversions from raw bits: std::uniform_*_distribution differ between standard libraries.
class TestRng {
 public:
  explicit TestRng(std::uint64_t seed) : gen_(seed) {}
  double uniform01() { return static_cast<double>(gen_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }
  int below(int n) { return static_cast<int>(gen_() % static_cast<std::uint64_t>(n)); }

 private:
  std::mt19937_64 gen_;
};

CostMatrix random_uniform(int n, TestRng& rng, double lo = 0.0, double hi = 1.0) {
  CostMatrix c(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) c(i, j) = rng.uniform(lo, hi);
  }
  return c;
}

CostMatrix random_integer(int n, int levels, TestRng& rng) {
  CostMatrix c(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) c(i, j) = rng.below(levels);
  }
  return c;
}

struct Points {
  std::vector<double> x, y;
};

Points random_points(int n, TestRng& rng) {
  Points p;
  for (int i = 0; i < n; ++i) {
    p.x.push_back(rng.uniform01());
    p.y.push_back(rng.uniform01());
  }
  return p;
}

// The controller's pseudo-cost: minimising sum -p_i.s_j is minimising sum |p_i - s_j|^2.
CostMatrix pseudo_cost(const Points& p, const Points& s) {
  const int n = static_cast<int>(p.x.size());
  CostMatrix c(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) c(i, j) = -(p.x[i] * s.x[j] + p.y[i] * s.y[j]);
  }
  return c;
}

double max_abs(const CostMatrix& c) { return c.size() == 0 ? 0.0 : c.cwiseAbs().maxCoeff(); }

double brute_force_cost(const CostMatrix& c) {
  const int n = static_cast<int>(c.rows());
  std::vector<int> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    double s = 0;
    for (int i = 0; i < n; ++i) s += c(i, perm[i]);
    best = std::min(best, s);
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

// The matching is a permutation, consistent both ways, with the reported cost.
void expect_valid_matching(const CostMatrix& c, const Assignment& a) {
  const int n = static_cast<int>(c.rows());
  ASSERT_EQ(a.row_to_col.size(), static_cast<std::size_t>(n));
  ASSERT_EQ(a.col_to_row.size(), static_cast<std::size_t>(n));
  std::vector<bool> seen(n, false);
  double s = 0;
  for (int i = 0; i < n; ++i) {
    const int j = a.row_to_col[i];
    ASSERT_GE(j, 0);
    ASSERT_LT(j, n);
    ASSERT_FALSE(seen[j]) << "column " << j << " used twice";
    seen[j] = true;
    ASSERT_EQ(a.col_to_row[j], i);
    s += c(i, j);
  }
  EXPECT_NEAR(a.cost, s, 1e-12 * (1.0 + max_abs(c)) * (1 + n));
}

// The dual certificate proves optimality: sum u + sum v bounds every permutation from below.
void expect_certificate(const CostMatrix& c, const Assignment& a) {
  expect_valid_matching(c, a);
  const int n = static_cast<int>(c.rows());
  ASSERT_EQ(a.u.size(), static_cast<std::size_t>(n));
  ASSERT_EQ(a.v.size(), static_cast<std::size_t>(n));
  const double tol = 1e-9 * max_abs(c);
  double worst = 0, worst_tight = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) worst = std::min(worst, c(i, j) - a.u[i] - a.v[j]);
    worst_tight =
        std::max(worst_tight, std::abs(c(i, a.row_to_col[i]) - a.u[i] - a.v[a.row_to_col[i]]));
  }
  EXPECT_GE(worst, -tol) << "negative reduced cost";
  EXPECT_LE(worst_tight, tol) << "matched edge not tight";
  double dual = 0;
  for (int i = 0; i < n; ++i) dual += a.u[i] + a.v[i];
  EXPECT_NEAR(dual, a.cost, tol * (1 + n));
}

TEST(Assignment, MatchesBruteForceOnRandomDoubles) {
  TestRng rng(1);
  for (int n = 1; n <= 8; ++n) {
    const int trials = n <= 6 ? 300 : (n == 7 ? 60 : 20);
    for (int t = 0; t < trials; ++t) {
      const CostMatrix c = random_uniform(n, rng, -1.0, 1.0);
      const Assignment a = solve_assignment(c);
      expect_valid_matching(c, a);
      EXPECT_NEAR(a.cost, brute_force_cost(c), 1e-12) << "n = " << n << ", trial " << t;
      expect_certificate(c, a);
    }
  }
}

TEST(Assignment, MatchesBruteForceOnIntegersWithTies) {
  TestRng rng(2);
  for (int n = 1; n <= 8; ++n) {
    const int trials = n <= 6 ? 300 : (n == 7 ? 60 : 20);
    for (int t = 0; t < trials; ++t) {
      const int levels = 2 + rng.below(4);  // 2..5 values: many ties
      const CostMatrix c = random_integer(n, levels, rng);
      const Assignment a = solve_assignment(c);
      expect_valid_matching(c, a);
      // Integer costs stay exact through the whole solve.
      EXPECT_EQ(a.cost, brute_force_cost(c)) << "n = " << n << ", trial " << t;
      expect_certificate(c, a);
    }
  }
}

TEST(Assignment, CertificateOnRandomProblems) {
  TestRng rng(3);
  for (int n : {10, 100, 500, 1000}) {
    const int reps = n <= 100 ? 10 : 1;
    for (int r = 0; r < reps; ++r) {
      SCOPED_TRACE(n);
      const CostMatrix c = random_uniform(n, rng);
      expect_certificate(c, solve_assignment(c));
      const CostMatrix ci = random_integer(n, 1000, rng);
      const Assignment ai = solve_assignment(ci);
      expect_certificate(ci, ai);
      EXPECT_EQ(ai.cost, std::round(ai.cost));
    }
  }
}

TEST(Assignment, Deterministic) {
  TestRng rng(4);
  const CostMatrix c = random_integer(200, 10, rng);
  const Assignment a = solve_assignment(c), b = solve_assignment(c);
  EXPECT_EQ(a.row_to_col, b.row_to_col);
  EXPECT_EQ(a.v, b.v);
  EXPECT_EQ(a.u, b.u);
}

TEST(Assignment, EmptyAndSingle) {
  const Assignment a0 = solve_assignment(CostMatrix(0, 0));
  EXPECT_TRUE(a0.row_to_col.empty());
  EXPECT_TRUE(a0.col_to_row.empty());
  EXPECT_TRUE(a0.u.empty());
  EXPECT_TRUE(a0.v.empty());
  EXPECT_EQ(a0.cost, 0.0);

  CostMatrix c1(1, 1);
  c1(0, 0) = -2.5;
  const Assignment a1 = solve_assignment(c1);
  EXPECT_EQ(a1.row_to_col, std::vector<int>{0});
  EXPECT_EQ(a1.col_to_row, std::vector<int>{0});
  EXPECT_EQ(a1.cost, -2.5);
  expect_certificate(c1, a1);
  // Warm starts of either size work too.
  expect_certificate(c1, solve_assignment(c1, a1));
  EXPECT_TRUE(solve_assignment(CostMatrix(0, 0), a1).row_to_col.empty());
}

TEST(Assignment, AllEqualCosts) {
  for (int n : {2, 3, 17, 200}) {
    const CostMatrix c = CostMatrix::Constant(n, n, 3.5);
    const Assignment a = solve_assignment(c);
    expect_certificate(c, a);
    EXPECT_EQ(a.cost, 3.5 * n);
  }
  const CostMatrix z = CostMatrix::Zero(50, 50);
  const Assignment az = solve_assignment(z);
  expect_certificate(z, az);
  EXPECT_EQ(az.cost, 0.0);
}

TEST(Assignment, NegativeCosts) {
  TestRng rng(5);
  for (int n : {5, 8}) {
    const CostMatrix c = random_uniform(n, rng, -1000.0, -500.0);
    const Assignment a = solve_assignment(c);
    EXPECT_NEAR(a.cost, brute_force_cost(c), 1e-9);
    expect_certificate(c, a);
  }
  const CostMatrix big = random_uniform(300, rng, -1000.0, 0.0);
  expect_certificate(big, solve_assignment(big));
}

TEST(Assignment, LargeMagnitudes) {
  TestRng rng(6);
  const CostMatrix c8 = random_uniform(8, rng, -1e9, 1e9);
  EXPECT_NEAR(solve_assignment(c8).cost, brute_force_cost(c8), 1e-3);
  const CostMatrix c = random_uniform(300, rng, -1e9, 1e9);
  expect_certificate(c, solve_assignment(c));
  // Huge offset, small spread: the differences that matter are far below the magnitude.
  CostMatrix off = random_integer(200, 100, rng);
  off.array() += 1e9;
  const Assignment a = solve_assignment(off);
  expect_certificate(off, a);
  CostMatrix base = off;
  base.array() -= 1e9;
  EXPECT_EQ(a.cost - 200 * 1e9, solve_assignment(base).cost);
}

TEST(Assignment, PermutationMatrixOptimumIsFound) {
  // Zero on a known permutation, one elsewhere: the solver must find exactly it.
  TestRng rng(7);
  const int n = 300;
  std::vector<int> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  for (int i = n - 1; i > 0; --i) std::swap(perm[i], perm[rng.below(i + 1)]);
  CostMatrix c = CostMatrix::Ones(n, n);
  for (int i = 0; i < n; ++i) c(i, perm[i]) = 0;
  const Assignment a = solve_assignment(c);
  EXPECT_EQ(a.row_to_col, perm);
  EXPECT_EQ(a.cost, 0.0);
}

TEST(Assignment, RejectsBadInput) {
  EXPECT_THROW(solve_assignment(CostMatrix(3, 4)), std::invalid_argument);
  EXPECT_THROW(solve_assignment(CostMatrix(0, 2)), std::invalid_argument);
  CostMatrix c = CostMatrix::Zero(4, 4);
  c(2, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(solve_assignment(c), std::invalid_argument);
  c(2, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(solve_assignment(c), std::invalid_argument);
  c(2, 1) = -std::numeric_limits<double>::infinity();
  EXPECT_THROW(solve_assignment(c), std::invalid_argument);
  EXPECT_THROW(solve_assignment(c, Assignment{}), std::invalid_argument);
  c(2, 1) = std::numeric_limits<double>::max();  // finite, but prices would overflow
  EXPECT_THROW(solve_assignment(c), std::invalid_argument);
}

TEST(Assignment, PseudoCostOfPoints) {
  TestRng rng(8);
  for (int n : {3, 6, 8}) {
    const CostMatrix c = pseudo_cost(random_points(n, rng), random_points(n, rng));
    EXPECT_NEAR(solve_assignment(c).cost, brute_force_cost(c), 1e-12);
  }
  for (int n : {100, 600}) {
    const Points p = random_points(n, rng), s = random_points(n, rng);
    const CostMatrix c = pseudo_cost(p, s);
    const Assignment a = solve_assignment(c);
    expect_certificate(c, a);
    // Same optimum as the squared distances, up to the constant sum |p|^2 + sum |s|^2.
    CostMatrix d2(n, n);
    double norms = 0;
    for (int i = 0; i < n; ++i) {
      norms += p.x[i] * p.x[i] + p.y[i] * p.y[i] + s.x[i] * s.x[i] + s.y[i] * s.y[i];
      for (int j = 0; j < n; ++j) {
        d2(i, j) = (p.x[i] - s.x[j]) * (p.x[i] - s.x[j]) + (p.y[i] - s.y[j]) * (p.y[i] - s.y[j]);
      }
    }
    EXPECT_NEAR(solve_assignment(d2).cost, norms + 2 * a.cost, 1e-9 * n);
  }
}

// Warm start: whatever the earlier solution, the result is the cold optimum with a certificate.
void expect_warm_equals_cold(const CostMatrix& c, const Assignment& warm) {
  const Assignment cold = solve_assignment(c);
  const Assignment hot = solve_assignment(c, warm);
  expect_certificate(c, hot);
  EXPECT_NEAR(hot.cost, cold.cost, 1e-9 * max_abs(c) * (1 + c.rows()));
}

CostMatrix perturbed(const CostMatrix& c, double amount, TestRng& rng) {
  CostMatrix p = c;
  for (int i = 0; i < c.rows(); ++i) {
    for (int j = 0; j < c.cols(); ++j) p(i, j) += amount * rng.uniform(-1.0, 1.0);
  }
  return p;
}

TEST(AssignmentWarm, SmallPerturbations) {
  TestRng rng(9);
  for (int n : {2, 5, 40, 150, 500}) {
    SCOPED_TRACE(n);
    const CostMatrix c = random_uniform(n, rng);
    const Assignment a = solve_assignment(c);
    for (double amount : {1e-9, 1e-6, 1e-4, 1e-2}) {
      expect_warm_equals_cold(perturbed(c, amount, rng), a);
    }
  }
  // Integer costs changed by a few units in a few places: ties everywhere.
  CostMatrix ci = random_integer(200, 20, rng);
  const Assignment ai = solve_assignment(ci);
  for (int k = 0; k < 50; ++k) ci(rng.below(200), rng.below(200)) += rng.below(5) - 2;
  expect_warm_equals_cold(ci, ai);
}

TEST(AssignmentWarm, SmallBruteForce) {
  TestRng rng(10);
  for (int n = 2; n <= 7; ++n) {
    for (int t = 0; t < 50; ++t) {
      const CostMatrix c = random_integer(n, 4, rng);
      const Assignment a = solve_assignment(c);
      const CostMatrix c2 = t % 2 ? perturbed(c, 0.5, rng) : random_integer(n, 4, rng);
      const Assignment b = solve_assignment(c2, a);
      expect_certificate(c2, b);
      EXPECT_NEAR(b.cost, brute_force_cost(c2), 1e-9);
    }
  }
}

TEST(AssignmentWarm, LargePerturbations) {
  TestRng rng(11);
  for (int n : {50, 300}) {
    const CostMatrix c = random_uniform(n, rng);
    const Assignment a = solve_assignment(c);
    expect_warm_equals_cold(perturbed(c, 0.5, rng), a);
    expect_warm_equals_cold(random_uniform(n, rng), a);            // unrelated problem
    expect_warm_equals_cold(random_uniform(n, rng, 1e6, 2e6), a);  // other scale
    expect_warm_equals_cold(-c, a);
  }
}

TEST(AssignmentWarm, DifferentSizeFallsBackToCold) {
  TestRng rng(12);
  const Assignment a = solve_assignment(random_uniform(50, rng));
  for (int n : {0, 1, 49, 60}) {
    const CostMatrix c = random_uniform(n, rng);
    const Assignment cold = solve_assignment(c), hot = solve_assignment(c, a);
    EXPECT_EQ(hot.row_to_col, cold.row_to_col);
    EXPECT_EQ(hot.v, cold.v);
    EXPECT_EQ(hot.cost, cold.cost);
  }
}

TEST(AssignmentWarm, IdenticalProblem) {
  TestRng rng(13);
  for (int n : {10, 300, 1000}) {
    const CostMatrix c = random_uniform(n, rng);
    const Assignment a = solve_assignment(c);
    const Assignment b = solve_assignment(c, a);
    expect_certificate(c, b);
    EXPECT_NEAR(b.cost, a.cost, 1e-12 * n);
    EXPECT_EQ(b.row_to_col, a.row_to_col);  // the optimum of random doubles is unique
  }
  const CostMatrix ci = random_integer(300, 3, rng);
  const Assignment ai = solve_assignment(ci);
  const Assignment bi = solve_assignment(ci, ai);
  expect_certificate(ci, bi);
  EXPECT_EQ(bi.cost, ai.cost);
}

TEST(AssignmentWarm, NearlyTightMatchesAreKeptExactly) {
  // Prices off by rounding-level amounts: the kept matches get their column prices raised so
  // they are exactly tight, and rows that this makes non-optimal are re-augmented.
  TestRng rng(16);
  for (int n : {60, 400}) {
    const CostMatrix c = random_integer(n, 50, rng);
    Assignment w = solve_assignment(c);
    for (int j = 0; j < n; j += 2) w.v[j] -= 1e-12 * rng.uniform01();
    const Assignment b = solve_assignment(c, w);
    expect_certificate(c, b);
    EXPECT_EQ(b.cost, solve_assignment(c).cost);
  }
}

TEST(AssignmentWarm, MalformedWarmData) {
  TestRng rng(14);
  const int n = 80;
  const CostMatrix c = random_uniform(n, rng);
  Assignment w = solve_assignment(c);
  w.row_to_col[3] = w.row_to_col[4];  // duplicate column
  w.row_to_col[5] = n + 7;            // out of range
  w.row_to_col[6] = -1;
  expect_warm_equals_cold(c, w);
  w.v[2] = std::numeric_limits<double>::quiet_NaN();
  expect_warm_equals_cold(c, w);
  w.v[2] = 1e307;
  expect_warm_equals_cold(c, w);
  w.v.assign(n, 0.0);
  w.row_to_col.assign(n, 0);
  expect_warm_equals_cold(c, w);
}

TEST(AssignmentWarm, ControlLoopOfMovingRobots) {
  // Each step the robots move a little and the previous solution seeds the next solve.
  TestRng rng(15);
  const int n = 400;
  Points p = random_points(n, rng);
  const Points s = random_points(n, rng);
  Assignment a = solve_assignment(pseudo_cost(p, s));
  for (int step = 0; step < 10; ++step) {
    for (int i = 0; i < n; ++i) {
      p.x[i] += 0.01 * rng.uniform(-1.0, 1.0);
      p.y[i] += 0.01 * rng.uniform(-1.0, 1.0);
    }
    const CostMatrix c = pseudo_cost(p, s);
    const Assignment b = solve_assignment(c, a);
    expect_certificate(c, b);
    EXPECT_NEAR(b.cost, solve_assignment(c).cost, 1e-9 * n);
    a = b;
  }
}

}  // namespace
}  // namespace swarmform

namespace swarmform {

TEST(Assignment, AuctionPricesGiveTheSameOptimumOnPointCosts) {
  // Robots in a square against points on a letter's strokes, the planner's large case: from the
  // auction's prices, JV must reach the cold optimum.
  Rng rng(31);
  for (int n : {2, 3, 50, 400, 700}) {
    std::vector<Vec2> p, q;
    for (int i = 0; i < n; ++i) p.emplace_back(rng.uniform(0, 100), rng.uniform(0, 100));
    for (int i = 0; i < n; ++i) {
      const double t = rng.uniform(0, 1);
      q.emplace_back(i % 2 ? 20 + 60 * t : 30, i % 2 ? 70 : 10 + 60 * t);
    }
    CostMatrix c(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) c(i, j) = (p[i] - q[j]).squaredNorm();
    const Assignment cold = solve_assignment(c);
    const Assignment warm = solve_assignment(c, auction_prices(c));
    EXPECT_NEAR(warm.cost, cold.cost, 1e-9 * cold.cost) << n;
  }
  // Degenerate costs (all equal) may make the auction give up; the solve is then cold.
  const CostMatrix flat = CostMatrix::Constant(30, 30, 5.0);
  EXPECT_NEAR(solve_assignment(flat, auction_prices(flat)).cost, 150.0, 1e-9);
}

}  // namespace swarmform
