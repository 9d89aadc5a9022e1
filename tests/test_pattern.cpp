#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <numbers>
#include <numeric>

#include "swarmform/error.hpp"
#include "swarmform/pattern.hpp"
#include "swarmform/rng.hpp"

using namespace swarmform;

// The sanitizers make every QP several times slower; the time limits' bounds scale with it.
#ifdef __SANITIZE_ADDRESS__
constexpr double kSlowdown = 3;
#else
constexpr double kSlowdown = 1;
#endif

namespace {

// Reference: min over (alpha, d) of sum |p_i - alpha s_pi(i) - d|^2 for one permutation and one
// set of linear constraints, by enumerating active sets of the full (non-diagonal) KKT system.
// Independent of the library: other parametrisation, other method.
double brute_qp(const Eigen::Matrix3d& h, const Eigen::Vector3d& g, double c0,
                const std::vector<std::pair<Eigen::Vector3d, double>>& cs) {
  double best = std::numeric_limits<double>::infinity();
  const int m = static_cast<int>(cs.size());
  for (int mask = 0; mask < (1 << m); ++mask) {
    const int k = __builtin_popcount(static_cast<unsigned>(mask));
    if (k > 3) continue;
    Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(3 + k, 3 + k);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(3 + k);
    kkt.topLeftCorner(3, 3) = h;
    rhs.head(3) = -g;
    for (int i = 0, row = 3; i < m; ++i) {
      if (!(mask >> i & 1)) continue;
      kkt.block(row, 0, 1, 3) = cs[i].first.transpose();
      kkt.block(0, row, 3, 1) = cs[i].first;
      rhs(row) = cs[i].second;
      ++row;
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(kkt);
    if (lu.rank() < 3 + k) continue;
    const Eigen::Vector3d x = lu.solve(rhs).head(3);
    bool ok = true;
    for (const auto& [a, b] : cs) ok = ok && a.dot(x) >= b - 1e-9;
    if (ok) best = std::min(best, 0.5 * x.dot(h * x) + g.dot(x) + c0);
  }
  return best;
}

double brute_force_pattern(const Points& p, const Points& s, const PatternSettings& st) {
  const int n = static_cast<int>(p.size());
  std::vector<int> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  double min_sep = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) min_sep = std::min(min_sep, (s[i] - s[j]).norm());
  const double r = st.radius;
  const int sides = st.obstacle_model.sides;
  const int m = static_cast<int>(st.obstacles.size());
  double best = std::numeric_limits<double>::infinity();
  do {
    // sum |p - alpha s - d|^2 = 1/2 x^T H x + g^T x + c0 with x = (alpha, d1, d2).
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    double c0 = 0;
    for (int i = 0; i < n; ++i) {
      const Vec2& sp = s[perm[i]];
      Eigen::Matrix<double, 2, 3> jac;
      jac << sp.x(), 1, 0, sp.y(), 0, 1;
      h += 2 * jac.transpose() * jac;
      g += -2 * jac.transpose() * p[i];
      c0 += p[i].squaredNorm();
    }
    std::vector<std::pair<Eigen::Vector3d, double>> base;
    if (std::isfinite(min_sep)) base.push_back({{1, 0, 0}, 2 * r / min_sep});
    double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
    for (const auto& q : s)
      xmin = std::min(xmin, q.x()), xmax = std::max(xmax, q.x()), ymin = std::min(ymin, q.y()),
      ymax = std::max(ymax, q.y());
    base.push_back({{xmin, 1, 0}, st.workspace.min.x() + r});
    base.push_back({{-xmax, -1, 0}, -(st.workspace.max.x() - r)});
    base.push_back({{ymin, 0, 1}, st.workspace.min.y() + r});
    base.push_back({{-ymax, 0, -1}, -(st.workspace.max.y() - r)});
    const int choices = n * m;
    long combos = 1;
    for (int c = 0; c < choices; ++c) combos *= sides;
    for (long code = 0; code < combos; ++code) {
      auto cs = base;
      long rest = code;
      for (int c = 0; c < choices; ++c) {
        const int side = static_cast<int>(rest % sides);
        rest /= sides;
        const Vec2& sp = s[c / m];
        const Disk& o = st.obstacles[c % m];
        const double ang = 2 * std::numbers::pi * side / sides;
        const Vec2 nrm(std::cos(ang), std::sin(ang));
        cs.push_back({{nrm.dot(sp), nrm.x(), nrm.y()}, r + o.radius + nrm.dot(o.center)});
      }
      best = std::min(best, brute_qp(h, g, c0, cs));
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

void expect_valid(const PlacedPattern& pp, const GroupTask& t, const PatternSettings& st) {
  const double r = st.radius;
  std::vector<int> sorted = pp.point_of_robot;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) ASSERT_EQ(sorted[i], static_cast<int>(i));
  double cost = 0;
  for (std::size_t i = 0; i < pp.goals.size(); ++i) {
    const Vec2 expect = pp.alpha * t.pattern[pp.point_of_robot[i]] + pp.offset;
    EXPECT_LT((pp.goals[i] - expect).norm(), 1e-9);
    cost += (pp.goals[i] - t.starts[i]).squaredNorm();
    EXPECT_GE(pp.goals[i].x(), st.workspace.min.x() + r - 1e-7);
    EXPECT_LE(pp.goals[i].x(), st.workspace.max.x() - r + 1e-7);
    EXPECT_GE(pp.goals[i].y(), st.workspace.min.y() + r - 1e-7);
    EXPECT_LE(pp.goals[i].y(), st.workspace.max.y() - r + 1e-7);
    for (const Disk& o : st.obstacles)
      EXPECT_GE((pp.goals[i] - o.center).norm(), r + o.radius - 1e-7);
  }
  EXPECT_NEAR(cost, pp.cost, 1e-7 * std::max(1.0, cost));
  EXPECT_GE(min_pairwise_distance(pp.goals), 2 * r - 1e-7);
}

PatternSettings small_world(int sides) {
  PatternSettings st;
  st.workspace = {{0, 0}, {20, 20}};
  st.radius = 0.5;
  st.obstacle_model.sides = sides;
  st.obstacles = {{{10, 10}, 2.0}};
  return st;
}

}  // namespace

TEST(OptimalPattern, EqualsBruteForceOverAssignmentsAndDisjuncts) {
  Rng rng(3);
  int obstructed = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const int sides = trial % 3 == 0 ? 4 : (trial % 3 == 1 ? 6 : 8);
    PatternSettings st = small_world(sides);
    const int n = 2 + trial % 2;  // 2 or 3 points: 3! x 8^3 cases at most
    GroupTask t;
    for (int i = 0; i < n; ++i) {
      // Robots around the obstacle, so that the unconstrained optimum falls on it.
      t.starts.emplace_back(10 + rng.uniform(-4, 4), 10 + rng.uniform(-4, 4));
      t.pattern.emplace_back(rng.uniform(0, 3), rng.uniform(0, 3));
    }
    t.label = "test";
    const PlacedPattern got = optimal_pattern(t, st);
    const double expected = brute_force_pattern(t.starts, t.pattern, st);
    EXPECT_NEAR(got.cost, expected, 1e-6 * std::max(1.0, expected)) << "trial " << trial;
    EXPECT_TRUE(got.proven_optimal);
    expect_valid(got, t, st);
    if (got.nodes > 1) ++obstructed;
  }
  EXPECT_GT(obstructed, 5);  // the obstacle really got in the way in many trials
}

TEST(OptimalPattern, ManyPointsAmongObstaclesKeepEveryGoalClear) {
  // A 48-point grid whose best place has obstacles among its points: the search skips the runs
  // of points far from an obstacle (10 at a time), and must still keep every goal clear.
  Rng rng(9);
  int straddled = 0;
  for (int trial = 0; trial < 12; ++trial) {
    PatternSettings st = small_world(4 + 4 * (trial % 3));
    GroupTask t;
    t.label = "grid";
    for (int i = 0; i < 48; ++i) {
      t.pattern.emplace_back(i % 8, i / 8);
      t.starts.emplace_back(6 + rng.uniform(0, 8), 7 + rng.uniform(0, 6));
    }
    st.obstacles.clear();
    for (int o = 0; o < 3; ++o)
      st.obstacles.push_back({{rng.uniform(7, 13), rng.uniform(8, 12)}, rng.uniform(0.2, 0.6)});
    const PlacedPattern pp = optimal_pattern(t, st);
    expect_valid(pp, t, st);
    EXPECT_TRUE(pp.proven_optimal);
    const Box box = bounding_box(pp.goals);
    for (const Disk& o : st.obstacles)
      straddled +=
          (o.center.array() > box.min.array()).all() && (o.center.array() < box.max.array()).all();
  }
  EXPECT_GT(straddled, 3);  // obstacles inside the letters' boxes, between their points
}

TEST(OptimalPattern, SquareModelIsMoreConservativeThanOctagon) {
  Rng rng(8);
  for (int trial = 0; trial < 20; ++trial) {
    GroupTask t;
    for (int i = 0; i < 6; ++i) {
      t.starts.emplace_back(10 + rng.uniform(-3, 3), 10 + rng.uniform(-3, 3));
      t.pattern.emplace_back(i % 3, i / 3 + 0.3 * rng.uniform01());  // spacing ~1: alpha ~1
    }
    const double square = optimal_pattern(t, small_world(4)).cost;
    const double octagon = optimal_pattern(t, small_world(8)).cost;
    // The octagon lies inside the square, so every square-feasible placement is octagon-feasible.
    EXPECT_LE(octagon, square + 1e-9);
    expect_valid(optimal_pattern(t, small_world(16)), t, small_world(16));
  }
}

TEST(OptimalPattern, PatternThatCannotFitNamesIt) {
  PatternSettings st = small_world(8);
  st.workspace = {{0, 0}, {3, 3}};
  st.obstacles.clear();
  // Points 0.01 apart need alpha >= 100, which makes the pattern 100 wide.
  GroupTask t{{{1, 1}, {2, 2}, {1.5, 1}}, {{0, 0}, {0.01, 0}, {1, 0}}, "Q"};
  try {
    optimal_pattern(t, st);
    FAIL() << "expected InfeasibleError";
  } catch (const InfeasibleError& e) {
    EXPECT_NE(std::string(e.what()).find("pattern Q cannot fit"), std::string::npos) << e.what();
  }
}

TEST(PlacePatterns, CollidingOptimaAreSeparatedAtLeastCost) {
  // Two groups with starts on top of each other: their independent optima coincide.
  PatternSettings st;
  st.workspace = {{0, 0}, {30, 30}};
  st.radius = 0.5;
  st.letter_gap = 2;
  Rng rng(4);
  std::vector<GroupTask> tasks(2);
  for (int g = 0; g < 2; ++g) {
    tasks[g].label = g ? "B" : "A";
    for (int i = 0; i < 4; ++i) {
      tasks[g].starts.emplace_back(15 + rng.uniform(-2, 2), 15 + rng.uniform(-2, 2));
      tasks[g].pattern.emplace_back(i % 2, i / 2);  // a unit square of 4 points
    }
  }
  const double independent =
      optimal_pattern(tasks[0], st).cost + optimal_pattern(tasks[1], st).cost;
  const Layout layout = place_patterns(tasks, st);
  EXPECT_NE(layout.rule, LayoutRule::kIndependent);
  EXPECT_GE(layout.cost, independent - 1e-9);
  const Box a = bounding_box(layout.groups[0].goals), b = bounding_box(layout.groups[1].goals);
  const double gap = std::max(
      {b.min.x() - a.max.x(), a.min.x() - b.max.x(), b.min.y() - a.max.y(), a.min.y() - b.max.y()});
  EXPECT_GE(gap, st.letter_gap - 1e-7);
  for (int g = 0; g < 2; ++g) expect_valid(layout.groups[g], tasks[g], st);

  // Any separated placement bounds the optimum from above: scan both squares at scale 1 on the
  // starts' centroids, pushed apart along each axis.
  double sampled = std::numeric_limits<double>::infinity();
  for (double shift = 0; shift <= 12; shift += 0.01) {
    for (int dir = 0; dir < 4; ++dir) {
      const Vec2 unit = dir == 0   ? Vec2(1, 0)
                        : dir == 1 ? Vec2(-1, 0)
                        : dir == 2 ? Vec2(0, 1)
                                   : Vec2(0, -1);
      // Both squares at scale 1 (alpha_min), centred on the starts' centroids, pushed apart.
      double cost = 0;
      for (int g = 0; g < 2; ++g) {
        Vec2 mean(0, 0);
        for (const auto& p : tasks[g].starts) mean += p;
        mean /= 4;
        const Vec2 centre = mean + (g ? 0.5 : -0.5) * shift * unit;
        const PlacedPattern base = optimal_pattern(tasks[g], st);
        for (int i = 0; i < 4; ++i) {
          const Vec2 goal = tasks[g].pattern[base.point_of_robot[i]] - Vec2(0.5, 0.5) + centre;
          cost += (goal - tasks[g].starts[i]).squaredNorm();
        }
      }
      if (shift >= 1 + st.letter_gap) sampled = std::min(sampled, cost);
    }
  }
  EXPECT_LE(layout.cost, sampled + 1e-9);
}

TEST(PlacePatterns, ReadingOrderWhenItCostsLittle) {
  PatternSettings st;
  st.workspace = {{0, 0}, {40, 20}};
  st.radius = 0.5;
  st.letter_gap = 2;
  st.reading_order_tolerance = 10;
  // Group 0's robots on the right, group 1's on the left: reading order costs something.
  std::vector<GroupTask> tasks(2);
  for (int g = 0; g < 2; ++g) {
    for (int i = 0; i < 3; ++i) {
      tasks[g].starts.emplace_back((g ? 17 : 23) + (i == 0 ? -2 : i == 1 ? 2 : 0), 10 + 3 * i);
      tasks[g].pattern.emplace_back(0, i);
    }
  }
  st.reading_order_tolerance = 0;
  const Layout unordered = place_patterns(tasks, st);
  EXPECT_NE(unordered.rule, LayoutRule::kReadingOrder);
  st.reading_order_tolerance = 10;
  Layout layout = place_patterns(tasks, st);
  EXPECT_EQ(layout.rule, LayoutRule::kReadingOrder);
  EXPECT_GT(layout.cost, unordered.cost);
  EXPECT_LE(layout.cost, 11 * unordered.cost);
  EXPECT_LT(bounding_box(layout.groups[0].goals).max.x() + st.letter_gap - 1e-7,
            bounding_box(layout.groups[1].goals).min.x() + 1e-6);
}

namespace {

// `count` groups of a 4-point unit square whose starts all crowd the middle of a 60 x 60
// workspace, so that every group's own optimum lands on the others'.
std::vector<GroupTask> crowded_squares(int count, Rng& rng) {
  std::vector<GroupTask> tasks(static_cast<std::size_t>(count));
  for (int g = 0; g < count; ++g) {
    tasks[g].label = "G" + std::to_string(g);
    for (int i = 0; i < 4; ++i) {
      tasks[g].starts.emplace_back(30 + rng.uniform(-6, 6), 30 + rng.uniform(-6, 6));
      tasks[g].pattern.emplace_back(i % 2, i / 2);
    }
  }
  return tasks;
}

// The workspace crowded_squares fills.
PatternSettings crowded_world() {
  PatternSettings st;
  st.workspace = {{0, 0}, {60, 60}};
  st.radius = 0.25;
  st.letter_gap = 1;
  return st;
}

void expect_apart(const Layout& layout, double gap) {
  for (std::size_t a = 0; a < layout.groups.size(); ++a)
    for (std::size_t b = a + 1; b < layout.groups.size(); ++b) {
      const Box p = bounding_box(layout.groups[a].goals), q = bounding_box(layout.groups[b].goals);
      EXPECT_GE(std::max({q.min.x() - p.max.x(), p.min.x() - q.max.x(), q.min.y() - p.max.y(),
                          p.min.y() - q.max.y()}),
                gap - 1e-7)
          << a << " " << b;
    }
}

}  // namespace

TEST(PlacePatterns, ALargeCrowdedComponentGetsAValidLayoutAndABound) {
  // More groups in one conflict than the exact search takes: the heuristic layout must keep
  // every rule, cost no less than its bound, the bound no less than the groups' own optima,
  // and no more than the greedy placement it may start from.
  PatternSettings st = crowded_world();
  Rng rng(41);
  const auto tasks = crowded_squares(kExactComponentGroups + 6, rng);
  double own = 0;
  for (const auto& t : tasks) own += optimal_pattern(t, st).cost;
  const Layout layout = place_patterns(tasks, st);
  EXPECT_EQ(layout.largest_component, static_cast<int>(tasks.size()));
  for (std::size_t g = 0; g < tasks.size(); ++g) expect_valid(layout.groups[g], tasks[g], st);
  expect_apart(layout, st.letter_gap);
  EXPECT_FALSE(layout.proven_optimal);
  EXPECT_NEAR(layout.lower_bound, own, 1e-9 * own);
  EXPECT_LE(layout.lower_bound, layout.cost);
  if (layout.greedy_cost > 0) {
    EXPECT_LE(layout.cost, layout.greedy_cost + 1e-9);
  }
}

TEST(PlacePatterns, ProvenLayoutsReportTheirCostAsTheBound) {
  PatternSettings st = crowded_world();
  Rng rng(42);
  const auto tasks = crowded_squares(3, rng);
  const Layout layout = place_patterns(tasks, st);
  EXPECT_TRUE(layout.proven_optimal);
  EXPECT_EQ(layout.lower_bound, layout.cost);
  expect_apart(layout, st.letter_gap);
}

TEST(PlacePatterns, TheTimeLimitEndsTheSearch) {
  // A conflict the exact search takes long over, with almost no time: it must end at once,
  // with a valid layout and a bound, or with an error naming the limit.
  PatternSettings st = crowded_world();
  st.time_limit = 0.05;
  Rng rng(43);
  const auto tasks = crowded_squares(kExactComponentGroups, rng);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    const Layout layout = place_patterns(tasks, st);
    expect_apart(layout, st.letter_gap);
    EXPECT_LE(layout.lower_bound, layout.cost + 1e-9);
  } catch (const InfeasibleError& e) {
    EXPECT_NE(std::string(e.what()).find("solver.time_limit"), std::string::npos) << e.what();
  }
  // The limit plus the heuristic's last QP: far below what the search would take.
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
            5.0 * kSlowdown);
}

