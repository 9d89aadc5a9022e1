// The collision-avoidance step alone, as RVO2's doStep times it, on RVO2's Circle example and
// settings (scenarios/rvo2_circle250.yaml): N robots of radius 1.5 on a ring, each to the
// antipodal point, dt 0.25, 10 neighbours within 15, horizons 10, V_p 2, acceleration 1000.
// Per step: the neighbour grid, every preferred velocity, ORCA with the no-contact half-planes,
// integration (step_robots, what sim and the robot agents run, with sim's stall breaking);
// the run goes until every robot is at its goal, and the figure is the mean over all steps.
// One thread, then all cores.
// Run: build/bin/bench_orca [N ring_radius]...  (default: 250 200, then 1000 800)
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <string>
#include <thread>

#include "swarmform/parallel.hpp"
#include "swarmform/step.hpp"

using namespace swarmform;

namespace {

struct Outcome {
  int steps = 0;
  double us_per_step = 0;
  bool formed = false;
};

Outcome circle(int n, double ring, int threads) {
  Scenario s = load_scenario(std::string(SWARMFORM_SOURCE_DIR) + "/scenarios/rvo2_circle250.yaml");
  s.robots.count = n;
  const ControllerParams params = ControllerParams::from(s);
  std::vector<MovingDisk> state(static_cast<std::size_t>(n));
  Points goals(state.size());
  std::vector<int> everyone(state.size());
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    state[static_cast<std::size_t>(i)].position = Vec2(ring * std::cos(a), ring * std::sin(a));
    goals[static_cast<std::size_t>(i)] = -state[static_cast<std::size_t>(i)].position;
    everyone[static_cast<std::size_t>(i)] = i;
  }
  ThreadPool pool(threads);
  StepJudge judge(s);  // the stall breaking of sim, not timed
  StepJudge::Verdict verdict;
  Outcome out;
  double seconds = 0;
  while (out.steps < s.controller.max_steps) {
    const RobotStepInput in{state, goals, everyone, verdict.next};
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<MovingDisk> next =
        step_robots(everyone, goals, out.steps + 1, in, s, params, threads > 1 ? &pool : nullptr);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++out.steps;
    state.swap(next);
    verdict = judge.judge(out.steps, state, goals);
    out.formed = verdict.formed;
    if (verdict.formed || verdict.limit) break;
  }
  out.us_per_step = seconds / out.steps * 1e6;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::pair<int, double>> cases;
  for (int a = 1; a + 1 < argc; a += 2)
    cases.emplace_back(std::stoi(argv[a]), std::stod(argv[a + 1]));
  if (cases.empty()) cases = {{250, 200}, {1000, 800}};
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  fmt::print("{:>6} {:>6} {:>8} {:>7} {:>16} {:>16}\n", "robots", "ring", "steps", "formed",
             "1 thread [us]", fmt::format("{} threads [us]", cores));
  for (const auto& [n, ring] : cases) {
    const Outcome one = circle(n, ring, 1);
    const Outcome all = circle(n, ring, cores);
    fmt::print("{:>6} {:>6.0f} {:>8} {:>7} {:>16.1f} {:>16.1f}\n", n, ring, one.steps,
               one.formed ? "yes" : "no", one.us_per_step, all.us_per_step);
  }
}
