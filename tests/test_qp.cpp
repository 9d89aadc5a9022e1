#include <gtest/gtest.h>

#include "brute_force_qp.hpp"
#include "swarmform/qp.hpp"
#include "swarmform/rng.hpp"

using namespace swarmform;
using swarmform::testing::brute_force_qp;

namespace {

DiagonalQp random_qp(Rng& rng, int n) {
  DiagonalQp qp;
  qp.weight.resize(n);
  qp.target.resize(n);
  for (int i = 0; i < n; ++i) {
    qp.weight(i) = rng.uniform(0.1, 10);
    qp.target(i) = rng.uniform(-5, 5);
  }
  qp.constant = rng.uniform(-1, 1);
  return qp;
}

LinearConstraint random_constraint(Rng& rng, int n, double spread) {
  const double rhs = rng.uniform(-spread, spread);
  Eigen::VectorXd a(n);
  for (int i = 0; i < n; ++i) a(i) = rng.uniform(-1, 1);
  return {a, rhs};
}

}  // namespace

TEST(Qp, UnconstrainedIsTheTarget) {
  DiagonalQp qp;
  qp.weight = Eigen::Vector3d(1, 2, 3);
  qp.target = Eigen::Vector3d(1, -2, 0.5);
  qp.constant = 7;
  const auto s = solve_qp(qp);
  ASSERT_TRUE(s);
  EXPECT_LT((s->x - qp.target).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(s->objective, 7);
}

TEST(Qp, MatchesActiveSetEnumerationOnRandomProblems) {
  Rng rng(11);
  int infeasible = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const int n = 1 + static_cast<int>(rng.below(4));
    const int m = static_cast<int>(rng.below(9));
    DiagonalQp qp = random_qp(rng, n);
    for (int k = 0; k < m; ++k) qp.constraints.push_back(random_constraint(rng, n, 6));
    const auto expected = brute_force_qp(qp, qp.constraints);
    const auto got = solve_qp(qp);
    ASSERT_EQ(expected.has_value(), got.has_value()) << "trial " << trial;
    if (!got) {
      ++infeasible;
      continue;
    }
    EXPECT_NEAR(got->objective, *expected, 1e-7 * std::max(1.0, std::abs(*expected))) << trial;
    for (const auto& c : qp.constraints) EXPECT_GE(c.a.dot(got->x), c.b - 1e-7);
  }
  EXPECT_GT(infeasible, 5);  // the sample covers infeasible problems too
}

TEST(Qp, DetectsContradictionAndZeroRows) {
  DiagonalQp qp;
  qp.weight = Eigen::Vector2d(1, 1);
  qp.target = Eigen::Vector2d(0, 0);
  qp.constraints.push_back({Eigen::Vector2d(1, 0), 1});
  qp.constraints.push_back({Eigen::Vector2d(-1, 0), 0});  // x <= 0 and x >= 1
  EXPECT_FALSE(solve_qp(qp));
  qp.constraints.pop_back();
  qp.constraints.push_back({Eigen::Vector2d(0, 0), -1});  // 0 >= -1 always holds
  ASSERT_TRUE(solve_qp(qp));
  qp.constraints.push_back({Eigen::Vector2d(0, 0), 1});  // 0 >= 1 never holds
  EXPECT_FALSE(solve_qp(qp));
}

TEST(Qp, DegenerateDuplicateConstraints) {
  DiagonalQp qp;
  qp.weight = Eigen::Vector2d(1, 4);
  qp.target = Eigen::Vector2d(0, 0);
  for (int i = 0; i < 5; ++i) qp.constraints.push_back({Eigen::Vector2d(1, 1), 2});
  qp.constraints.push_back({Eigen::Vector2d(2, 2), 4});
  const auto s = solve_qp(qp);
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->x(0), 1.6, 1e-9);  // minimise x^2 + 4 y^2 on x + y = 2
  EXPECT_NEAR(s->x(1), 0.4, 1e-9);
}

// Brute force over every choice of one option per disjunction.
static std::optional<double> enumerate_miqp(const DiagonalQp& qp,
                                            const std::vector<Disjunction>& ds) {
  std::optional<double> best;
  std::vector<std::size_t> pick(ds.size(), 0);
  while (true) {
    auto cs = qp.constraints;
    for (std::size_t d = 0; d < ds.size(); ++d) cs.push_back(ds[d].options[pick[d]]);
    if (auto f = brute_force_qp(qp, cs); f && (!best || *f < *best)) best = f;
    std::size_t d = 0;
    while (d < ds.size() && ++pick[d] == ds[d].options.size()) pick[d++] = 0;
    if (d == ds.size()) break;
  }
  return best;
}

