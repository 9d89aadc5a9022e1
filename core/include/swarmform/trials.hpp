// Monte Carlo trials over seeds, both methods side by side (the paper's Table I).
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "swarmform/planner.hpp"

namespace swarmform {

struct TrialRecord {
  std::uint64_t seed = 0;
  Method method = Method::kGrouped;
  bool formed = false;
  std::string reason;
  int steps = 0;
  double compute_time_s = 0;  // plan + controller wall time
  double plan_time_s = 0;
  double makespan_s = 0;         // steps * tau
  double total_distance = 0;     // L
  double straight_distance = 0;  // sum of |start - final goal|
  double longest_straight = 0;   // max of |start - final goal|
  double min_robot_distance = 0, min_obstacle_clearance = 0, max_speed = 0, max_accel = 0;
  int violations = 0;  // overlap, obstacle, speed or acceleration limit broken
};

// Runs seeds first_seed .. first_seed + count - 1 with each method, `threads` trials at once.
// `progress(done, total)` after each trial.
std::vector<TrialRecord> run_trials(const Scenario& scenario, std::uint64_t first_seed, int count,
                                    const std::vector<Method>& methods, int threads,
                                    const std::function<void(int, int)>& progress = {});

nlohmann::json trials_summary(const std::vector<TrialRecord>& records);
void write_trials_csv(const std::string& path, const std::vector<TrialRecord>& records);

}  // namespace swarmform
