// A scenario: workspace, robots and their starts, obstacles, desired patterns and settings,
// loaded from YAML and validated strictly (see docs/scenario.md).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "swarmform/geometry.hpp"

namespace swarmform {

// How a goal is kept outside an obstacle: outside a regular polygon with `sides` sides
// circumscribed about the disk of radius r + r_o. 4 is the paper's axis-aligned square (16).
struct ObstacleModel {
  int sides = 12;
};

struct PatternSpec {
  std::string label;  // "Z", "points", "goals.csv:pattern=0", for messages and reports
  Points points;      // the desired pattern S (font units or file units)
  // Fixed: the goals are exactly `points` (no scale or offset), and with re-assignment off
  // the k-th robot of the group keeps point k.
  bool fixed = false;
};

struct RobotsSpec {
  int count = 0;
  double radius = 1;
  double max_speed = 2;
  double max_accel = 4;
  // Starts: either given (points, file) or random with a seed.
  bool random_start = true;
  std::uint64_t seed = 1;
  Points start_points;
};

struct ControllerSpec {
  double dt = 0.05;              // tau [s]
  double goal_tolerance = 0.05;  // a robot is at its goal within this distance
  int max_steps = 20000;
  double time_horizon = 1;  // ORCA horizon for robots [s]
  double obstacle_time_horizon = 1;
  double neighbor_dist = 0;  // 0: 2 V_p * time_horizon + 4 r
  int max_neighbors = 16;
  double safety_margin = 0.1;         // ORCA avoids with radius r (1 + margin)
  double gain_distance = 0;           // K_c of eq. (19); raised to max(V_p tau, V_p^2 / a)
  bool reassign = true;               // re-assign goals every step
  int stall_steps = 100;              // no progress for this many steps is a stall
  bool allow_contacts = false;        // a run with robots closer than 2r still ends with exit 0
  bool synchronized_arrival = false;  // pace each group to arrive together (docs/method.md 6.2)
};

struct SolverSpec {
  ObstacleModel obstacle_model;
  int grouping_restarts = 0;  // 0: by size (grouping_restarts_for)
  // The letters read left to right in scenario order when that costs at most this fraction
  // more than the best layout in any order.
  double reading_order_tolerance = 0.10;
  long max_nodes = 200000;  // branch-and-bound node limit per solve
  double time_limit = 10;   // seconds for the layout search; then the best found is used
  double letter_gap = 0;    // least gap between two groups' goal boxes; 0 means 4 * radius
};

struct Scenario {
  std::string name;
  std::string file;  // where it was loaded from ("" if built in code)
  Box workspace;
  RobotsSpec robots;
  std::vector<Disk> obstacles;
  std::vector<PatternSpec> patterns;
  ControllerSpec controller;
  SolverSpec solver;

  std::vector<int> pattern_sizes() const;
};

// Loads and validates; throws InputError naming the file, the field and the problem.
Scenario load_scenario(const std::string& path);
// The same from YAML text; `file` is used in messages and to resolve relative paths.
Scenario parse_scenario(const std::string& yaml_text, const std::string& file);

// Checks the parts that do not depend on the file format (counts add up, starts inside the
// workspace and not overlapping, ...). Called by the loaders; throws InputError.
void validate_scenario(const Scenario& scenario);

// Starts of the robots: the given ones, or uniform random non-overlapping positions derived
// from `seed` (inside the workspace, clear of obstacles). Throws InputError (field
// robots.start.random) when they cannot be placed within a bounded number of tries.
Points make_starts(const Scenario& scenario, std::uint64_t seed);

}  // namespace swarmform