TEST(PlacePatterns, TheTimeLimitEndsTheHeuristicToo) {
  // A conflict far too large for the exact search, with one second: the heuristic stops
  // between its QPs when the limit passes (a layout, or an error naming the limit).
  PatternSettings st = crowded_world();
  st.time_limit = 1;
  Rng rng(44);
  const auto tasks = crowded_squares(120, rng);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    const Layout layout = place_patterns(tasks, st);
    expect_apart(layout, st.letter_gap);
  } catch (const InfeasibleError& e) {
    EXPECT_NE(std::string(e.what()).find("solver.time_limit"), std::string::npos) << e.what();
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
            4.0 * kSlowdown);
}

TEST(PlacePatterns, LettersFillingTheWorkspaceAreSolvedAsOneProvenSet) {
  // Six squares that cover more than half of a small workspace even at their least scale:
  // solved as one set from the start, to a proven optimum that keeps every rule.
  PatternSettings st = crowded_world();
  st.workspace = {{28, 28}, {32.5, 32.5}};
  Rng rng(45);
  const auto tasks = crowded_squares(6, rng);
  const Layout layout = place_patterns(tasks, st);
  EXPECT_EQ(layout.largest_component, 6);
  EXPECT_TRUE(layout.proven_optimal);
  for (std::size_t g = 0; g < tasks.size(); ++g) expect_valid(layout.groups[g], tasks[g], st);
  expect_apart(layout, st.letter_gap);
  double own = 0;
  for (const auto& t : tasks) own += optimal_pattern(t, st).cost;
  EXPECT_GE(layout.cost, own - 1e-9);
}

