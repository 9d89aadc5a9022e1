#include "swarmform/pattern.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <future>
#include <limits>
#include <map>
#include <numbers>
#include <numeric>
#include <optional>
#include <thread>

#include "swarmform/assignment.hpp"
#include "swarmform/error.hpp"
#include "swarmform/parallel.hpp"
#include "swarmform/qp.hpp"

namespace swarmform {

PatternSettings PatternSettings::from(const Scenario& s) {
  PatternSettings p;
  p.workspace = s.workspace;
  p.radius = s.robots.radius;
  p.avoid_radius = s.robots.radius * (1 + s.controller.safety_margin);
  p.obstacles = s.obstacles;
  p.obstacle_model = s.solver.obstacle_model;
  p.max_nodes = s.solver.max_nodes;
  p.time_limit = s.solver.time_limit;
  p.letter_gap = s.solver.letter_gap > 0 ? s.solver.letter_gap : 4 * s.robots.radius;
  p.reading_order_tolerance = s.solver.reading_order_tolerance;
  return p;
}

const char* to_string(LayoutRule rule) {
  switch (rule) {
    case LayoutRule::kIndependent:
      return "independent";
    case LayoutRule::kSeparated:
      return "separated";
    case LayoutRule::kReadingOrder:
      return "reading-order";
  }
  return "?";
}

namespace {

// A group after the assignment step, in the centred parametrisation q_j = alpha s'_j + c with
// s' = S - mean(S): the objective (13) is then A'(alpha - alpha0)^2 + N|c - c0|^2 + const.
struct GroupModel {
  const GroupTask* task;
  std::vector<int> point_of_robot;
  Points centred;  // S - mean(S)
  Vec2 mean{0, 0};
  double spread = 0;  // A' = sum |s'|^2
  double alpha0 = 0, constant = 0, alpha_min = 0;
  Vec2 c0{0, 0};
  Box extent;  // of the centred pattern
};

// From this many points, the pattern's assignment starts from auction prices.
constexpr Eigen::Index kAuctionPoints = 400;

GroupModel model_group(const GroupTask& task, const PatternSettings& settings) {
  GroupModel g;
  g.task = &task;
  const auto n = static_cast<Eigen::Index>(task.pattern.size());
  for (const Vec2& s : task.pattern) g.mean += s;
  g.mean /= static_cast<double>(n);
  for (const Vec2& s : task.pattern) g.centred.push_back(s - g.mean);
  // The pseudo-cost (12) -p_i.s'_j is solved as |p_i - (m + l s'_j)|^2 with m the robots' mean
  // and l > 0 matching the two spreads: that is -2 l p_i.s'_j plus terms of i alone and of j
  // alone, so the optimal matching is the same, but the pattern now lies over the robots and
  // JV's start-up phases settle most rows at once (on the pseudo-cost itself, a rank-2 matrix,
  // they settle almost none).
  Vec2 mean_p(0, 0);
  for (const Vec2& p : task.starts) mean_p += p;
  mean_p /= static_cast<double>(n);
  double spread_p = 0, spread_s = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    spread_p += (task.starts[static_cast<std::size_t>(i)] - mean_p).squaredNorm();
    spread_s += g.centred[static_cast<std::size_t>(i)].squaredNorm();
  }
  const double l = spread_s > 0 && spread_p > 0 ? std::sqrt(spread_p / spread_s) : 1.0;
  // One buffer per thread: a 1,000-point pattern's matrix is 8 MB, and a fresh one for each
  // group was faulted in page by page (5 % of planning 16 letters of 1,000).
  thread_local CostMatrix cost;
  cost.resize(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      cost(i, j) = (task.starts[static_cast<std::size_t>(i)] - mean_p -
                    l * g.centred[static_cast<std::size_t>(j)])
                       .squaredNorm();
  // Large patterns: from auction prices (the same optimum, several times faster at 1,000).
  g.point_of_robot =
      (n >= kAuctionPoints ? solve_assignment(cost, auction_prices(cost)) : solve_assignment(cost))
          .row_to_col;

  double correlation = 0, square_sum = 0;
  Vec2 sum{0, 0};
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec2& p = task.starts[static_cast<std::size_t>(i)];
    const Vec2& s =
        g.centred[static_cast<std::size_t>(g.point_of_robot[static_cast<std::size_t>(i)])];
    correlation += p.dot(s);
    square_sum += p.squaredNorm();
    sum += p;
    g.spread += s.squaredNorm();
  }
  g.c0 = sum / static_cast<double>(n);
  // A one-point pattern has no scale: pin alpha near 1 with a unit weight (it moves no goal).
  if (g.spread == 0) {
    g.alpha0 = 1;
    g.constant = square_sum - static_cast<double>(n) * g.c0.squaredNorm();
  } else {
    g.alpha0 = correlation / g.spread;
    g.constant =
        square_sum - g.spread * g.alpha0 * g.alpha0 - static_cast<double>(n) * g.c0.squaredNorm();
  }
  const double closest = min_pairwise_distance(task.pattern);
  if (!(closest > 0))
    throw InfeasibleError(fmt::format("pattern {} has two points at the same place", task.label));
  g.alpha_min = std::isfinite(closest) ? 2 * settings.avoid() / closest : 0;
  g.extent = bounding_box(g.centred);
  return g;
}

// Variables of group k in the joint vector: alpha, cx, cy.
Eigen::Index var(std::size_t group, int which) {
  return static_cast<Eigen::Index>(3 * group) + which;
}

LinearConstraint constraint(Eigen::Index n,
                            std::initializer_list<std::pair<Eigen::Index, double>> terms,
                            double rhs) {
  LinearConstraint c;
  for (const auto& [i, v] : terms) {
    if (i < 0 || i >= n) throw std::logic_error("a constraint's variable is out of range");
    c.a.add(i, v);
  }
  c.b = rhs;
  return c;
}

struct JointProblem {
  DiagonalQp qp;
  std::vector<Disjunction> disjunctions;
  std::vector<DisjunctionBlock> blocks;  // a group's points against one obstacle
};

// The four ways the points of group k in `extent` (centred pattern units) keep `gap` clear of
// the fixed box `box`.
Disjunction clear_of(Eigen::Index n, const Box& extent, std::size_t k, const Box& box, double gap) {
  Disjunction d;
  for (int axis = 0; axis < 2; ++axis) {
    const Eigen::Index a = var(k, 0), c = var(k, 1 + axis);
    d.options.push_back(constraint(n, {{a, -extent.max(axis)}, {c, -1}}, gap - box.min(axis)));
    d.options.push_back(constraint(n, {{a, extent.min(axis)}, {c, 1}}, box.max(axis) + gap));
  }
  return d;
}
Disjunction clear_of(Eigen::Index n, const GroupModel& g, std::size_t k, const Box& box,
                     double gap) {
  return clear_of(n, g.extent, k, box, gap);
}

// From this share of the workspace covered by the letters at their least scale, a conflict
// among them is solved with every letter at once (place_patterns), and the packing heuristic
// runs before the exact search (solve_component).
constexpr double kOneSetFill = 0.5;

// The letters' boxes at their least scale, each with the gap added, cover this share of the
// workspace or more.
bool tight(const std::vector<GroupModel>& groups, const PatternSettings& settings) {
  double area = 0;
  for (const auto& g : groups) {
    const Vec2 size = g.alpha_min * g.extent.size() + Vec2::Constant(settings.letter_gap);
    area += size.x() * size.y();
  }
  return area >= kOneSetFill * settings.workspace.size().prod();
}

// Points per block of obstacle disjunctions inside a letter's (consecutive glyph points lie
// close together, so a letter around an obstacle checks only the runs near it).
constexpr std::size_t kPointsPerBlock = 10;

// The outward normals of the edges of the regular polygon with `sides` sides that the obstacle
// model circumscribes about a disk (docs/method.md 2).
std::vector<Vec2> edge_normals(int sides) {
  std::vector<Vec2> normals;
  for (int e = 0; e < sides; ++e) {
    const double angle = 2 * std::numbers::pi * e / sides;
    normals.emplace_back(std::cos(angle), std::sin(angle));
  }
  return normals;
}

const std::vector<Disk> kNoObstacles;

// Objective, separation bound (17), workspace (18) and obstacle disjunctions (16) for the given
// groups in one joint vector.

JointProblem build(const std::vector<GroupModel>& groups, const PatternSettings& settings,
                   bool obstacles = true) {
  const auto n = static_cast<Eigen::Index>(3 * groups.size());
  JointProblem jp;
  jp.qp.weight.resize(n);
  jp.qp.target.resize(n);
  std::size_t points = 0;
  for (const auto& g : groups) points += g.centred.size();
  jp.disjunctions.reserve(obstacles ? points * settings.obstacles.size() : 0);
  const double r = settings.radius;
  const Box& ws = settings.workspace;
  const int sides = settings.obstacle_model.sides;
  const std::vector<Vec2> normals = edge_normals(sides);
  // Half the sides of the polygon's bounding box for a reach of 1: its vertices are at the
  // angles half way between the edge normals.
  Vec2 unit_half(0, 0);
  for (int e = 0; e < sides; ++e) {
    const double angle = std::numbers::pi * (2 * e + 1) / sides;
    unit_half = unit_half.cwiseMax(Vec2(std::abs(std::cos(angle)), std::abs(std::sin(angle))));
  }
  unit_half /= std::cos(std::numbers::pi / sides);
  for (std::size_t k = 0; k < groups.size(); ++k) {
    const GroupModel& g = groups[k];
    const double count = static_cast<double>(g.centred.size());
    const Eigen::Index a = var(k, 0), cx = var(k, 1), cy = var(k, 2);
    jp.qp.weight(a) = g.spread > 0 ? g.spread : 1;
    jp.qp.weight(cx) = jp.qp.weight(cy) = count;
    jp.qp.target(a) = g.alpha0;
    jp.qp.target(cx) = g.c0.x();
    jp.qp.target(cy) = g.c0.y();
    jp.qp.constant += g.constant;
    auto& cs = jp.qp.constraints;
    cs.push_back(constraint(n, {{a, 1}}, g.alpha_min));
    cs.push_back(constraint(n, {{a, g.extent.min.x()}, {cx, 1}}, ws.min.x() + r));
    cs.push_back(constraint(n, {{a, -g.extent.max.x()}, {cx, -1}}, -(ws.max.x() - r)));
    cs.push_back(constraint(n, {{a, g.extent.min.y()}, {cy, 1}}, ws.min.y() + r));
    cs.push_back(constraint(n, {{a, -g.extent.max.y()}, {cy, -1}}, -(ws.max.y() - r)));
    for (const Disk& o : obstacles ? settings.obstacles : kNoObstacles) {
      // Outside the regular polygon circumscribed about the disk of radius r + r_o: on the far
      // side of at least one edge. sides == 4 is the paper's square (16).
      const double reach = settings.avoid() + o.radius;
      // Guards of blocks: points whose box is clear of the polygon's bounding box are outside
      // it.
      const Vec2 half = reach * unit_half;
      const Box around{o.center - half, o.center + half};
      const std::size_t first = jp.disjunctions.size(), count = g.centred.size();
      if (count > 0)
        jp.blocks.push_back({first, first + count, clear_of(n, g, k, around, 0).options});
      for (std::size_t i = 0; count > kPointsPerBlock && i < count; i += kPointsPerBlock) {
        const std::size_t end = std::min(count, i + kPointsPerBlock);
        const Box run =
            bounding_box(std::vector<Vec2>(g.centred.begin() + i, g.centred.begin() + end));
        jp.blocks.push_back({first + i, first + end, clear_of(n, run, k, around, 0).options});
      }
      for (const Vec2& s : g.centred) {
        Disjunction d;
        d.options.reserve(normals.size());
        for (const Vec2& normal : normals)
          d.options.push_back(constraint(n,
                                         {{a, normal.dot(s)}, {cx, normal.x()}, {cy, normal.y()}},
                                         reach + normal.dot(o.center)));
        jp.disjunctions.push_back(std::move(d));
      }
    }
  }
  return jp;
}

// Group `left`'s goal box ends at least `gap` before group `right`'s begins, along `axis`.
LinearConstraint before(Eigen::Index n, const std::vector<GroupModel>& groups, std::size_t left,
                        std::size_t right, int axis, double gap) {
  return constraint(n,
                    {{var(right, 0), groups[right].extent.min(axis)},
                     {var(right, 1 + axis), 1},
                     {var(left, 0), -groups[left].extent.max(axis)},
                     {var(left, 1 + axis), -1}},
                    gap);
}

PlacedPattern place(const GroupModel& g, const Eigen::VectorXd& x, std::size_t k,
                    const MiqpResult& r) {
  PlacedPattern p;
  p.point_of_robot = g.point_of_robot;
  p.alpha = x(var(k, 0));
  const Vec2 centre(x(var(k, 1)), x(var(k, 2)));
  p.offset = centre - p.alpha * g.mean;
  for (std::size_t i = 0; i < g.point_of_robot.size(); ++i) {
    const Vec2 goal =
        p.alpha * g.task->pattern[static_cast<std::size_t>(g.point_of_robot[i])] + p.offset;
    p.goals.push_back(goal);
    p.cost += (goal - g.task->starts[i]).squaredNorm();
  }
  p.proven_optimal = r.proven_optimal;
  p.nodes = r.nodes;
  return p;
}

using Clock = std::chrono::steady_clock;

MiqpLimits limits_of(const PatternSettings& settings, Clock::time_point deadline) {
  return MiqpLimits{settings.max_nodes, deadline};
}

// When a search that starts now must end: solver.time_limit from now.
Clock::time_point deadline_of(const PatternSettings& settings) {
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(
                            std::chrono::duration<double>(settings.time_limit));
}

// The limit that stopped a search without a feasible placement, for the message.
std::string limit_reached(const MiqpResult& r, const PatternSettings& settings) {
  if (r.time_limit_reached) return fmt::format("solver.time_limit = {:g} s", settings.time_limit);
  if (r.memory_limit_reached)
    return fmt::format(
        "its memory bound ({} MiB of open nodes; a lower solver.max_nodes or "
        "solver.time_limit ends it sooner)",
        MiqpLimits{}.max_open_bytes >> 20);
  return fmt::format("solver.max_nodes = {}", settings.max_nodes);
}

struct JointResult {
  std::vector<PlacedPattern> placed;  // empty: nothing feasible found
  MiqpResult miqp;
};

JointResult solve_joint(const std::vector<GroupModel>& groups, const JointProblem& jp,
                        const MiqpLimits& limits) {
  JointResult out;
  out.miqp = solve_miqp(jp.qp, jp.disjunctions, limits, jp.blocks);
  if (out.miqp.feasible)
    for (std::size_t k = 0; k < groups.size(); ++k)
      out.placed.push_back(place(groups[k], out.miqp.solution.x, k, out.miqp));
  return out;
}

// The four ways group `left` and group `right` of a joint problem can keep `gap` apart.
Disjunction apart(Eigen::Index n, const std::vector<GroupModel>& groups, std::size_t a,
                  std::size_t b, double gap) {
  Disjunction d;
  for (int axis = 0; axis < 2; ++axis) {
    d.options.push_back(before(n, groups, a, b, axis, gap));
    d.options.push_back(before(n, groups, b, a, axis, gap));
  }
  return d;
}

double gap_between(const Box& a, const Box& b) {
  const Vec2 gap = (b.min - a.max).cwiseMax(a.min - b.max);
  return std::max(gap.x(), gap.y());
}

bool in_reading_order(const std::vector<PlacedPattern>& placed, double letter_gap) {
  for (std::size_t i = 0; i + 1 < placed.size(); ++i)
    if (bounding_box(placed[i + 1].goals).min.x() - bounding_box(placed[i].goals).max.x() <
        letter_gap - 1e-7)
      return false;
  return true;
}

double total_cost(const std::vector<PlacedPattern>& placed) {
  double sum = 0;
  for (const auto& p : placed) sum += p.cost;
  return sum;
}
double total_cost(const std::vector<PlacedPattern>& placed, const std::vector<std::size_t>& of) {
  double sum = 0;
  for (std::size_t k : of) sum += placed[k].cost;
  return sum;
}

PlacedPattern optimal_of(const GroupModel& model, const PatternSettings& settings,
                         Clock::time_point deadline) {
  const std::vector<GroupModel> groups{model};
  const JointResult r = solve_joint(groups, build(groups, settings), limits_of(settings, deadline));
  if (r.placed.empty() && r.miqp.limited())
    throw InfeasibleError(fmt::format(
        "the pattern search for {} reached {} before it found a feasible placement; raise it",
        model.task->label, limit_reached(r.miqp, settings)));
  if (r.placed.empty())
    throw InfeasibleError(fmt::format(
        "pattern {} cannot fit: with {} robots of radius {} it needs a scale of at least {:.4g}, "
        "and no such placement keeps every goal inside the workspace and clear of the obstacles",
        model.task->label, model.task->pattern.size(), settings.radius, model.alpha_min));
  PlacedPattern p = r.placed[0];
  p.lower_bound = r.miqp.lower_bound;
  return p;
}

// The joint vector of placed groups: alpha and the centre of each.
Eigen::VectorXd joint_x(const std::vector<GroupModel>& groups,
                        const std::vector<PlacedPattern>& placed) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(3 * groups.size()));
  for (std::size_t k = 0; k < groups.size(); ++k) {
    const Vec2 centre = placed[k].offset + placed[k].alpha * groups[k].mean;
    x(var(k, 0)) = placed[k].alpha;
    x(var(k, 1)) = centre.x();
    x(var(k, 2)) = centre.y();
  }
  return x;
}

