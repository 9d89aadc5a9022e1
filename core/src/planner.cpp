#include "swarmform/planner.hpp"

#include <algorithm>
#include <chrono>

#include "swarmform/error.hpp"
#include "swarmform/grouping.hpp"

namespace swarmform {

double Plan::total_cost() const {
  double sum = 0;
  for (const auto& g : groups) sum += g.cost;
  return sum;
}

double Plan::gap() const {
  const double cost = total_cost();
  if (proven_optimal || cost <= 0) return 0;
  return std::max(0.0, (cost - lower_bound) / cost);
}

Points Plan::goal_of_robot() const {
  Points goals(starts.size(), Vec2::Zero());
  for (const auto& g : groups)
    for (std::size_t i = 0; i < g.robots.size(); ++i)
      goals[static_cast<std::size_t>(g.robots[i])] = g.goals[i];
  return goals;
}

Points whole_layout(const std::vector<PatternSpec>& patterns, std::vector<int>* point_pattern) {
  std::vector<Points> scaled;
  double width_sum = 0;
  for (const auto& p : patterns) {
    const Box box = bounding_box(p.points);
    const double height = box.size().y();
    const double scale = height > 0 ? 1 / height : 1;
    Points q;
    for (const Vec2& s : p.points) q.push_back((s - box.min) * scale);
    width_sum += box.size().x() * scale;
    scaled.push_back(std::move(q));
  }
  // Half the mean width; if every pattern has no width (vertical lines), half the common
  // height, so they do not land on each other.
  const double mean_width = width_sum / static_cast<double>(patterns.size());
  const double gap = mean_width > 0 ? 0.5 * mean_width : 0.5;
  Points all;
  double x = 0;
  for (std::size_t k = 0; k < scaled.size(); ++k) {
    double width = 0;
    for (const Vec2& s : scaled[k]) {
      all.push_back(s + Vec2(x, 0));
      width = std::max(width, s.x());
      if (point_pattern) point_pattern->push_back(static_cast<int>(k));
    }
    x += width + gap;
  }
  return all;
}

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

PlannedGroup planned(int id, int pattern, std::vector<int> robots, Points pattern_points,
                     const PlacedPattern& placed) {
  PlannedGroup g;
  g.id = id;
  g.pattern = pattern;
  g.robots = std::move(robots);
  g.pattern_points = std::move(pattern_points);
  g.goals = placed.goals;
  g.alpha = placed.alpha;
  g.offset = placed.offset;
  g.cost = placed.cost;
  g.proven_optimal = placed.proven_optimal;
  g.nodes = placed.nodes;
  return g;
}

}  // namespace

std::vector<int> group_starts(const Scenario& scenario, const Points& starts, std::uint64_t seed,
                              double* objective) {
  const Grouping grouping =
      group_robots(starts, scenario.pattern_sizes(),
                   GroupingOptions{seed, scenario.solver.grouping_restarts, 200});
  if (objective) *objective = grouping.objective;
  return grouping.group_of;
}