TEST(PlacePatterns, ATightSetStoppedNearItsEndRoundsItsOpenNodes) {
  // The squares among obstacles again, the search stopped by a node limit at fractions of the
  // nodes its proof takes: the open nodes' relaxations rounded (each disjunction fixed to its
  // nearest option) give valid layouts, near the optimum when stopped late.
  PatternSettings st = crowded_world();
  st.workspace = {{28, 28}, {32.5, 32.5}};
  st.obstacles = {{{30.2, 30.2}, 0.1}, {{29, 31.8}, 0.1}};
  Rng rng(45);
  const auto tasks = crowded_squares(6, rng);
  const Layout full = place_patterns(tasks, st);
  ASSERT_TRUE(full.proven_optimal);
  long nodes = 0;
  for (const auto& g : full.groups) nodes = std::max(nodes, g.nodes);
  // (Below a fifth of the nodes the letters' own searches stop too; without the rounding, the
  // layout at 30 % costs 18 % more than the optimum.)
  for (double part : {0.2, 0.3, 0.4}) {
    SCOPED_TRACE(part);
    st.max_nodes = static_cast<long>(part * static_cast<double>(nodes));
    const Layout layout = place_patterns(tasks, st);
    EXPECT_FALSE(layout.proven_optimal);
    for (std::size_t g = 0; g < tasks.size(); ++g) expect_valid(layout.groups[g], tasks[g], st);
    expect_apart(layout, st.letter_gap);
    EXPECT_LE(layout.lower_bound, full.cost + 1e-9);
    EXPECT_GE(layout.cost, full.cost - 1e-9);
    if (part >= 0.3) {
      EXPECT_LE(layout.cost, 1.001 * full.cost);
    }
  }
}

TEST(PlacePatterns, ATightSetStoppedByANodeLimitStillGetsAValidLayout) {
  // The squares of the test above among two obstacles, with the exact search cut off at 20
  // nodes: the heuristics' layout keeps every rule and reports a bound below its cost.
  PatternSettings st = crowded_world();
  st.workspace = {{28, 28}, {32.5, 32.5}};
  st.obstacles = {{{30.2, 30.2}, 0.1}, {{29, 31.8}, 0.1}};
  st.max_nodes = 20;
  Rng rng(45);
  const auto tasks = crowded_squares(6, rng);
  const Layout layout = place_patterns(tasks, st);
  EXPECT_FALSE(layout.proven_optimal);
  EXPECT_LE(layout.lower_bound, layout.cost);
  for (std::size_t g = 0; g < tasks.size(); ++g) expect_valid(layout.groups[g], tasks[g], st);
  expect_apart(layout, st.letter_gap);
}