// How far x is inside the half-plane of c (negative: outside), in workspace units.
double slack(const LinearConstraint& c, const Eigen::VectorXd& x) {
  const double norm = c.a.norm();
  return norm > 0 ? (c.a.dot(x) - c.b) / norm : -c.b;
}

// Greedy sequential placement: each group in turn at its best placement clear of the groups
// placed before it. Empty if a group finds no room. With `area` > 0 no group's goal box may
// cover more than that (unless its least scale does): early letters then leave room for the
// later ones.
// `order` (default: index order) is the order of placement; `failed` gets the position in it
// of the group that found no room.
std::vector<PlacedPattern> greedy(const std::vector<GroupModel>& groups,
                                  const PatternSettings& settings, Clock::time_point deadline,
                                  double area = 0, std::vector<std::size_t> order = {},
                                  std::size_t* failed = nullptr) {
  if (order.empty())
    for (std::size_t k = 0; k < groups.size(); ++k) order.push_back(k);
  std::vector<PlacedPattern> placed(groups.size());
  std::vector<Box> boxes;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const GroupModel& g = groups[order[i]];
    const std::vector<GroupModel> one{g};
    JointProblem jp = build(one, settings);
    const Vec2 size = g.extent.size();
    const double unit_area = std::max(size.x() * size.y(), 0.1 * size.squaredNorm());
    if (area > 0 && unit_area > 0) {
      const double cap = std::max(g.alpha_min, std::sqrt(area / unit_area));
      jp.qp.constraints.push_back(constraint(3, {{var(0, 0), -1}}, -cap));
    }
    for (const Box& b : boxes) jp.disjunctions.push_back(clear_of(3, g, 0, b, settings.letter_gap));
    const JointResult r = solve_joint(one, jp, limits_of(settings, deadline));
    if (r.placed.empty()) {
      if (failed) *failed = i;
      return {};
    }
    placed[order[i]] = r.placed[0];
    boxes.push_back(bounding_box(r.placed[0].goals));
  }
  return placed;
}