// Random MIQPs of `trials` shapes: n of 2 or 3, two constraints, `d0 + below(dn)` disjunctions
// of `o0 + below(on)` options each, checked against enumerate_miqp. Returns how many were
// feasible and how many of those the search branched on (more than two nodes).
std::pair<int, int> expect_matches_enumeration(Rng& rng, int trials, int d0, int dn, int o0,
                                               int on) {
  int feasible = 0, searched = 0;
  for (int trial = 0; trial < trials; ++trial) {
    const int n = 2 + static_cast<int>(rng.below(2));
    DiagonalQp qp = random_qp(rng, n);
    for (int k = 0; k < 2; ++k) qp.constraints.push_back(random_constraint(rng, n, 3));
    std::vector<Disjunction> ds(static_cast<std::size_t>(d0) +
                                rng.below(static_cast<std::uint64_t>(dn)));
    for (auto& d : ds)
      for (int o = 0; o < o0 + static_cast<int>(rng.below(static_cast<std::uint64_t>(on))); ++o)
        d.options.push_back(random_constraint(rng, n, 4));
    const auto expected = enumerate_miqp(qp, ds);
    const MiqpResult got = solve_miqp(qp, ds, 100000);
    EXPECT_EQ(expected.has_value(), got.feasible) << "trial " << trial;
    if (!got.feasible || !expected) continue;
    ++feasible;
    searched += got.nodes > 2;
    EXPECT_TRUE(got.proven_optimal);
    EXPECT_NEAR(got.solution.objective, *expected, 1e-7 * std::max(1.0, std::abs(*expected)))
        << "trial " << trial;
    for (const auto& d : ds) {
      bool any = false;
      for (const auto& o : d.options) any = any || o.a.dot(got.solution.x) >= o.b - 1e-7;
      EXPECT_TRUE(any);
    }
  }
  return {feasible, searched};
}

TEST(Miqp, MatchesEnumerationOfAllDisjunctChoices) {
  Rng rng(5);
  EXPECT_GT(expect_matches_enumeration(rng, 150, 1, 3, 2, 3).first, 50);
}

// With more disjunctions than branching candidates, so that the search branches on the better
// of two and prunes a node when one candidate leaves no child.
TEST(Miqp, ManyDisjunctionsMatchEnumeration) {
  Rng rng(11);
  const auto [feasible, searched] = expect_matches_enumeration(rng, 60, 4, 2, 2, 2);
  EXPECT_GT(feasible, 20);
  EXPECT_GT(searched, 10);  // the trials do branch, beyond a dive straight to the optimum
}

TEST(Miqp, ALimitLeavesTheOpenNodesRelaxationsToRound) {
  // Stopped by a node limit, the search hands back its least-bound open nodes' relaxations:
  // in bound order, none below the reported bound, each breaking some disjunction.
  Rng rng(12);
  int checked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 2 + static_cast<int>(rng.below(2));
    DiagonalQp qp = random_qp(rng, n);
    std::vector<Disjunction> ds(5);
    for (auto& d : ds)
      for (int o = 0; o < 3; ++o) d.options.push_back(random_constraint(rng, n, 4));
    const MiqpResult got = solve_miqp(qp, ds, 2);
    if (!got.limited()) {
      EXPECT_TRUE(got.relaxed.empty());
      continue;
    }
    EXPECT_LE(got.relaxed.size(), MiqpResult::kRelaxedKept);
    double last = -std::numeric_limits<double>::infinity();
    for (const Eigen::VectorXd& x : got.relaxed) {
      ++checked;
      const double f = qp.objective(x);
      EXPECT_GE(f, got.lower_bound - 1e-9 * std::max(1.0, std::abs(f)));
      EXPECT_GE(f, last - 1e-9 * std::max(1.0, std::abs(f)));
      last = f;
      bool broken = false;
      for (const auto& d : ds) {
        bool any = false;
        for (const auto& o : d.options) any = any || o.a.dot(x) >= o.b;
        broken = broken || !any;
      }
      EXPECT_TRUE(broken);
    }
  }
  EXPECT_GT(checked, 20);
}

