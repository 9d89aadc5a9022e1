// `swarmform plan`: grouping and every group's optimal pattern, for either method.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "swarmform/pattern.hpp"
#include "swarmform/run_spec.hpp"
#include "swarmform/scenario.hpp"

namespace swarmform {

struct PlannedGroup {
  int id = 0;
  int pattern = 0;                 // index into the scenario's patterns; -1 for the whole method
  std::vector<int> robots;         // ascending robot ids
  Points goals;                    // goals[i] belongs to robots[i]
  Points pattern_points;           // S before scaling and translation
  std::vector<int> point_pattern;  // whole method: which scenario pattern each point is from
  double alpha = 1;
  Vec2 offset{0, 0};
  double cost = 0;
  bool proven_optimal = true;
  long nodes = 0;
};

struct Plan {
  std::string scenario;
  Method method = Method::kGrouped;
  std::uint64_t seed = 0;
  double grouping_time_s = 0;
  double pattern_time_s = 0;
  Points starts;
  std::vector<PlannedGroup> groups;
  LayoutRule layout = LayoutRule::kIndependent;
  double grouping_objective = 0;
  // The layout search (Layout): no plan under `layout` costs less than lower_bound; proven
  // when it equals the cost. gap() is (cost - lower_bound) / cost, 0 when proven.
  double lower_bound = 0;
  bool proven_optimal = true;
  int largest_component = 1;
  double greedy_cost = 0;

  double total_cost() const;
  double gap() const;
  // Goal of every robot, by robot id.
  Points goal_of_robot() const;
  // Group of every robot, by robot id.
  std::vector<int> group_of_robot() const;
};

// The paper's whole-pattern baseline layout: every pattern scaled to unit height, left to right
// in scenario order with a gap of half the mean pattern width. point_pattern gets each point's
// pattern index.
Points whole_layout(const std::vector<PatternSpec>& patterns, std::vector<int>* point_pattern);

// Starts, grouping and every group's pattern: `swarmform plan`.
Plan make_plan(const Scenario& scenario, std::uint64_t seed, Method method);
// The same for given starts (the coordinator of a distributed run, from its robots' Hellos).
Plan make_plan(const Scenario& scenario, const Points& starts, std::uint64_t seed, Method method);

// The two halves of make_plan, for the distributed system (the coordinator groups, every group
// agent plans): the grouping of the given starts (grouped method), and the plan of all groups
// for a given grouping (ignored for the whole method). Deterministic, so every process that
// calls plan_groups with the same inputs gets the same plan.
std::vector<int> group_starts(const Scenario& scenario, const Points& starts, std::uint64_t seed,
                              double* objective = nullptr);
Plan plan_groups(const Scenario& scenario, const Points& starts, std::uint64_t seed, Method method,
                 const std::vector<int>& group_of);

nlohmann::json to_json(const Plan& plan);

}  // namespace swarmform
