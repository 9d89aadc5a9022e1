// Time per controller step as the swarm grows: N robots in groups of 100 (N / 100 letters),
// random starts at ZZU's density (the smallest swarms get room for a letter), planned once, then 60
// steps of Algorithm 2 timed (re-assign every group, preferred velocities, ORCA for every robot,
// integrate), on every core. Also the ZZU formation end to end and the antipodal circle of RVO2's
// Circle example size. Run: build/bin/bench_step
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "swarmform/glyphs.hpp"
#include "swarmform/sim.hpp"

using namespace swarmform;

namespace {

Scenario swarm(int n) {
  Scenario s;
  s.name = fmt::format("swarm{}", n);
  // ZZU density, but at least a 150 x 150 cell per letter of 100 robots (about 90 x 135).
  const double side = std::max(std::sqrt(n / 100.0) * 150.0, std::sqrt(n / (32.0 / (45.0 * 45.0))));
  s.workspace = {{0, 0}, {side, side}};
  s.robots.count = n;
  s.robots.radius = 1;
  s.robots.seed = 1;
  const char* letters = "ABCDEFGHIJKLMNOPQRSTUVWXYZ";
  for (int k = 0; k < n / 100; ++k)
    s.patterns.push_back({std::string(1, letters[k % 26]), glyph_points(letters[k % 26], 100)});
  s.controller.max_steps = 60;
  return s;
}

double median_of(std::vector<double> xs) {
  std::sort(xs.begin(), xs.end());
  return xs[xs.size() / 2];
}

}  // namespace

int main() {
  fmt::print("threads: {}\n\n", std::thread::hardware_concurrency());
  {
    const Scenario s = load_scenario(std::string(SWARMFORM_SOURCE_DIR) + "/scenarios/zzu.yaml");
    std::vector<double> walls;
    int steps = 0;
    for (int rep = 0; rep < 15; ++rep) {
      const auto t0 = std::chrono::steady_clock::now();
      const Plan plan = make_plan(s, s.robots.seed, Method::kGrouped);
      SimOptions o;
      o.trajectory.record = false;
      const SimResult r = simulate(s, plan, o);
      walls.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      steps = r.steps;
    }
    fmt::print(
        "ZZU formation in one process (plan + {} steps, seed 1): median {:.2f} ms over 15 runs\n\n",
        steps, median_of(walls));
  }
  fmt::print("{:>7} {:>7} {:>12} {:>14}\n", "robots", "groups", "plan [ms]", "step [ms]");
  for (int n : {100, 300, 1000, 3000, 10000}) {
    const Scenario s = swarm(n);
    const auto t0 = std::chrono::steady_clock::now();
    const Plan plan = make_plan(s, 1, Method::kGrouped);
    const double plan_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::vector<double> per_step;
    for (int rep = 0; rep < 3; ++rep) {
      SimOptions o;
      o.trajectory.record = false;
      const SimResult r = simulate(s, plan, o);
      per_step.push_back(r.wall_time_s * 1e3 / r.steps);
    }
    fmt::print("{:>7} {:>7} {:>12.1f} {:>14.3f}\n", n, n / 100, plan_ms, median_of(per_step));
  }
  {
    Scenario s = load_scenario(std::string(SWARMFORM_SOURCE_DIR) + "/scenarios/circle250.yaml");
    const Plan plan = make_plan(s, 1, Method::kGrouped);
    SimOptions o;
    o.trajectory.record = false;
    const SimResult r = simulate(s, plan, o);
    fmt::print(
        "\ncircle250 (RVO2 Circle size): {} steps, formed {}, {:.3f} ms per step, makespan {:.1f} "
        "s\n",
        r.steps, r.formed ? "yes" : "no", r.wall_time_s * 1e3 / r.steps, r.sim_time_s);
  }
}