// Greedy placements in changing orders: a group that found no room is placed first next time
// (at most once per group, within the deadline). Empty if none fits them all.
std::vector<PlacedPattern> greedy_reordered(const std::vector<GroupModel>& groups,
                                            const PatternSettings& settings,
                                            Clock::time_point deadline, double area) {
  std::vector<std::size_t> order(groups.size());
  std::iota(order.begin(), order.end(), 0);
  for (std::size_t attempt = 0; attempt < groups.size() && Clock::now() < deadline; ++attempt) {
    std::size_t failed = 0;
    auto placed = greedy(groups, settings, deadline, area, order, &failed);
    if (!placed.empty()) return placed;
    const std::size_t k = order[failed];
    order.erase(order.begin() + static_cast<std::ptrdiff_t>(failed));
    order.insert(order.begin(), k);
  }
  return {};
}

// The joint QP with every disjunction fixed to the option x satisfies best (or breaks least):
// convex, and feasible for x if x satisfies the disjunctions. Options farther than `near` from
// binding are left out, and added back only if the optimum breaks them.
std::optional<QpSolution> fixed_choice_qp(const JointProblem& jp, const Eigen::VectorXd& x,
                                          double near, Clock::time_point deadline) {
  std::vector<const LinearConstraint*> chosen(jp.disjunctions.size(), nullptr);
  std::vector<char> used(jp.disjunctions.size(), 0);
  for (std::size_t d = 0; d < jp.disjunctions.size(); ++d) {
    double best = -std::numeric_limits<double>::infinity();
    for (const auto& o : jp.disjunctions[d].options)
      if (const double sl = slack(o, x); sl > best) best = sl, chosen[d] = &o;
    used[d] = best < near;
  }
  while (true) {
    if (Clock::now() >= deadline) return std::nullopt;  // the time limit: give up, no layout
    std::vector<const LinearConstraint*> extra;
    for (std::size_t d = 0; d < chosen.size(); ++d)
      if (used[d]) extra.push_back(chosen[d]);
    auto sol = solve_qp(jp.qp, extra, deadline);
    if (!sol) return sol;
    bool complete = true;
    for (std::size_t d = 0; d < chosen.size(); ++d)
      if (!used[d] && slack(*chosen[d], sol->x) < -kFeasibilityTolerance)
        used[d] = 1, complete = false;
    if (complete) return sol;
  }
}

