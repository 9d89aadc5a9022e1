// Speed of `swarmform plan` (grouping + optimal patterns), scenario loading excluded.
// Run: build/release/bench/bench_plan --benchmark_repetitions=9 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include "swarmform/planner.hpp"

using namespace swarmform;

static Scenario load(const char* name) {
  return load_scenario(std::string(SWARMFORM_SOURCE_DIR) + "/scenarios/" + name);
}

static void plan(benchmark::State& state, const char* name, Method method) {
  const Scenario s = load(name);
  for (auto _ : state) benchmark::DoNotOptimize(make_plan(s, s.robots.seed, method));
}

static void BM_PlanZzuGrouped(benchmark::State& s) { plan(s, "zzu.yaml", Method::kGrouped); }
static void BM_PlanZzuWhole(benchmark::State& s) { plan(s, "zzu.yaml", Method::kWhole); }
static void BM_PlanUncc600Grouped(benchmark::State& s) {
  plan(s, "uncc600.yaml", Method::kGrouped);
}
static void BM_PlanUncc600Whole(benchmark::State& s) { plan(s, "uncc600.yaml", Method::kWhole); }
BENCHMARK(BM_PlanZzuGrouped)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanZzuWhole)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanUncc600Grouped)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanUncc600Whole)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
