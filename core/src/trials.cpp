#include "swarmform/trials.hpp"

#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <mutex>
#include <thread>

#include "swarmform/error.hpp"
#include "swarmform/sim.hpp"

namespace swarmform {

namespace {

TrialRecord one_trial(const Scenario& s, std::uint64_t seed, Method method) {
  TrialRecord t;
  t.seed = seed;
  t.method = method;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    const Plan plan = make_plan(s, seed, method);
    t.plan_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    SimOptions options;
    options.trajectory.record = false;
    options.threads = 1;
    const SimResult r = simulate(s, plan, options);
    t.compute_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    t.formed = r.formed;
    t.reason = r.reason;
    t.steps = r.steps;
    t.makespan_s = r.sim_time_s;
    t.total_distance = r.total_distance;
    for (std::size_t i = 0; i < plan.starts.size(); ++i) {
      const double d = (r.goal[i] - plan.starts[i]).norm();
      t.straight_distance += d;
      t.longest_straight = std::max(t.longest_straight, d);
    }
    t.min_robot_distance = r.min_robot_distance;
    t.min_obstacle_clearance = r.min_obstacle_clearance;
    t.max_speed = r.max_speed;
    t.max_accel = r.max_accel;
    const double tol = 1e-9;
    t.violations = (r.min_robot_distance < 2 * s.robots.radius - tol) +
                   (r.min_obstacle_clearance < -tol) +
                   (r.max_speed > s.robots.max_speed * (1 + tol)) +
                   (r.max_accel > s.robots.max_accel * (1 + 1e-6));
  } catch (const std::exception& e) {  // one bad seed must not end the whole batch
    t.reason = e.what();
  }
  return t;
}

nlohmann::json stats(const std::vector<double>& xs) {
  if (xs.empty()) return {{"mean", nullptr}, {"std", nullptr}};
  double mean = 0;
  for (double x : xs) mean += x;
  mean /= static_cast<double>(xs.size());
  double var = 0;
  for (double x : xs) var += (x - mean) * (x - mean);
  const double sd = xs.size() > 1 ? std::sqrt(var / static_cast<double>(xs.size() - 1)) : 0.0;
  return {{"mean", mean}, {"std", sd}};
}

}  // namespace

std::vector<TrialRecord> run_trials(const Scenario& scenario, std::uint64_t first_seed, int count,
                                    const std::vector<Method>& methods, int threads,
                                    const std::function<void(int, int)>& progress) {
  const int total = count * static_cast<int>(methods.size());
  std::vector<TrialRecord> records(static_cast<std::size_t>(total));
  std::atomic<int> next{0}, done{0};
  std::mutex report;
  auto worker = [&] {
    for (int k; (k = next++) < total;) {
      const auto seed =
          first_seed + static_cast<std::uint64_t>(k / static_cast<int>(methods.size()));
      records[static_cast<std::size_t>(k)] =
          one_trial(scenario, seed, methods[static_cast<std::size_t>(k) % methods.size()]);
      const int finished = ++done;
      if (progress) {
        std::lock_guard lock(report);
        progress(finished, total);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < std::max(1, threads); ++i) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  return records;
}

nlohmann::json trials_summary(const std::vector<TrialRecord>& records) {
  nlohmann::json j;
  for (Method m : {Method::kGrouped, Method::kWhole}) {
    std::vector<double> dist, sim, wall, eff, makespan_ratio;
    int formed = 0, trials = 0, violations = 0;
    for (const auto& t : records) {
      if (t.method != m) continue;
      ++trials;
      violations += t.violations;
      if (!t.formed) continue;
      ++formed;
      dist.push_back(t.total_distance);
      sim.push_back(t.makespan_s);
      wall.push_back(t.compute_time_s);
      if (t.straight_distance > 0) eff.push_back(t.total_distance / t.straight_distance);
      if (t.longest_straight > 0) makespan_ratio.push_back(t.makespan_s / t.longest_straight);
    }
    if (trials == 0) continue;
    j[std::string(to_string(m))] = {{"trials", trials},
                                    {"formed", formed},
                                    {"violations", violations},
                                    {"total_distance", stats(dist)},
                                    {"sim_time_s", stats(sim)},
                                    {"wall_time_s", stats(wall)},
                                    {"path_efficiency", stats(eff)},
                                    {"makespan_per_longest_straight_s", stats(makespan_ratio)}};
  }
  return j;
}

void write_trials_csv(const std::string& path, const std::vector<TrialRecord>& records) {
  std::ofstream f(path);
  if (!f) throw InputError(path, "--out", "cannot write the file");
  f << "seed,method,formed,steps,makespan_s,total_distance,straight_distance,longest_straight,"
       "compute_time_s,plan_time_s,min_robot_distance,min_obstacle_clearance,max_speed,max_accel,"
       "violations\n";
  for (const auto& t : records)
    f << fmt::format(
        "{},{},{},{},{:.6g},{:.9g},{:.9g},{:.9g},{:.6g},{:.6g},{:.9g},{:.9g},{:.9g},{:.9g},{}\n",
        t.seed, to_string(t.method), t.formed ? 1 : 0, t.steps, t.makespan_s, t.total_distance,
        t.straight_distance, t.longest_straight, t.compute_time_s, t.plan_time_s,
        t.min_robot_distance, t.min_obstacle_clearance, t.max_speed, t.max_accel, t.violations);
}

}  // namespace swarmform