// Options within this of binding are kept in fixed_choice_qp: two letter sizes.
double near_of(const std::vector<GroupModel>& groups, const Eigen::VectorXd& x) {
  double near = 0;
  for (std::size_t k = 0; k < groups.size(); ++k)
    near = std::max(near, 2 * groups[k].extent.size().norm() * x(var(k, 0)));
  return near;
}

std::vector<PlacedPattern> placements(const std::vector<GroupModel>& groups,
                                      const Eigen::VectorXd& x) {
  const MiqpResult unproven;
  std::vector<PlacedPattern> placed;
  for (std::size_t k = 0; k < groups.size(); ++k)
    placed.push_back(place(groups[k], x, k, unproven));
  return placed;
}

// A layout with the relative position of every two letters taken from `start` (each
// disjunction fixed to the option `start` comes closest to): one convex QP. Empty if those
// choices leave no room.
std::vector<PlacedPattern> arranged(const std::vector<GroupModel>& groups, const JointProblem& jp,
                                    const std::vector<PlacedPattern>& start,
                                    Clock::time_point deadline) {
  const Eigen::VectorXd x = joint_x(groups, start);
  const auto sol = fixed_choice_qp(jp, x, near_of(groups, x), deadline);
  if (!sol) return {};
  return placements(groups, sol->x);
}

// How `packed` orders the letters and picks a corner.
enum class PackOrder { kByStartY, kTallest, kWidest, kLargest };
enum class PackCorner { kBottomLeft, kLeftBottom, kNearest };

