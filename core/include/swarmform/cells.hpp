// The spatial cells by which the robot agents of a distributed run send each other their
// robots' states (docs/distributed.md): a grid over the workspace, the same in every process.
// A robot agent writes each robot's state to the cell it is in and reads the cells within a
// step's reach of its robots, so it hears its neighbours and not the whole swarm.
#pragma once

#include <vector>

#include "swarmform/geometry.hpp"

namespace swarmform {

struct Scenario;

// Whether a lock-step run of `scenario` has a single cell, so that the coordinator's verdict
// carries every robot's state (docs/distributed.md): a watcher then reads that one sample a
// step instead of every robot agent's.
bool verdict_carries_states(const Scenario& scenario);

class CellGrid {
 public:
  // Cells at least `reach` wide (so a robot's neighbours are in the cells around it), about
  // kRobotsPerCell robots each on average, at most kMaxPerAxis along an axis.
  CellGrid(const Scenario& scenario, double reach);
  // 400, not 100: a cell sample costs more than its bytes (four namespaces, 2,000 robots: 245
  // against 188 steps/s for about the same bytes; 30 a cell: 176; docs/results.md).
  static constexpr int kRobotsPerCell = 400;
  static constexpr int kMaxPerAxis = 32;

  int count() const { return nx_ * ny_; }
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  // The cell of a position (outside the workspace: the nearest cell).
  int cell_of(const Vec2& p) const;
  // Adds to `cells` every cell that meets the square of half-width `range` around `p`.
  void cells_near(const Vec2& p, double range, std::vector<char>& cells) const;

 private:
  Vec2 origin_{0, 0};
  double width_ = 1, height_ = 1;  // of one cell
  int nx_ = 1, ny_ = 1;
  int clamp_x(double x) const;
  int clamp_y(double y) const;
};

}  // namespace swarmform
