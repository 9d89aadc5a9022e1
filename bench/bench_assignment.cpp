// Timing of the LAPJV solver: cold solves of random and point-pattern problems, and the warm
// start the controller uses each step. Reference: scipy's linear_sum_assignment takes about
// 44-63 ms for 1000 x 1000 uniform random costs on the development machine.

#include <benchmark/benchmark.h>

#include <cstdint>
#include <random>
#include <vector>

#include "swarmform/assignment.hpp"

namespace swarmform {
namespace {

// Raw-bit conversion, so the problems are the same with every standard library.
double uniform01(std::mt19937_64& gen) { return static_cast<double>(gen() >> 11) * 0x1.0p-53; }

CostMatrix uniform_costs(int n, std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  CostMatrix c(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) c(i, j) = uniform01(gen);
  }
  return c;
}

CostMatrix integer_costs(int n, int levels, std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  CostMatrix c(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) c(i, j) = static_cast<double>(gen() % levels);
  }
  return c;
}

struct PointSet {
  std::vector<double> px, py, sx, sy;  // robots p, slots s
};

PointSet random_points(int n, std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  PointSet p;
  for (int i = 0; i < n; ++i) {
    p.px.push_back(uniform01(gen));
    p.py.push_back(uniform01(gen));
    p.sx.push_back(uniform01(gen));
    p.sy.push_back(uniform01(gen));
  }
  return p;
}

// The controller's pseudo-cost -p_i.s_j (a rank-2, nearly degenerate matrix).
CostMatrix pseudo_costs(const PointSet& p) {
  const int n = static_cast<int>(p.px.size());
  CostMatrix c(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) c(i, j) = -(p.px[i] * p.sx[j] + p.py[i] * p.sy[j]);
  }
  return c;
}

// Each cost scaled by a random factor in [0.99, 1.01].
CostMatrix perturbed(const CostMatrix& c, std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  CostMatrix p = c;
  for (Eigen::Index k = 0; k < p.size(); ++k) p.data()[k] *= 1.0 + 0.01 * (2 * uniform01(gen) - 1);
  return p;
}

void run_cold(benchmark::State& state, const CostMatrix& c) {
  for (auto _ : state) {
    Assignment a = solve_assignment(c);
    benchmark::DoNotOptimize(a.cost);
  }
  state.counters["n"] = static_cast<double>(c.rows());
}

void BM_ColdUniform(benchmark::State& state) {
  run_cold(state, uniform_costs(static_cast<int>(state.range(0)), 42));
}
BENCHMARK(BM_ColdUniform)->Arg(100)->Arg(300)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_ColdInteger1000(benchmark::State& state) { run_cold(state, integer_costs(1000, 1000, 43)); }
BENCHMARK(BM_ColdInteger1000)->Unit(benchmark::kMillisecond);

void BM_ColdPseudoCost600(benchmark::State& state) {
  run_cold(state, pseudo_costs(random_points(600, 44)));
}
BENCHMARK(BM_ColdPseudoCost600)->Unit(benchmark::kMillisecond);

// Warm start after every cost moved by up to 1%; the counter says how much of the earlier
// matching survived.
void BM_WarmUniform1Percent(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const CostMatrix c = uniform_costs(n, 45);
  const Assignment earlier = solve_assignment(c);
  const CostMatrix c2 = perturbed(c, 46);
  Assignment a;
  for (auto _ : state) {
    a = solve_assignment(c2, earlier);
    benchmark::DoNotOptimize(a.cost);
  }
  int same = 0;
  for (int i = 0; i < n; ++i) same += a.row_to_col[i] == earlier.row_to_col[i];
  state.counters["n"] = n;
  state.counters["unchanged_rows"] = same;
}
BENCHMARK(BM_WarmUniform1Percent)->Arg(150)->Arg(1000)->Unit(benchmark::kMillisecond);

// The control loop: every robot moved by up to 1% of the field since the last solve.
void BM_WarmPseudoCost600Moved1Percent(benchmark::State& state) {
  PointSet p = random_points(600, 47);
  const Assignment earlier = solve_assignment(pseudo_costs(p));
  std::mt19937_64 gen(48);
  for (int i = 0; i < 600; ++i) {
    p.px[i] += 0.01 * (2 * uniform01(gen) - 1);
    p.py[i] += 0.01 * (2 * uniform01(gen) - 1);
  }
  const CostMatrix c = pseudo_costs(p);
  for (auto _ : state) {
    Assignment a = solve_assignment(c, earlier);
    benchmark::DoNotOptimize(a.cost);
  }
}
BENCHMARK(BM_WarmPseudoCost600Moved1Percent)->Unit(benchmark::kMillisecond);

// The perturbed problems of BM_WarmUniform1Percent solved cold, for comparison.
void BM_ColdUniform1PercentReference(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  run_cold(state, perturbed(uniform_costs(n, 45), 46));
}
BENCHMARK(BM_ColdUniform1PercentReference)->Arg(150)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace swarmform

BENCHMARK_MAIN();