// Every letter at its least scale, packed around the obstacles in the given order, each at the
// free corner lowest then leftmost, leftmost then lowest (both with a slight pull toward its
// own place in `start`), or nearest its own place; then the fixed-choice QP from there: a layout
// where a greedy placement finds no room. A letter may surround an obstacle if each of its points
// is outside the obstacle's polygon. The packed letters keep every rule, so the QP is feasible.
// Empty if the letters do not fit.
std::vector<PlacedPattern> packed(const std::vector<GroupModel>& groups, const JointProblem& jp,
                                  const std::vector<PlacedPattern>& start,
                                  const PatternSettings& settings, PackOrder order_by,
                                  PackCorner corner_by, Clock::time_point deadline) {
  const double r = settings.radius, gap = settings.letter_gap;
  const Box& ws = settings.workspace;
  const double left = ws.min.x() + r, right = ws.max.x() - r;
  const double bottom = ws.min.y() + r, top = ws.max.y() - r;
  const Eigen::VectorXd at = joint_x(groups, start);
  auto size = [&](std::size_t k) { return Vec2(groups[k].alpha_min * groups[k].extent.size()); };
  std::vector<std::size_t> order(groups.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    switch (order_by) {
      case PackOrder::kByStartY:
        return at(var(a, 2)) < at(var(b, 2));
      case PackOrder::kTallest:
        return size(a).y() > size(b).y();
      case PackOrder::kWidest:
        return size(a).x() > size(b).x();
      case PackOrder::kLargest:
        return size(a).prod() > size(b).prod();
    }
    return false;
  });
  // Each obstacle's polygon: its edges' normals, its reach, and a square that holds it.
  const int sides = settings.obstacle_model.sides;
  const std::vector<Vec2> normals = edge_normals(sides);
  std::vector<Box> blocked;
  const double corner_reach = 1 / std::cos(std::numbers::pi / sides);
  for (const Disk& o : settings.obstacles) {
    const double half = (settings.avoid() + o.radius) * corner_reach + 1e-9;
    blocked.push_back({o.center - Vec2(half, half), o.center + Vec2(half, half)});
  }
  // Every point of letter k with its box's lower left corner at `c` outside the polygon of
  // obstacle o (with a margin for rounding).
  auto clear_of_obstacle = [&](std::size_t k, const Vec2& c, std::size_t o) {
    const GroupModel& g = groups[k];
    const Vec2 centre = c - g.alpha_min * g.extent.min;
    const Disk& d = settings.obstacles[o];
    const double reach = settings.avoid() + d.radius + 1e-7;
    for (const Vec2& s : g.centred) {
      const Vec2 q = centre + g.alpha_min * s - d.center;
      bool outside = false;
      for (const Vec2& n : normals) outside = outside || n.dot(q) >= reach;
      if (!outside) return false;
    }
    return true;
  };
  std::vector<Box> letters;
  auto free = [&](std::size_t k, const Box& b) {
    if (b.min.x() < left - 1e-9 || b.max.x() > right + 1e-9 || b.min.y() < bottom - 1e-9 ||
        b.max.y() > top + 1e-9)
      return false;
    for (const Box& l : letters)
      if (gap_between(b, l) < gap) return false;
    for (std::size_t o = 0; o < blocked.size(); ++o)
      if (gap_between(b, blocked[o]) < 0 && !clear_of_obstacle(k, b.min, o)) return false;
    return true;
  };
  Eigen::VectorXd x = at;
  for (std::size_t k : order) {
    const Vec2 s = size(k);
    const Vec2 want(at(var(k, 1)) + groups[k].alpha_min * groups[k].extent.min.x(),
                    at(var(k, 2)) + groups[k].alpha_min * groups[k].extent.min.y());
    std::vector<double> xs{left, std::clamp(want.x(), left, std::max(left, right - s.x()))};
    std::vector<double> ys{bottom, std::clamp(want.y(), bottom, std::max(bottom, top - s.y()))};
    for (const Box& l : letters) {
      xs.push_back(l.max.x() + gap + 1e-9);
      ys.push_back(l.max.y() + gap + 1e-9);
    }
    for (const Box& o : blocked) {
      xs.push_back(o.max.x());
      ys.push_back(o.max.y());
    }
    double best = std::numeric_limits<double>::infinity();
    Vec2 corner;
    for (double y0 : ys)
      for (double x0 : xs) {
        const double score =
            corner_by == PackCorner::kBottomLeft   ? y0 + 1e-3 * std::abs(x0 - want.x())
            : corner_by == PackCorner::kLeftBottom ? x0 + 1e-3 * std::abs(y0 - want.y())
                                                   : (Vec2(x0, y0) - want).squaredNorm();
        if (score >= best) continue;
        const Box b{{x0, y0}, {x0 + s.x(), y0 + s.y()}};
        if (free(k, b)) best = score, corner = b.min;
      }
    if (!std::isfinite(best)) return {};
    letters.push_back({corner, corner + s});
    x(var(k, 0)) = groups[k].alpha_min;
    x(var(k, 1)) = corner.x() - groups[k].alpha_min * groups[k].extent.min.x();
    x(var(k, 2)) = corner.y() - groups[k].alpha_min * groups[k].extent.min.y();
  }
  const auto sol = fixed_choice_qp(jp, x, near_of(groups, x), deadline);
  if (!sol) return {};
  return placements(groups, sol->x);
}

// The cheapest of the packings in every order and with both corner rules, each from its
// fixed-choice QP (empty if none fits).
std::vector<PlacedPattern> best_packed(const std::vector<GroupModel>& groups,
                                       const JointProblem& jp,
                                       const std::vector<PlacedPattern>& start,
                                       const PatternSettings& settings,
                                       Clock::time_point deadline) {
  std::vector<PlacedPattern> best;
  for (PackOrder order :
       {PackOrder::kByStartY, PackOrder::kTallest, PackOrder::kWidest, PackOrder::kLargest})
    for (PackCorner corner :
         {PackCorner::kBottomLeft, PackCorner::kLeftBottom, PackCorner::kNearest}) {
      if (Clock::now() >= deadline) return best;
      auto layout = packed(groups, jp, start, settings, order, corner, deadline);
      if (!layout.empty() && (best.empty() || total_cost(layout) < total_cost(best)))
        best = std::move(layout);
    }
  return best;
}

