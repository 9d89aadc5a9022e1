// How conservative each obstacle model is on ZZU: the paper's square (4 sides) against outer
// polygons with more sides, over 30 seeds: mean optimal cost and mean plan time.
// Run: build/release/bench/bench_obstacle_models [trials]
#include <fmt/format.h>

#include <chrono>
#include <cstdlib>

#include "swarmform/planner.hpp"

using namespace swarmform;

int main(int argc, char** argv) {
  const int trials = argc > 1 ? std::atoi(argv[1]) : 30;
  Scenario s = load_scenario(std::string(SWARMFORM_SOURCE_DIR) + "/scenarios/zzu.yaml");
  fmt::print("ZZU, {} seeds, grouped method: total cost (sum of squared distances), plan time\n",
             trials);
  fmt::print("{:>6} {:>14} {:>14} {:>12} {:>10}\n", "sides", "mean cost", "vs square", "mean ms",
             "max ms");
  double square = 0;
  for (int sides : {4, 6, 8, 12, 16, 24, 32}) {
    s.solver.obstacle_model.sides = sides;
    double cost = 0, total_ms = 0, max_ms = 0;
    for (int seed = 1; seed <= trials; ++seed) {
      const auto t0 = std::chrono::steady_clock::now();
      const Plan p = make_plan(s, static_cast<std::uint64_t>(seed), Method::kGrouped);
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      cost += p.total_cost();
      total_ms += ms;
      max_ms = std::max(max_ms, ms);
    }
    cost /= trials;
    if (sides == 4) square = cost;
    fmt::print("{:>6} {:>14.3f} {:>13.2f}% {:>12.3f} {:>10.3f}\n", sides, cost,
               100 * (cost / square - 1), total_ms / trials, max_ms);
  }
}
