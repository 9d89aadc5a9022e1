// Optimal patterns (the paper's Algorithm 1) and the rule that keeps the patterns of
// different groups apart.
#pragma once

#include <string>
#include <vector>

#include "swarmform/geometry.hpp"
#include "swarmform/scenario.hpp"

namespace swarmform {

struct PatternSettings {
  Box workspace;
  double radius = 1;  // every robot's radius (keeps goals inside the workspace)
  // The radius the controller avoids with (radius plus its safety margin): goals keep twice
  // this apart and this plus r_o from obstacles, or robots could not all reach them.
  double avoid_radius = 0;  // 0: the same as radius
  double avoid() const { return avoid_radius > 0 ? avoid_radius : radius; }
  std::vector<Disk> obstacles;
  ObstacleModel obstacle_model;
  long max_nodes = 200000;
  double time_limit = 10;  // seconds for the whole layout search; then the best found is used
  double letter_gap = 4;   // least gap between the goal boxes of two groups
  double reading_order_tolerance = 0.10;

  static PatternSettings from(const Scenario& scenario);
};

// One group's task: its robots' positions and its desired pattern S (same count).
struct GroupTask {
  Points starts;
  Points pattern;
  std::string label;        // names the pattern in messages
  bool fixed = false;       // goals exactly at `pattern` (alpha 1, offset 0)
  bool keep_order = false;  // fixed only: robot k takes point k (no assignment)
};

struct PlacedPattern {
  std::vector<int> point_of_robot;  // robot i of the group goes to pattern point [i]
  Points goals;                     // per robot: alpha * S[point_of_robot[i]] + offset
  double alpha = 1;
  Vec2 offset{0, 0};
  double cost = 0;  // sum of squared start-to-goal distances
  bool proven_optimal = true;
  long nodes = 0;          // branch-and-bound nodes
  double lower_bound = 0;  // no placement of the group alone costs less (cost when proven)
};

// Algorithm 1 for one group: the assignment with pseudo-cost -p_i.s_j, then the MIQP (13)
// under (16)-(18) to its global optimum. Throws InfeasibleError naming the pattern.
PlacedPattern optimal_pattern(const GroupTask& task, const PatternSettings& settings);

enum class LayoutRule {
  kIndependent,   // every group's own optimum; they do not come near each other
  kSeparated,     // joint optimum with the goal boxes of every two groups letter_gap apart
  kReadingOrder,  // joint optimum with the boxes left to right in scenario order
};
const char* to_string(LayoutRule rule);

struct Layout {
  std::vector<PlacedPattern> groups;
  LayoutRule rule = LayoutRule::kIndependent;
  double cost = 0;
  // No layout under `rule` costs less; equal to `cost` when proven optimal.
  double lower_bound = 0;
  bool proven_optimal = true;
  // Groups solved together because their own optima came too close: the largest such set, and
  // whether one was too large for the exact search (then a heuristic layout and the bound).
  int largest_component = 1;
  // Where the heuristic placed a set of letters: what the whole layout would cost with the
  // greedy sequential placement in those sets instead (0 if none needed the heuristic, or the
  // greedy placement found no room). The heuristic starts from the better of it and other
  // layouts, so `cost` is never higher.
  double greedy_cost = 0;
};

// Components of more groups than this get the bounded heuristic search, not branch and bound
// over every pair's four sides (its tree grows like 4^(groups^2 / 2)).
inline constexpr int kExactComponentGroups = 24;

// Every group's optimal pattern such that no two groups' goal boxes come closer than
// settings.letter_gap (so goals of different groups are >= 2r apart); see docs/method.md.
// Exact where the search is affordable; otherwise, or when settings.time_limit runs out, the
// best layout found with a certified lower bound (Layout::lower_bound). Throws InfeasibleError
// when no layout is found, naming the limit that stopped the search if one did.
Layout place_patterns(const std::vector<GroupTask>& tasks, const PatternSettings& settings);

}  // namespace swarmform
