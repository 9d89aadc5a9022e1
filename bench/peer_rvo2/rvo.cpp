// bench/peer_rvo2 (see build.sh): RVO2's own Circle, and RVO2's doStep on another run's states.
#include "RVO.h"

#include <chrono>
#include <cmath>
#include <vector>

#include "runner.hpp"
namespace {
struct R : Runner {
  RVO::RVOSimulator sim;
  std::vector<RVO::Vector2> goals;
  int n;
  R(int n_, float ring) : n(n_) {
    sim.setTimeStep(0.25F);
    sim.setAgentDefaults(15.0F, 10U, 10.0F, 10.0F, 1.5F, 2.0F);
    for (int i = 0; i < n; ++i) {
      float a = i * 6.28318530717958647692F / n;
      sim.addAgent(ring * RVO::Vector2(std::cos(a), std::sin(a)));
      goals.push_back(-sim.getAgentPosition(i));
    }
  }
  bool step() override {
    auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i) {
      RVO::Vector2 g = goals[i] - sim.getAgentPosition(i);
      if (RVO::absSq(g) > 1.0F) g = RVO::normalize(g);
      sim.setAgentPrefVelocity(i, g);
    }
    sim.doStep();
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++steps;
    for (int i = 0; i < n; ++i)
      if (RVO::absSq(sim.getAgentPosition(i) - goals[i]) > 1.5f * 1.5f) return steps < 100000;
    return false;
  }
};
struct Shadow : Runner {
  RVO::RVOSimulator sim;
  const Runner* of;
  int n;
  std::vector<float> st;
  Shadow(int n_, const Runner* o) : of(o), n(n_) {
    sim.setTimeStep(0.25F);
    sim.setAgentDefaults(15.0F, 10U, 10.0F, 10.0F, 1.5F, 2.0F);
    for (int i = 0; i < n; ++i) sim.addAgent(RVO::Vector2(0, 0));
  }
  bool step() override {
    of->export_state(&st);
    for (int i = 0; i < n; ++i) {
      const float* p = &st[6 * i];
      sim.setAgentPosition(i, RVO::Vector2(p[0], p[1]));
      sim.setAgentVelocity(i, RVO::Vector2(p[2], p[3]));
      sim.setAgentPrefVelocity(i, RVO::Vector2(p[4], p[5]));
    }
    auto t0 = std::chrono::steady_clock::now();
    sim.doStep();
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++steps;
    return true;
  }
};
}  // namespace
Runner* make_shadow(int n, const Runner* of) { return new Shadow(n, of); }
Runner* make_rvo(int n, double ring) { return new R(n, static_cast<float>(ring)); }