// Improves a feasible joint layout: the fixed-choice QP at the layout costs no more, so repeat
// it from its optimum while it gains.
std::vector<PlacedPattern> polish(const std::vector<GroupModel>& groups, const JointProblem& jp,
                                  std::vector<PlacedPattern> placed, Clock::time_point deadline) {
  Eigen::VectorXd x = joint_x(groups, placed);
  double cost = jp.qp.objective(x);
  for (int round = 0; round < 8 && Clock::now() < deadline; ++round) {
    const auto sol = fixed_choice_qp(jp, x, near_of(groups, x), deadline);
    if (!sol || !(sol->objective < cost - 1e-9 * std::abs(cost))) break;
    x = sol->x;
    cost = sol->objective;
  }
  return placements(groups, x);
}

}  // namespace

// A fixed pattern: goals exactly as given, checked against the same constraints.
PlacedPattern fixed_pattern(const GroupModel& g, const PatternSettings& settings) {
  const GroupTask& t = *g.task;
  PlacedPattern p;
  if (t.keep_order) {
    for (std::size_t i = 0; i < t.pattern.size(); ++i)
      p.point_of_robot.push_back(static_cast<int>(i));
  } else {
    p.point_of_robot = g.point_of_robot;
  }
  const double r = settings.radius;
  const Box& ws = settings.workspace;
  for (std::size_t i = 0; i < t.starts.size(); ++i) {
    const Vec2 goal = t.pattern[static_cast<std::size_t>(p.point_of_robot[i])];
    const bool inside = goal.x() >= ws.min.x() + r && goal.x() <= ws.max.x() - r &&
                        goal.y() >= ws.min.y() + r && goal.y() <= ws.max.y() - r;
    if (!inside)
      throw InfeasibleError(fmt::format(
          "fixed pattern {}: point ({}, {}) is not inside the workspace by the robot radius",
          t.label, goal.x(), goal.y()));
    for (const Disk& o : settings.obstacles)
      if ((goal - o.center).norm() < settings.avoid() + o.radius)
        throw InfeasibleError(fmt::format("fixed pattern {}: point ({}, {}) overlaps an obstacle",
                                          t.label, goal.x(), goal.y()));
    p.goals.push_back(goal);
    p.cost += (goal - t.starts[i]).squaredNorm();
  }
  if (min_pairwise_distance(t.pattern) < 2 * settings.avoid())
    throw InfeasibleError(fmt::format(
        "fixed pattern {}: two points are closer than 2 * radius * (1 + controller.safety_margin)",
        t.label));
  return p;
}

PlacedPattern optimal_pattern(const GroupTask& task, const PatternSettings& settings) {
  const GroupModel g = model_group(task, settings);
  if (task.fixed) return fixed_pattern(g, settings);
  return optimal_of(g, settings, deadline_of(settings));
}