TEST(Miqp, NodeLimitReportsUnproven) {
  // A point kept outside a square around the origin while it wants to sit at the origin:
  // the first node is infeasible for the disjunction, so a limit of one node stops early.
  DiagonalQp qp;
  qp.weight = Eigen::Vector2d(1, 1);
  qp.target = Eigen::Vector2d(0.1, 0.2);
  Disjunction d;
  d.options = {{Eigen::Vector2d(1, 0), 1},
               {Eigen::Vector2d(-1, 0), 1},
               {Eigen::Vector2d(0, 1), 1},
               {Eigen::Vector2d(0, -1), 1}};
  const auto full = solve_miqp(qp, {d}, 100);
  ASSERT_TRUE(full.feasible);
  EXPECT_TRUE(full.proven_optimal);
  EXPECT_NEAR(full.solution.x(1), 1, 1e-9);  // the nearest side: y >= 1 (0.8 away)
  const auto limited = solve_miqp(qp, {d}, 1);
  EXPECT_FALSE(limited.proven_optimal);
}

namespace {
// The point outside the square around the origin of NodeLimitReportsUnproven, with a second
// such square per extra coordinate pair, so the tree has more than one level.
struct Squares {
  DiagonalQp qp;
  std::vector<Disjunction> ds;
};
Squares squares(int pairs) {
  Squares sq;
  DiagonalQp& qp = sq.qp;
  std::vector<Disjunction>& ds = sq.ds;
  qp.weight = Eigen::VectorXd::Ones(2 * pairs);
  qp.target = Eigen::VectorXd::Constant(2 * pairs, 0.1);
  for (int p = 0; p < pairs; ++p) {
    Disjunction d;
    for (int axis = 0; axis < 2; ++axis)
      for (double sign : {1.0, -1.0}) {
        Eigen::VectorXd a = Eigen::VectorXd::Zero(2 * pairs);
        a(2 * p + axis) = sign;
        d.options.push_back({a, 1});
      }
    ds.push_back(std::move(d));
  }
  return sq;
}
}  // namespace

TEST(Miqp, LimitsGiveABoundBelowTheOptimum) {
  const auto [qp, ds] = squares(4);
  const auto full = solve_miqp(qp, ds, 100000);
  ASSERT_TRUE(full.proven_optimal);
  EXPECT_EQ(full.lower_bound, full.solution.objective);
  for (long nodes : {1L, 2L, 5L, 20L}) {
    const auto limited = solve_miqp(qp, ds, nodes);
    EXPECT_LE(limited.lower_bound, full.solution.objective + 1e-12) << nodes;
    if (limited.node_limit_reached) {
      EXPECT_TRUE(std::isfinite(limited.lower_bound)) << nodes;
      EXPECT_GE(limited.lower_bound, 0);  // at least the root's, the unconstrained optimum
    }
    if (limited.feasible) {
      EXPECT_GE(limited.solution.objective, full.solution.objective - 1e-12);
    }
  }
  MiqpLimits past;
  past.deadline = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  const auto late = solve_miqp(qp, ds, past);
  EXPECT_TRUE(late.time_limit_reached);
  EXPECT_FALSE(late.proven_optimal);
  EXPECT_LE(late.lower_bound, full.solution.objective + 1e-12);
}

TEST(Miqp, ACutoffSearchesOnlyForBetter) {
  const auto [qp, ds] = squares(3);
  const auto full = solve_miqp(qp, ds, 100000);
  ASSERT_TRUE(full.proven_optimal);
  MiqpLimits above;
  above.cutoff = full.solution.objective + 1;
  const auto better = solve_miqp(qp, ds, above);
  ASSERT_TRUE(better.feasible);
  EXPECT_NEAR(better.solution.objective, full.solution.objective, 1e-12);
  EXPECT_TRUE(better.proven_optimal);
  MiqpLimits below;
  below.cutoff = full.solution.objective - 0.5;  // as if a better solution were known
  const auto none = solve_miqp(qp, ds, below);
  EXPECT_FALSE(none.feasible);
  EXPECT_EQ(none.lower_bound, below.cutoff);
}