Plan plan_groups(const Scenario& scenario, const Points& starts, std::uint64_t seed, Method method,
                 const std::vector<int>& group_of) {
  const auto t0 = std::chrono::steady_clock::now();
  Plan plan;
  plan.scenario = scenario.name;
  plan.method = method;
  plan.seed = seed;
  plan.starts = starts;
  const PatternSettings settings = PatternSettings::from(scenario);

  if (method == Method::kWhole) {
    for (const auto& p : scenario.patterns)
      if (p.fixed)
        throw InputError(scenario.file, "patterns",
                         "--method whole needs every pattern with placement 'optimal'");
    std::vector<int> point_pattern;
    GroupTask task{plan.starts, whole_layout(scenario.patterns, &point_pattern), "whole"};
    const PlacedPattern placed = optimal_pattern(task, settings);
    std::vector<int> robots(plan.starts.size());
    for (std::size_t i = 0; i < robots.size(); ++i) robots[i] = static_cast<int>(i);
    plan.groups.push_back(planned(0, -1, std::move(robots), task.pattern, placed));
    plan.groups[0].point_pattern = std::move(point_pattern);
    plan.proven_optimal = placed.proven_optimal;
    plan.lower_bound = placed.proven_optimal ? placed.cost : placed.lower_bound;
    plan.pattern_time_s = seconds_since(t0);
    return plan;
  }

  const std::size_t k = scenario.patterns.size();
  std::vector<std::vector<int>> robots(k);
  for (std::size_t i = 0; i < plan.starts.size(); ++i)
    robots[static_cast<std::size_t>(group_of[i])].push_back(static_cast<int>(i));
  std::vector<GroupTask> tasks;
  for (std::size_t g = 0; g < k; ++g) {
    GroupTask t{{},
                scenario.patterns[g].points,
                scenario.patterns[g].label,
                scenario.patterns[g].fixed,
                scenario.patterns[g].fixed && !scenario.controller.reassign};
    for (int r : robots[g]) t.starts.push_back(plan.starts[static_cast<std::size_t>(r)]);
    tasks.push_back(std::move(t));
  }
  const Layout layout = place_patterns(tasks, settings);
  plan.layout = layout.rule;
  plan.lower_bound = layout.lower_bound;
  plan.proven_optimal = layout.proven_optimal;
  plan.largest_component = layout.largest_component;
  plan.greedy_cost = layout.greedy_cost;
  for (std::size_t g = 0; g < k; ++g)
    plan.groups.push_back(planned(static_cast<int>(g), static_cast<int>(g), robots[g],
                                  scenario.patterns[g].points, layout.groups[g]));
  plan.pattern_time_s = seconds_since(t0);
  return plan;
}

Plan make_plan(const Scenario& scenario, const Points& starts, std::uint64_t seed, Method method) {
  if (method == Method::kWhole) return plan_groups(scenario, starts, seed, method, {});
  const auto t0 = std::chrono::steady_clock::now();
  double objective = 0;
  const std::vector<int> group_of = group_starts(scenario, starts, seed, &objective);
  const double grouping_time = seconds_since(t0);
  Plan plan = plan_groups(scenario, starts, seed, method, group_of);
  plan.grouping_time_s = grouping_time;
  plan.grouping_objective = objective;
  return plan;
}

Plan make_plan(const Scenario& scenario, std::uint64_t seed, Method method) {
  return make_plan(scenario, make_starts(scenario, seed), seed, method);
}

std::vector<int> Plan::group_of_robot() const {
  std::vector<int> group_of(starts.size(), 0);
  for (const auto& g : groups)
    for (int id : g.robots) group_of[static_cast<std::size_t>(id)] = g.id;
  return group_of;
}

namespace {
nlohmann::json pair(const Vec2& v) { return nlohmann::json::array({v.x(), v.y()}); }
nlohmann::json pairs(const Points& ps) {
  auto a = nlohmann::json::array();
  for (const auto& p : ps) a.push_back(pair(p));
  return a;
}
}  // namespace

nlohmann::json to_json(const Plan& plan) {
  nlohmann::json j;
  j["scenario"] = plan.scenario;
  j["method"] = std::string(to_string(plan.method));
  j["seed"] = plan.seed;
  j["grouping_time_s"] = plan.grouping_time_s;
  j["pattern_time_s"] = plan.pattern_time_s;
  j["layout"] = to_string(plan.layout);
  j["total_cost"] = plan.total_cost();
  j["lower_bound"] = plan.lower_bound;
  j["gap"] = plan.gap();
  j["proven_optimal"] = plan.proven_optimal;
  j["largest_component"] = plan.largest_component;
  j["greedy_cost"] = plan.greedy_cost > 0 ? nlohmann::json(plan.greedy_cost) : nlohmann::json();
  j["starts"] = pairs(plan.starts);
  auto groups = nlohmann::json::array();
  for (const auto& g : plan.groups) {
    nlohmann::json o;
    o["id"] = g.id;
    o["pattern"] = g.pattern;
    o["robots"] = g.robots;
    o["goals"] = pairs(g.goals);
    o["pattern_points"] = pairs(g.pattern_points);
    if (!g.point_pattern.empty()) o["point_patterns"] = g.point_pattern;
    o["alpha"] = g.alpha;
    o["offset"] = pair(g.offset);
    o["cost"] = g.cost;
    o["proven_optimal"] = g.proven_optimal;
    o["nodes"] = g.nodes;
    groups.push_back(std::move(o));
  }
  j["groups"] = std::move(groups);
  return j;
}

}  // namespace swarmform
