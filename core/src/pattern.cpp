#include "swarmform/pattern.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <future>
#include <numbers>

#include "swarmform/assignment.hpp"
#include "swarmform/error.hpp"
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
  CostMatrix cost(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      cost(i, j) = (task.starts[static_cast<std::size_t>(i)] - mean_p -
                    l * g.centred[static_cast<std::size_t>(j)])
                       .squaredNorm();
  g.point_of_robot = solve_assignment(cost).row_to_col;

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
  LinearConstraint c{Eigen::VectorXd::Zero(n), rhs};
  for (const auto& [i, v] : terms) c.a(i) += v;
  return c;
}

struct JointProblem {
  DiagonalQp qp;
  std::vector<Disjunction> disjunctions;
};

// Objective, separation bound (17), workspace (18) and obstacle disjunctions (16) for the given
// groups in one joint vector.
JointProblem build(const std::vector<GroupModel>& groups, const PatternSettings& settings) {
  const auto n = static_cast<Eigen::Index>(3 * groups.size());
  JointProblem jp;
  jp.qp.weight.resize(n);
  jp.qp.target.resize(n);
  const double r = settings.radius;
  const Box& ws = settings.workspace;
  const int sides = settings.obstacle_model.sides;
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
    for (const Disk& o : settings.obstacles) {
      // Outside the regular polygon circumscribed about the disk of radius r + r_o: on the far
      // side of at least one edge. sides == 4 is the paper's square (16).
      const double reach = settings.avoid() + o.radius;
      for (const Vec2& s : g.centred) {
        Disjunction d;
        for (int e = 0; e < sides; ++e) {
          const double angle = 2 * std::numbers::pi * e / sides;
          const Vec2 normal(std::cos(angle), std::sin(angle));
          d.options.push_back(constraint(n,
                                         {{a, normal.dot(s)}, {cx, normal.x()}, {cy, normal.y()}},
                                         reach + normal.dot(o.center)));
        }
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

std::vector<PlacedPattern> solve_joint(const std::vector<GroupModel>& groups, JointProblem jp,
                                       const PatternSettings& settings) {
  const MiqpResult r = solve_miqp(jp.qp, jp.disjunctions, settings.max_nodes);
  if (!r.feasible && r.node_limit_reached)
    throw InfeasibleError(fmt::format(
        "the pattern search reached solver.max_nodes = {} before it found a feasible placement; "
        "raise solver.max_nodes",
        settings.max_nodes));
  if (!r.feasible) return {};
  std::vector<PlacedPattern> placed;
  for (std::size_t k = 0; k < groups.size(); ++k)
    placed.push_back(place(groups[k], r.solution.x, k, r));
  return placed;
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

PlacedPattern optimal_of(const GroupModel& model, const PatternSettings& settings) {
  const std::vector<GroupModel> groups{model};
  auto placed = solve_joint(groups, build(groups, settings), settings);
  if (placed.empty())
    throw InfeasibleError(fmt::format(
        "pattern {} cannot fit: with {} robots of radius {} it needs a scale of at least {:.4g}, "
        "and no such placement keeps every goal inside the workspace and clear of the obstacles",
        model.task->label, model.task->pattern.size(), settings.radius, model.alpha_min));
  return placed[0];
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

PlacedPattern place_one(const GroupModel& g, const PatternSettings& settings) {
  return g.task->fixed ? fixed_pattern(g, settings) : optimal_of(g, settings);
}

PlacedPattern optimal_pattern(const GroupTask& task, const PatternSettings& settings) {
  return place_one(model_group(task, settings), settings);
}

Layout place_patterns(const std::vector<GroupTask>& tasks, const PatternSettings& settings) {
  std::vector<GroupModel> groups;
  for (const auto& task : tasks) groups.push_back(model_group(task, settings));
  Layout layout;
  // The groups are independent: large ones are solved in parallel threads (for small ones a
  // thread costs more than the solve).
  std::size_t robots = 0;
  for (const auto& t : tasks) robots += t.starts.size();
  const auto policy =
      groups.size() > 1 && robots >= 200 ? std::launch::async : std::launch::deferred;
  std::vector<std::future<PlacedPattern>> solving;
  for (const auto& g : groups)
    solving.push_back(std::async(policy, [&settings, &g] { return place_one(g, settings); }));
  for (auto& f : solving) layout.groups.push_back(f.get());
  layout.cost = total_cost(layout.groups);
  if (tasks.size() < 2) return layout;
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
    return layout;
  }

  const auto n = static_cast<Eigen::Index>(3 * groups.size());

  // Groups whose optima come too close are solved together, with a four-way disjunction per
  // pair (left of, right of, below, above); merging repeats until no two components conflict.
  // Each joint solve is a relaxation of the whole problem whose optimum is feasible at the end,
  // so the result is the global optimum.
  std::vector<int> component(groups.size());
  for (std::size_t g = 0; g < groups.size(); ++g) component[g] = static_cast<int>(g);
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
    std::vector<int> ids;
    for (std::size_t g = 0; g < groups.size(); ++g) ids.push_back(component[g]);
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    for (int id : ids) {
      std::vector<std::size_t> members;
      for (std::size_t g = 0; g < groups.size(); ++g)
        if (component[g] == id) members.push_back(g);
      if (members.size() < 2) continue;
      std::vector<GroupModel> sub;
      for (std::size_t g : members) sub.push_back(groups[g]);
      const auto m = static_cast<Eigen::Index>(3 * sub.size());
      JointProblem jp = build(sub, settings);
      for (std::size_t a = 0; a < sub.size(); ++a) {
        for (std::size_t b = a + 1; b < sub.size(); ++b) {
          Disjunction d;
          for (int axis = 0; axis < 2; ++axis) {
            d.options.push_back(before(m, sub, a, b, axis, settings.letter_gap));
            d.options.push_back(before(m, sub, b, a, axis, settings.letter_gap));
          }
          jp.disjunctions.push_back(std::move(d));
        }
      }
      auto placed = solve_joint(sub, std::move(jp), settings);
      if (placed.empty())
        throw InfeasibleError(fmt::format(
            "the patterns fit one by one but not together: no placement keeps every two of them "
            "{:.4g} apart inside the workspace",
            settings.letter_gap));
      for (std::size_t a = 0; a < members.size(); ++a)
        layout.groups[members[a]] = std::move(placed[a]);
    }
    layout.rule = LayoutRule::kSeparated;
  }
  layout.cost = total_cost(layout.groups);
  if (in_reading_order(layout.groups, settings.letter_gap)) return layout;

  // Left to right in scenario order, if that costs little more.
  JointProblem ordered = build(groups, settings);
  for (std::size_t i = 0; i + 1 < groups.size(); ++i)
    ordered.qp.constraints.push_back(before(n, groups, i, i + 1, 0, settings.letter_gap));
  // Its QP relaxation bounds its cost from below: skip the search when even that costs too much.
  const auto relaxed = solve_qp(ordered.qp);
  if (!relaxed || relaxed->objective > (1 + settings.reading_order_tolerance) * layout.cost)
    return layout;
  std::vector<PlacedPattern> placed;
  try {
    placed = solve_joint(groups, std::move(ordered), settings);
  } catch (const InfeasibleError&) {
    return layout;  // the node limit hit this optional search: keep the valid layout found
  }
  const double cost = total_cost(placed);
  if (!placed.empty() && cost <= (1 + settings.reading_order_tolerance) * layout.cost) {
    layout.groups = std::move(placed);
    layout.rule = LayoutRule::kReadingOrder;
    layout.cost = cost;
  }
  return layout;
}

}  // namespace swarmform
