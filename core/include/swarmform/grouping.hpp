// Grouping (the paper's Section III): K-means with fixed group sizes, whose assignment step is
// an exact transportation problem.
#pragma once

#include <cstdint>
#include <vector>

#include "swarmform/geometry.hpp"

namespace swarmform {

// Exact minimum of sum_i |p_i - centroid[group_i]|^2 with exactly sizes[k] points in group k
// (sum of sizes == points.size()). Returns group of each point. Ties go to the lower index.
// `prices` (optional, one per group) seeds the group prices of the shortest-path method and
// returns the final ones: prices from the previous K-means step make most augmenting paths
// trivial. `warm` (optional) is a grouping with these sizes to start from, the previous
// K-means step's: its robots that sit in a cheapest group under the seeded prices stay, and
// only the others are inserted anew. Any seed and any warm start give the same optimal cost.
std::vector<int> transport_assign(const Points& points, const Points& centroids,
                                  const std::vector<int>& sizes,
                                  std::vector<double>* prices = nullptr,
                                  const std::vector<int>* warm = nullptr);

struct Grouping {
  std::vector<int> group_of;  // per robot
  Points centroids;
  double objective = 0;  // sum of squared distances to the group centroids (2)
  int iterations = 0;    // of the restart that won
  int restart = 0;       // which restart won
};

struct GroupingOptions {
  std::uint64_t seed = 1;
  int restarts = 0;  // 0: by size (grouping_restarts_for)
  int max_iterations = 200;
  int threads = 0;  // restarts run at once; 0: one per core for large swarms, else 1
};

// The restarts `restarts` = 0 asks for: 8, fewer for very large swarms (N x K above 250,000),
// at least 2.
int grouping_restarts_for(int robots, int groups);

// Dispersed initial centroids (a seeded first robot, then each next robot farthest from those
// chosen), then transport step and centroid update until the centroids do not change; the
// restart with the least objective wins (ties: the first). The restarts run in parallel; the
// result does not depend on the thread count. Groups of equal size are then given their
// patterns left to right by centroid x (it does not change the objective, and the letters read
// better).
Grouping group_robots(const Points& starts, const std::vector<int>& sizes,
                      const GroupingOptions& options);

}  // namespace swarmform
