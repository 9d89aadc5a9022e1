// Pictures of a run: SVG snapshots (the paper's Fig. 3), error plots (Fig. 4 and 5), a chart
// of trials (Table I), and a self-contained HTML player of the trajectory.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "swarmform/geometry.hpp"

namespace swarmform {

// Everything the pictures need, read back from an output folder (report.json and
// trajectory.csv), so `swarmform render` can redo them without the scenario.
struct RunRecord {
  std::string scenario;
  Box workspace;
  double radius = 1;
  double dt = 0.05;
  double goal_tolerance = 0.05;
  std::vector<Disk> obstacles;
  std::vector<int> group_of;        // per robot
  std::vector<Points> group_goals;  // the goal set of each group
  Points final_goal;                // per robot, the goal held at the end
  std::vector<Points> frames;       // frames[f][i]: robot i after step frame_steps[f]
  std::vector<int> frame_steps;     // ascending; a trajectory may keep every k-th step only
  nlohmann::json metrics;           // formed, steps, makespan, distances...
  double time_of(std::size_t frame) const { return frame_steps[frame] * dt; }
};

// Reads report.json and trajectory.csv of `dir`; throws InputError naming the file. With
// `trajectory`, the frames come from it instead of the CSV (the run just made, in memory).
struct SimResult;
RunRecord read_run(const std::string& dir, const SimResult* trajectory = nullptr);

// Writes snapshot_*.svg, figure3.svg, position_error.svg, group_error.svg and player.html into
// `dir`; returns the files written.
std::vector<std::string> render_run(const RunRecord& run, const std::string& dir);

// trials.svg from summary.json: Table I as bars with one standard deviation.
std::string render_trials(const nlohmann::json& summary, const std::string& dir);

// The colour of group g (a fixed palette, cycled).
const char* group_colour(int g);

}  // namespace swarmform
