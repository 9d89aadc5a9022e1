// The iterative controller (the paper's Algorithm 2) as pure functions, so that the reference
// simulator and the distributed agents run the same code: states in, commands or states out.
#pragma once

#include <limits>
#include <memory>
#include <vector>

#include "swarmform/assignment.hpp"
#include "swarmform/orca.hpp"
#include "swarmform/scenario.hpp"

namespace swarmform {

struct ControllerParams {
  OrcaParams orca;
  double robot_radius = 1;   // the true radius (orca.radius adds the safety margin)
  double gain_distance = 1;  // K_c of eq. (19), >= V_p * tau
  double goal_tolerance = 0.05;
  bool reassign = true;      // re-solve the assignment every step (Algorithm 2, line 2)
  bool steer_around = true;  // tangent past blocking obstacles (off while breaking a stall)
  // Synchronized arrival (docs/method.md 6.2): by robot id, the time [s] after the start at
  // which the robot's group is paced to arrive; null: the paper's law alone.
  std::shared_ptr<const std::vector<double>> arrival;

  static ControllerParams from(const Scenario& scenario);
  // The same with the arrival times of a plan (every robot's group, start and goal, by robot
  // id), as every process of a run computes them from the grouping.
  static ControllerParams from(const Scenario& scenario, const std::vector<int>& group_of,
                               const Points& starts, const Points& goals);
};

// Synchronized arrival, by robot id: for each group, the time its robot farthest from its goal
// needs at V_p, plus V_p / 2a, what getting up to V_p from rest costs. Empty unless the
// scenario asks for it (controller.synchronized_arrival: true).
std::vector<double> arrival_times(const Scenario& scenario, const std::vector<int>& group_of,
                                  const Points& starts, const Points& goals);

// One group's assignment of its robots to its goals on the current positions (pseudo-cost
// -p_i(k-1).q_j, warm-started from `warm`; kept as it is when re-assignment is off).
struct GroupCommand {
  std::vector<int> goal_of_robot;  // index into the group's goals, per robot of the group
  Assignment assignment;           // keep for the next step's warm start
};
GroupCommand group_step(const Points& positions, const Points& goals, const Assignment* warm,
                        const ControllerParams& params);

// Eq. (19): V_p min(1, |q - p| / K_c) u. The paper's u points straight at the goal; when an
// obstacle blocks that straight line, u is instead the tangent past the first blocking
// obstacle on the side nearer the goal direction (ORCA alone stops a robot aimed at an
// obstacle's centre, a local minimum). K_c is at least V_p times `time_left` until the robot's
// arrival time, so that the robots of a group are paced to arrive together.
Vec2 preferred_velocity(const Vec2& position, const Vec2& goal, const std::vector<Disk>& obstacles,
                        const ControllerParams& params, double time_left = 0);

// The radius robot i avoids others with in the horizon half-planes (a pair takes the sum):
// params.orca.radius (with the safety margin) away from its goal, shrinking linearly to the
// true radius over the last kSettlingRadii radii before the goal it holds. Goals are planned
// 2 r (1 + margin) apart, so settled robots are left a margin between each other instead of sitting
// exactly on ORCA's avoidance diameter, where a dense shape locks.
double avoidance_radius(double distance_to_goal, const ControllerParams& params);
// The last diameter: of 0.5, 1, 1.5, 2 and 3 radii (docs/results.md, "Dense shapes"), 2 met
// every dense target (UNCC-600, the dense square and disc) with the most room.
inline constexpr double kSettlingRadii = 2;

// A tiny deterministic nudge of the preferred velocity (1e-4 V_p, direction from robot id
// and step), as RVO2's examples do with random noise: exactly symmetric encounters (two
// robots head-on, a robot aimed at an obstacle's centre) otherwise end in a stand-off.
Vec2 nudge(const Vec2& preferred, std::size_t robot, int step, double max_speed);

// Keep right (docs/method.md, "No contact"): a robot whose collision-free velocity makes less
// than half the progress along its preferred velocity that its limits alone would allow is
// obstructed by its neighbours, and then steers for its preferred velocity turned 45 degrees
// to the right. All robots turning the same way makes crowds that meet head-on circle past
// each other instead of pressing into a jam, which no-contact half-planes would freeze.
bool obstructed(const Vec2& velocity, const Vec2& preferred, const Vec2& chosen,
                const OrcaParams& params);
Vec2 keep_right(const Vec2& v);

// Neighbours heard late or early (realtime runs): by robot index, the uncertainty of each
// robot's entry in `robots` (< 0: stepped on the same states, exact; see OrcaProgram), and
// the largest, by which the search for neighbours that could touch is widened.
struct StaleView {
  const std::vector<double>& uncertainty;
  double largest = 0;
};

// One robot's step at `step`: its collision-free velocity (23) against its neighbours of any
// group and the obstacles (kept right when obstructed), and its new position (24).
MovingDisk robot_step(std::size_t self, int step, const std::vector<MovingDisk>& robots,
                      const NeighborGrid& grid, const std::vector<Disk>& obstacles,
                      const Vec2& preferred, const ControllerParams& params,
                      const StaleView* stale = nullptr,
                      const std::vector<double>* avoidance = nullptr);

// The stall detector of the whole formation (run by the simulator, or by the coordinator of a
// distributed run). A stall: within `stall_steps` the robots' total remaining distance to
// their goals has shrunk neither by 5 % nor by a quarter of what one robot covers at full
// speed in that time (creeping counts as stuck). Symmetry breaking then runs for
// stall_steps / 2 steps.
struct StallMonitor {
  double best_remaining = std::numeric_limits<double>::infinity();
  int last_progress = 0;
  int breaking_until = -1;
  int stalls = 0;

  // After step `step`; returns true if a stall was declared now.
  bool update(int step, double remaining, int stall_steps, double max_speed, double dt);
  bool breaking(int step) const { return step <= breaking_until; }
};

// Symmetry breaking of one robot's preferred velocity during a stall, with factors drawn from
// (robot id, stall count): a robot not at its goal turns its preferred velocity by its own
// angle in [-60, 60] degrees and scales it by [-0.5, 1] (a third back off), so symmetric
// stand-offs (a ring closing on its centre) no longer mirror each other. A robot parked at its
// goal keeps its preferred velocity: pushing parked robots aside scattered dense shapes.
Vec2 break_symmetry(std::size_t robot, const Vec2& preferred, bool at_goal, int stalls);

}  // namespace swarmform