namespace {

// One conflict component solved jointly: exact when it is small enough and the limits allow,
// else the greedy layout polished, with the bound that the groups' own optima give.
struct ComponentResult {
  std::vector<PlacedPattern> placed;
  double lower_bound = 0;
  bool proven = false;
  bool heuristic = false;  // the layout is the heuristic's
  double greedy_cost = 0;  // then: the greedy placement's cost, 0 if it found no room
};

ComponentResult solve_component(const std::vector<GroupModel>& sub,
                                const std::vector<PlacedPattern>& current,
                                const std::vector<double>& own_bounds,
                                const PatternSettings& settings, Clock::time_point deadline) {
  const auto m = static_cast<Eigen::Index>(3 * sub.size());
  JointProblem jp = build(sub, settings);
  for (std::size_t a = 0; a < sub.size(); ++a)
    for (std::size_t b = a + 1; b < sub.size(); ++b)
      jp.disjunctions.push_back(apart(m, sub, a, b, settings.letter_gap));
  ComponentResult out;
  for (double b : own_bounds) out.lower_bound += b;
  std::string limit;
  std::vector<PlacedPattern> exact;  // the exact search's best, when a limit stopped it
  // Letters this tight, bound for the exact search, get the packings too (tens of
  // milliseconds), so that a search stopped by a short limit still leaves a layout: beside the
  // search on a second core, else after it, when it did not prove its optimum.
  std::vector<PlacedPattern> packing;
  const bool packed_first =
      static_cast<int>(sub.size()) <= kExactComponentGroups && tight(sub, settings);
  std::future<std::vector<PlacedPattern>> packing_done;
  if (packed_first)
    packing_done = std::async(
        std::thread::hardware_concurrency() > 1 ? std::launch::async : std::launch::deferred,
        [&] { return best_packed(sub, jp, current, settings, deadline); });
  if (static_cast<int>(sub.size()) <= kExactComponentGroups) {
    // Half the time left, so that the heuristic has the rest if the tree is too large; most
    // of it for a tight set, whose packings run beside it (the rest polishes their layout).
    const auto now = Clock::now();
    const double share = packed_first ? 0.75 : 0.5;
    JointResult r = solve_joint(
        sub, jp,
        limits_of(settings,
                  now + std::chrono::duration_cast<Clock::duration>(share * (deadline - now))));
    out.lower_bound = std::max(out.lower_bound, r.miqp.lower_bound);
    if (r.miqp.proven_optimal) {
      out.placed = std::move(r.placed);
      out.proven = true;
      return out;
    }
    exact = std::move(r.placed);  // a limit stopped it: the heuristic may do better
    // Its open nodes of least bound, each disjunction fixed to the option it comes closest to:
    // a convex QP. Near the end of a tight search they break few, and this is near the bound.
    for (const Eigen::VectorXd& x : r.miqp.relaxed) {
      if (Clock::now() >= deadline) break;
      if (const auto sol = fixed_choice_qp(jp, x, near_of(sub, x), deadline)) {
        auto rounded = placements(sub, sol->x);
        if (exact.empty() || total_cost(rounded) < total_cost(exact)) exact = std::move(rounded);
      }
    }
    if (!r.miqp.limited())
      throw InfeasibleError(fmt::format(
          "the patterns fit one by one but not together: no placement keeps every two of them "
          "{:.4g} apart inside the workspace",
          settings.letter_gap));
    limit = limit_reached(r.miqp, settings);
  }
  if (packing_done.valid()) packing = packing_done.get();
  // The heuristic: the better of the greedy placement and the arrangement of the letters'
  // current places, then polished.
  std::vector<PlacedPattern> greedy_layout = greedy(sub, settings, deadline);
  if (!greedy_layout.empty()) out.greedy_cost = total_cost(greedy_layout);
  // Where the greedy placement finds no room, the packings first: they take milliseconds,
  // and the greedy retries below may need all the time left.
  if (greedy_layout.empty() && !packed_first)
    packing = best_packed(sub, jp, current, settings, deadline);
  // Letters at their own scale take too much room: cap each at a share of the workspace.
  const double area = settings.workspace.size().x() * settings.workspace.size().y();
  for (double fill : {0.5, 0.3, 0.15}) {
    if (!greedy_layout.empty() || Clock::now() >= deadline) break;
    greedy_layout = greedy_reordered(sub, settings, deadline, fill * area / sub.size());
  }
  std::vector<PlacedPattern> start = arranged(sub, jp, current, deadline);
  auto consider = [&](std::vector<PlacedPattern> other) {
    if (!other.empty() && (start.empty() || total_cost(other) < total_cost(start)))
      start = std::move(other);
  };
  consider(std::move(greedy_layout));
  consider(std::move(exact));
  consider(std::move(packing));
  if (start.empty() && limit.empty() && Clock::now() >= deadline)
    limit = fmt::format("solver.time_limit = {:g} s", settings.time_limit);
  if (start.empty())
    throw InfeasibleError(fmt::format(
        "no layout found that keeps {} letters {:.4g} apart: neither a greedy placement nor the "
        "letters' own arrangement leaves room for all{}",
        sub.size(), settings.letter_gap,
        limit.empty() ? "" : fmt::format(", and the search reached {}", limit)));
  out.placed = polish(sub, jp, std::move(start), deadline);
  out.heuristic = true;
  const double cost = total_cost(out.placed);
  if (out.lower_bound > cost + 1e-9 * std::abs(cost))
    throw std::logic_error(fmt::format(
        "layout search: a bound {} above a layout of cost {} (internal)", out.lower_bound, cost));
  out.lower_bound = std::min(out.lower_bound, cost);  // rounding only
  return out;
}

}  // namespace

