// The reference simulator: the whole method in one process (grouping, optimal patterns, then
// Algorithm 2 every step until every pattern is formed), and the metrics of its run.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "swarmform/controller.hpp"
#include "swarmform/planner.hpp"
#include "swarmform/step.hpp"

namespace swarmform {

// Which steps the trajectory keeps (trajectory.csv, the pictures, the player). `every` k >= 1:
// every k-th step. 0 (the default) chooses by size: every step while the kept states number
// at most kAutoTrajectoryStates, then every 2nd, 4th, 8th ... step, so that a run of any
// length keeps between half and all of that many (about 50 to 100 MB of CSV). The last step is
// always kept, and every figure of report.json (distances, least distances, speeds) counts
// every step whatever is kept.
inline constexpr std::size_t kAutoTrajectoryStates = 1'000'000;
// "" if `every` is a valid TrajectoryOptions::every (0 or more), else the problem.
std::string trajectory_every_problem(int every);
struct TrajectoryOptions {
  bool record = true;
  int every = 0;
  std::size_t auto_states = kAutoTrajectoryStates;  // the budget of every = 0
};

struct SimOptions {
  TrajectoryOptions trajectory;
  int threads = 0;  // 0: one per core for large swarms, 1 for small ones
  // Called every `progress_every` steps with (step, robots at their goals).
  std::function<void(int, int)> progress;
  int progress_every = 50;
};

struct SimResult {
  bool formed = false;
  std::string reason;  // why not formed
  int steps = 0;
  double sim_time_s = 0, wall_time_s = 0;
  double total_distance = 0;
  double min_robot_distance = 0;      // least centre-to-centre distance at any step
  double min_obstacle_clearance = 0;  // least surface gap to an obstacle at any step
  std::size_t contacts = 0;           // robot pairs closer than 2 r, summed over steps
  std::size_t penetrations = 0;       // robots inside an obstacle, summed over steps
  // The first step with a contact (0: none), its pairs closer than 2r and their least distance;
  // the first step with a robot inside an obstacle.
  int first_contact_step = 0;
  std::size_t first_contact_pairs = 0;
  double first_contact_distance = 0;
  int first_penetration_step = 0;
  double max_speed = 0, max_accel = 0;  // largest |v| and |v(k) - v(k-1)| / tau seen
  int stalls = 0;                       // times the symmetry-breaking rule was applied
  std::vector<int> group_of;            // per robot
  Points goal, final_position;          // per robot: goal held at the end, final position
  std::vector<double> distance;         // per robot: path length
  // trajectory[f][i]: robot i after step trajectory_steps[f] (step 0 is the start), if
  // recorded: every trajectory_every-th step and the last.
  std::vector<std::vector<MovingDisk>> trajectory;
  std::vector<int> trajectory_steps;
  int trajectory_every = 1;
  TrajectoryOptions trajectory_options;
};

SimResult simulate(const Scenario& scenario, const Plan& plan, const SimOptions& options = {});

// Why a run that touched is a failure ("2 robots came within 1.3 of each other at step 812"),
// or "" if no robot touched another or an obstacle, or the scenario allows contacts.
std::string contact_failure(const Scenario& scenario, const SimResult& result);

// The bookkeeping of a run, shared by the simulator and the coordinator of a distributed run
// so both report the same numbers: begin with the plan, then one call per step with the
// goals each robot headed for during it, then end with the verdict on the last step.
void begin_run(SimResult& res, const Scenario& scenario, const Plan& plan,
               const TrajectoryOptions& trajectory);
void record_step(SimResult& res, const Scenario& scenario, const std::vector<MovingDisk>& before,
                 const std::vector<MovingDisk>& after, const Points& goals, int step);
void end_run(SimResult& res, const std::vector<MovingDisk>& final_state,
             const StepJudge::Verdict& last, double dt);

// report.json: the plan, the run, and the scenario's geometry (workspace, radius, obstacles,
// dt) so that pictures can be redrawn from the output folder alone.
nlohmann::json report_json(const Scenario& scenario, const Plan& plan, const SimResult& result);
// trajectory.csv: step,time,robot,group,x,y,vx,vy, the kept steps in order.
void write_trajectory_csv(const std::string& path, const SimResult& result, double dt);

}  // namespace swarmform
