// bench/peer_rvo2 (see build.sh): swarmform on RVO2's Circle, compiled once per build compared.
#include <chrono>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "runner.hpp"
#include "swarmform/step.hpp"
namespace {
using namespace swarmform;
struct R : Runner {
  Scenario s;
  ControllerParams params;
  std::vector<MovingDisk> state;
  Points goals;
  std::vector<int> everyone;
  StepJudge judge;
  StepJudge::Verdict verdict;
  R(int n, double ring, const char* src)
      : s(load_scenario(std::string(src) + "/scenarios/rvo2_circle250.yaml")), judge(s) {
    s.robots.count = n;
    params = ControllerParams::from(s);
    state.resize(n);
    goals.resize(n);
    everyone.resize(n);
    for (int i = 0; i < n; ++i) {
      const double a = 2 * std::numbers::pi * i / n;
      state[i].position = Vec2(ring * std::cos(a), ring * std::sin(a));
      goals[i] = -state[i].position;
      everyone[i] = i;
    }
  }
  void export_state(std::vector<float>* out) const override {
    out->clear();
    for (std::size_t i = 0; i < state.size(); ++i) {
      const Vec2 pref = preferred_velocity(state[i].position, goals[i], s.obstacles, params, 0);
      for (double v : {state[i].position.x(), state[i].position.y(), state[i].velocity.x(),
                       state[i].velocity.y(), pref.x(), pref.y()})
        out->push_back(static_cast<float>(v));
    }
  }
  bool step() override {
    const RobotStepInput in{state, goals, everyone, verdict.next};
    auto t0 = std::chrono::steady_clock::now();
    std::vector<MovingDisk> next = step_robots(everyone, goals, steps + 1, in, s, params, nullptr);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++steps;
    state.swap(next);
    verdict = judge.judge(steps, state, goals);
    return !(verdict.formed || verdict.limit);
  }
};
}  // namespace
Runner* MAKE(int n, double ring, const char* src) { return new R(n, ring, src); }