Layout place_patterns(const std::vector<GroupTask>& tasks, const PatternSettings& settings) {
  const auto deadline = deadline_of(settings);
  // The groups are independent: large ones are modelled (their assignment) and solved in
  // parallel threads (for small ones a thread costs more than the solve). The first failure in
  // group order is the one reported, whatever the threads.
  std::size_t robots = 0;
  for (const auto& t : tasks) robots += t.starts.size();
  const bool parallel = tasks.size() > 1 && robots >= 200;
  const bool large = std::any_of(tasks.begin(), tasks.end(), [](const GroupTask& t) {
    return static_cast<Eigen::Index>(t.pattern.size()) >= kAuctionPoints;
  });
  std::vector<GroupModel> groups(tasks.size());
  std::vector<std::exception_ptr> failed(tasks.size());
  auto model = [&](std::size_t g) {
    try {
      groups[g] = model_group(tasks[g], settings);
    } catch (...) {
      failed[g] = std::current_exception();
    }
  };
  const int threads = static_cast<int>(
      std::min<std::size_t>(tasks.size(), std::max(1u, std::thread::hardware_concurrency())));
  if (parallel && large && threads > 1) {  // an assignment of 400 points or more: ms each
    ThreadPool pool(threads);
    pool.parallel_for(tasks.size(), model);
  } else {
    for (std::size_t g = 0; g < tasks.size(); ++g) model(g);
  }
  for (const auto& e : failed)
    if (e) std::rethrow_exception(e);
  Layout layout;
  const auto policy = parallel ? std::launch::async : std::launch::deferred;
  std::vector<std::future<PlacedPattern>> solving;
  for (const auto& g : groups)
    solving.push_back(std::async(policy, [&settings, &g, deadline] {
      return g.task->fixed ? fixed_pattern(g, settings) : optimal_of(g, settings, deadline);
    }));
  for (auto& f : solving) layout.groups.push_back(f.get());
  std::vector<double> own_bound;  // each group alone: a bound on its cost in any layout
  for (auto& p : layout.groups) {
    if (p.proven_optimal) p.lower_bound = p.cost;
    own_bound.push_back(p.lower_bound);
  }
  auto finish = [&](Layout& l) {
    l.cost = total_cost(l.groups);
    l.proven_optimal = l.lower_bound >= l.cost - 1e-9 * std::abs(l.cost);
    if (l.proven_optimal) l.lower_bound = l.cost;
  };
  layout.lower_bound = 0;
  for (double b : own_bound) layout.lower_bound += b;
  if (tasks.size() < 2) {
    finish(layout);
    return layout;
  }
  const bool any_fixed =
      std::any_of(tasks.begin(), tasks.end(), [](const GroupTask& t) { return t.fixed; });
  if (any_fixed) {
    // Fixed goals stay where the user put them; they must keep clear of every other goal.
    Points all;
    for (const auto& p : layout.groups) all.insert(all.end(), p.goals.begin(), p.goals.end());
    if (min_pairwise_distance(all) < 2 * settings.avoid() - 1e-9)
      throw InfeasibleError(
          "with fixed patterns, goals of different groups come closer than 2 * radius * (1 + "
          "controller.safety_margin)");
    finish(layout);
    return layout;
  }

  const auto n = static_cast<Eigen::Index>(3 * groups.size());

  // Groups whose optima come too close are solved together, with a four-way disjunction per
  // pair (left of, right of, below, above); merging repeats until no two components conflict.
  // Each joint solve is a relaxation of the whole problem whose optimum is feasible at the end,
  // so the result is the global optimum when every component was solved exactly. A component
  // too large for that gets the greedy layout polished, and the sum of its groups' own optima
  // as its bound; so does one whose search hit solver.time_limit or solver.max_nodes.
  std::vector<int> component(groups.size());
  for (std::size_t g = 0; g < groups.size(); ++g) component[g] = static_cast<int>(g);
  std::map<int, std::vector<std::size_t>> solved;  // component id -> its members, as solved
  std::map<int, double> bound_of;                  // and its lower bound
  std::map<int, bool> proven_of;
  std::map<int, double> greedy_of;
  // Letters that fill much of the workspace even at their least scale end in one conflict set
  // (20 letters in 600 x 400: 76 %), so with conflicts at all, solve them as one from the
  // start: the sets the merging would solve on the way there cost a third of the time. The
  // result is the same (the global optimum of the whole joint problem).
  bool all_at_once =
      static_cast<int>(groups.size()) <= kExactComponentGroups && tight(groups, settings);
  while (true) {
    bool merged = false;
    for (std::size_t i = 0; i < groups.size(); ++i)
      for (std::size_t j = i + 1; j < groups.size(); ++j)
        if (component[i] != component[j] &&
            gap_between(bounding_box(layout.groups[i].goals),
                        bounding_box(layout.groups[j].goals)) < settings.letter_gap - 1e-7) {
          const int from = component[j], to = component[i];
          for (int& c : component)
            if (c == from) c = to;
          merged = true;
        }
    if (!merged) break;
    if (all_at_once) std::fill(component.begin(), component.end(), component[0]);
    all_at_once = false;
    std::map<int, std::vector<std::size_t>> members;
    for (std::size_t g = 0; g < groups.size(); ++g) members[component[g]].push_back(g);
    for (const auto& [id, in] : members) {
      if (in.size() < 2) continue;
      if (const auto it = solved.find(id); it != solved.end() && it->second == in) continue;
      std::vector<GroupModel> sub;
      std::vector<double> bounds;
      for (std::size_t g : in) {
        sub.push_back(groups[g]);
        bounds.push_back(own_bound[g]);
      }
      layout.largest_component = std::max(layout.largest_component, static_cast<int>(in.size()));
      std::vector<PlacedPattern> current;
      for (std::size_t g : in) current.push_back(layout.groups[g]);
      ComponentResult r = solve_component(sub, current, bounds, settings, deadline);
      for (std::size_t a = 0; a < in.size(); ++a) layout.groups[in[a]] = std::move(r.placed[a]);
      // What greedy would have cost more here; NaN if it found no room.
      greedy_of[id] = !r.heuristic        ? 0
                      : r.greedy_cost > 0 ? r.greedy_cost - total_cost(layout.groups, in)
                                          : std::numeric_limits<double>::quiet_NaN();
      solved[id] = in;
      bound_of[id] = r.lower_bound;
      proven_of[id] = r.proven;
    }
    layout.rule = LayoutRule::kSeparated;
  }
  // The bound: each final component's, or a single group's own.
  layout.lower_bound = 0;
  bool all_proven = true, any_heuristic = false;
  double greedy_extra = 0;
  std::map<int, std::vector<std::size_t>> final_members;
  for (std::size_t g = 0; g < groups.size(); ++g) final_members[component[g]].push_back(g);
  for (const auto& [id, in] : final_members) {
    if (in.size() == 1) {
      layout.lower_bound += own_bound[in[0]];
      all_proven = all_proven && layout.groups[in[0]].proven_optimal;
    } else {
      layout.lower_bound += bound_of.at(id);
      all_proven = all_proven && proven_of.at(id);
      greedy_extra += greedy_of.at(id);
      any_heuristic = any_heuristic || greedy_of.at(id) != 0;
    }
  }
  finish(layout);
  if (any_heuristic && std::isfinite(greedy_extra)) layout.greedy_cost = layout.cost + greedy_extra;
  layout.proven_optimal = layout.proven_optimal || all_proven;
  if (layout.proven_optimal) layout.lower_bound = layout.cost;
  if (in_reading_order(layout.groups, settings.letter_gap)) return layout;

  // Left to right in scenario order, if that costs little more (an optional search: a limit
  // it hits keeps the separated layout).
  // Its QP relaxation bounds its cost from below: skip the search when even that costs too much
  // (the relaxation has no obstacle disjunctions, so it is built without them first).
  auto in_order = [&](JointProblem jp) {
    for (std::size_t i = 0; i + 1 < groups.size(); ++i)
      jp.qp.constraints.push_back(before(n, groups, i, i + 1, 0, settings.letter_gap));
    return jp;
  };
  const auto relaxed = solve_qp(in_order(build(groups, settings, false)).qp);
  if (!relaxed || relaxed->objective > (1 + settings.reading_order_tolerance) * layout.cost)
    return layout;
  const JointProblem ordered = in_order(build(groups, settings));
  const JointResult r = solve_joint(groups, ordered, limits_of(settings, deadline));
  if (!r.placed.empty() &&
      total_cost(r.placed) <= (1 + settings.reading_order_tolerance) * layout.cost) {
    layout.groups = r.placed;
    layout.rule = LayoutRule::kReadingOrder;
    // Every reading-order layout keeps the letters apart too: the separated bound holds.
    layout.lower_bound = std::max(layout.lower_bound, r.miqp.lower_bound);
    finish(layout);
  }
  return layout;
}

}  // namespace swarmform