// Blocks of disjunctions with a guard that implies them (here: each disjunction has an option
// x0 >= t_i, and the guard is x0 >= max t_i), nested or not, leave the search exactly as it
// was: the same optimum, the same nodes.
TEST(Miqp, GuardedBlocksChangeNothingButTheWork) {
  Rng rng(11);
  int feasible = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const int n = 2 + static_cast<int>(rng.below(3));
    DiagonalQp qp = random_qp(rng, n);
    qp.constraints.push_back(random_constraint(rng, n, 3));
    std::vector<Disjunction> ds(4 + rng.below(8));
    std::vector<double> threshold;
    for (auto& d : ds) {
      for (int o = 0; o < 1 + static_cast<int>(rng.below(3)); ++o)
        d.options.push_back(random_constraint(rng, n, 4));
      threshold.push_back(rng.uniform(-6, 6));
      Eigen::VectorXd a = Eigen::VectorXd::Zero(n);
      a(0) = 1;
      d.options.push_back({a, threshold.back()});
    }
    auto guard = [&](std::size_t first, std::size_t last) {
      Eigen::VectorXd a = Eigen::VectorXd::Zero(n);
      a(0) = 1;
      const double t = *std::max_element(threshold.begin() + static_cast<long>(first),
                                         threshold.begin() + static_cast<long>(last));
      return DisjunctionBlock{first, last, {LinearConstraint(a, t)}};
    };
    const std::size_t half = ds.size() / 2;
    const std::vector<DisjunctionBlock> flat{guard(0, half), guard(half, ds.size())};
    const std::vector<DisjunctionBlock> nested{guard(0, ds.size()), guard(0, half),
                                               guard(half, ds.size()), guard(1, 2)};
    const MiqpResult plain = solve_miqp(qp, ds, MiqpLimits{100000, std::nullopt});
    for (const auto* blocks : {&flat, &nested}) {
      const MiqpResult got = solve_miqp(qp, ds, MiqpLimits{100000, std::nullopt}, *blocks);
      ASSERT_EQ(got.feasible, plain.feasible) << "trial " << trial;
      EXPECT_EQ(got.nodes, plain.nodes) << "trial " << trial;
      if (!got.feasible) continue;
      EXPECT_EQ(got.solution.objective, plain.solution.objective) << "trial " << trial;
      EXPECT_EQ(got.proven_optimal, plain.proven_optimal);
    }
    feasible += plain.feasible;
  }
  EXPECT_GT(feasible, 30);
  DiagonalQp qp = random_qp(rng, 2);
  const std::vector<Disjunction> one(1, Disjunction{{random_constraint(rng, 2, 1)}});
  EXPECT_THROW(solve_miqp(qp, one, MiqpLimits{}, {DisjunctionBlock{0, 2, {}}}),
               std::invalid_argument);
  EXPECT_THROW(solve_miqp(qp, one, MiqpLimits{}, {DisjunctionBlock{1, 1, {}}}),
               std::invalid_argument);
}

// The skipping is real: a guard that holds where its disjunctions do not (a broken promise)
// makes the search accept a point that breaks them.
TEST(Miqp, AGuardThatHoldsSkipsItsBlock) {
  const auto [qp, ds] = squares(1);  // the point (0.1, 0.1) must leave the unit square
  const MiqpResult honest = solve_miqp(qp, ds, 1000);
  ASSERT_TRUE(honest.proven_optimal);
  EXPECT_GT(honest.solution.objective, 0.5);
  const DisjunctionBlock broken{0, 1, {LinearConstraint(Eigen::Vector2d(1, 0), -100)}};
  const MiqpResult fooled = solve_miqp(qp, ds, MiqpLimits{}, {broken});
  ASSERT_TRUE(fooled.proven_optimal);
  EXPECT_NEAR(fooled.solution.objective, 0, 1e-12);  // the target, inside the square
}

TEST(Miqp, TheOpenNodesMemoryBoundEndsTheSearchWithABound) {
  const auto [qp, ds] = squares(4);
  const auto full = solve_miqp(qp, ds, 100000);
  ASSERT_TRUE(full.proven_optimal);
  MiqpLimits tight;
  tight.max_open_bytes = 1;  // whatever the root's children hold is too much
  const auto limited = solve_miqp(qp, ds, tight);
  EXPECT_TRUE(limited.memory_limit_reached);
  EXPECT_TRUE(limited.limited());
  EXPECT_FALSE(limited.proven_optimal);
  EXPECT_LE(limited.lower_bound, full.solution.objective + 1e-12);
  if (limited.feasible) {
    EXPECT_GE(limited.solution.objective, full.solution.objective - 1e-12);
  }
}
